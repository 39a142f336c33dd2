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


@pytest.mark.parametrize("step_s", [0.001, 0.002, 0.0037])
def test_the_schedule_answers_as_each_streams_own_counter_at_every_step(step_s):
    # The schedule skips asking its counters until the next of them can be due: the answers must be theirs,
    # step by step, also for rates whose periods fall between steps and after a jump over several periods.
    from dynamic_drive.lockstep import TickCounter

    rates = {CLOCK: 25.0, IMU: 33.0, FIX: 10.0, TICK: 50.0}
    schedule, counters = StepSchedule(rates), {name: TickCounter(rate) for name, rate in rates.items()}
    steps = [clock_ns(k * step_s) for k in range(1, 3000)] + [clock_ns(20.0), clock_ns(20.0 + step_s)]
    for ns in steps:
        assert schedule.due(ns) == {name for name, counter in counters.items() if counter.due(ns)}
