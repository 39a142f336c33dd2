"""Output shaping (control.shaping): the angular command rate limited against the last one, then saturated."""
import math

import pytest

from dynamic_drive.control.config import ControlConfig
from dynamic_drive.control.shaping import CommandShaper

CFG = ControlConfig(max_angular=1.0, max_angular_accel=2.0)


def test_the_turn_rate_changes_by_at_most_max_angular_accel_per_second_and_stays_within_max_angular():
    shaper = CommandShaper()
    assert shaper.shape(0.5, 5.0, 0.1, CFG) == (0.5, pytest.approx(0.2))
    for _ in range(10):
        _, angular = shaper.shape(0.5, 5.0, 0.1, CFG)
    assert angular == 1.0 and (shaper.linear, shaper.angular) == (0.5, 1.0)
    assert shaper.shape(0.5, -5.0, 0.1, CFG)[1] == pytest.approx(0.8)


def test_without_a_step_only_the_saturation_applies_and_halt_limits_against_zero():
    shaper = CommandShaper()
    assert shaper.shape(0.5, 5.0, 0.0, CFG) == (0.5, 1.0)
    shaper.halt()
    assert shaper.shape(0.5, 5.0, 0.1, CFG)[1] == pytest.approx(0.2)


@pytest.mark.parametrize("linear, angular", [(0.5, math.nan), (0.5, math.inf), (math.nan, 0.1), (-math.inf, 0.1)])
def test_a_command_that_is_not_finite_is_a_stop_not_a_full_turn(linear, angular):
    shaper = CommandShaper()
    shaper.shape(0.5, 0.3, 0.0, CFG)
    assert shaper.shape(linear, angular, 0.0, CFG) == (0.0, 0.0)
    assert shaper.shape(linear, angular, 0.1, CFG) == (0.0, 0.0)
