"""The simulator's stepping schedule (simulation.schedule)."""
import pytest

from dynamic_drive.simulation.schedule import CLOCK, FIX, IMU, TICK, StepSchedule, clock_ns


def test_each_stream_is_due_at_its_own_periods_and_a_stream_without_a_rate_never():
    schedule = StepSchedule({CLOCK: 25.0, IMU: 50.0, FIX: 10.0, TICK: 0.0})
    steps = [clock_ns(k / 500.0) for k in range(1, 501)]   # a second at 500 Hz (the inspection world's step)
    due = [schedule.due(ns) for ns in steps]
    counts = {name: sum(name in d for d in due) for name in (CLOCK, IMU, FIX, TICK)}
    assert counts == {CLOCK: 25, IMU: 50, FIX: 10, TICK: 0}
    assert due[19] == {CLOCK, IMU}                 # 40 ms: /clock and the IMU together
    assert due[199] == {CLOCK, IMU, FIX}           # 400 ms: and a fix


def test_clock_ns_is_rospys_and_an_unknown_stream_is_refused():
    import rospy

    for seconds in (0.0, 0.002, 41.998, 1234.5678901):
        assert clock_ns(seconds) == rospy.Time.from_sec(seconds).to_nsec()
    with pytest.raises(ValueError, match="gps"):
        StepSchedule({"gps": 5.0})
