"""Angles and the straight line (geometry)."""
import math

import pytest
from angles import normalize_angle

from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.geometry import along_line, angle_diff, lateral_offset


def test_lateral_and_along_for_any_heading():
    start = (1.0, 2.0, math.pi / 2)       # heading +y
    assert lateral_offset(0.0, 5.0, start) == pytest.approx(1.0)   # x smaller = to the left when facing +y
    assert along_line(0.0, 5.0, start) == pytest.approx(3.0)
    reverse = (15.98, -10.46, 0.0)          # location 3 drives backwards along -x
    assert along_line(-25.0, -10.46, reverse) == pytest.approx(-40.98)
    assert lateral_offset(-25.0, -9.46, reverse) == pytest.approx(1.0)


def test_wrap_and_shortest_difference():
    assert normalize_angle(3 * math.pi) == pytest.approx(math.pi)
    assert normalize_angle(-math.pi) == pytest.approx(math.pi)
    assert angle_diff(3.1, -3.1) == pytest.approx(-(2 * math.pi - 6.2))
    assert angle_diff(-3.1, 3.1) == pytest.approx(2 * math.pi - 6.2)


def test_huge_finite_angles_do_not_overflow():
    """Found by hypothesis: yaw = 1.8e308 against yaw_initial = -1.8e308 overflowed the difference to inf."""
    for mode in ("thesis", "pid", "line"):
        ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode=mode, speed=0.5)))
        ctrl.set_yaw_initial(-1.7976931348623157e308)
        ctrl.on_euler(0.0, 0.0, 1.7976931348623157e308, 0.0)
        ctrl.on_odom(0.0, 0.0, 0.0)
        for k in range(3):
            out = ctrl.step(0.02 * k)
            assert math.isfinite(out.angular) and abs(out.angular) <= 1.0


def test_angle_diff_is_ros_angles_shortest_angular_distance_bit_for_bit():
    import random

    from angles import normalize_angle, shortest_angular_distance

    rng = random.Random(7)
    values = [rng.uniform(-20.0, 20.0) for _ in range(2000)] + [
        math.pi, -math.pi, 0.0, -0.0, 2 * math.pi, -2 * math.pi, 3 * math.pi, 1e300, -1e300, 5e-324]
    for a, b in zip(values, values[1:] + values[:1]):
        assert angle_diff(a, b) == shortest_angular_distance(normalize_angle(b), normalize_angle(a)), (a, b)
