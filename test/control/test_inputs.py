"""The core's inputs (control.inputs): the latest of each and its freshness, and the clock of the ticks."""
import pytest

from dynamic_drive.control.inputs import EULER_ANGLES, MAX_STEP, LatestInputs, TickClock


def test_an_input_is_fresh_for_its_timeout_after_it_arrived_and_never_before():
    inputs = LatestInputs()
    inputs.on_euler(0.0, 0.0, 0.1, 2.0)
    assert inputs.fresh(EULER_ANGLES, 2.19, 0.2) and not inputs.fresh(EULER_ANGLES, 2.21, 0.2)
    assert not inputs.fresh(EULER_ANGLES, 1.9, 0.2)
    inputs.forget_arrivals()
    assert not inputs.fresh(EULER_ANGLES, 2.1, 0.2)


def test_the_tick_clock_skips_long_gaps_and_counts_jumps_back():
    clock = TickClock()
    assert clock.tick(1.0) == (0.0, False)
    assert clock.tick(1.02) == (pytest.approx(0.02), False)
    assert clock.tick(1.02 + MAX_STEP + 0.1) == (0.0, False)   # a paused simulation: not integrated
    assert clock.tick(0.5) == (0.0, True) and clock.jumps_back == 1
    clock.reset()
    assert clock.tick(0.6) == (0.0, False)
