"""The simulator's stepping schedule: which of its streams are due at a physics step. ROS-free.

Each stream is due at the first step at or past each of its periods, counted in whole nanoseconds as /clock
carries time (:class:`~dynamic_drive.lockstep.TickCounter`), so that a lockstep node counting its ticks on that
clock agrees on every one. The order a step publishes them in is the node's (pybullet_sim): in lockstep the
sensors of an instant go out before its /clock, free running /clock first."""
from typing import Dict, FrozenSet

from dynamic_drive.lockstep import TickCounter

CLOCK, IMU, ODOMETRY, FIX, TICK = "clock", "imu", "odometry", "fix", "tick"   # /clock, imu/data, odometry, a GNSS fix,
STREAMS = (CLOCK, IMU, ODOMETRY, FIX, TICK)                          # the driving node's lockstep tick
NONE_DUE: FrozenSet[str] = frozenset()
NO_STREAM_EVER = 2 ** 62   # ns: past any simulation


def clock_ns(seconds: float) -> int:
    """A sim time (s) in whole nanoseconds, as rospy.Time.from_sec makes it (without building one per step)."""
    whole = int(seconds)
    return whole * 1000000000 + int((seconds - whole) * 1e9)


class StepSchedule:
    """The streams' rates (Hz); a stream without a rate (0 or absent) is never due."""

    def __init__(self, rates: Dict[str, float]) -> None:
        unknown = set(rates) - set(STREAMS)
        if unknown:
            raise ValueError("unknown streams: {}".format(", ".join(sorted(unknown))))
        self._counters = {name: TickCounter(rate) for name, rate in rates.items() if rate > 0.0}
        self._next_ns = 0   # no stream is due before this step's time (ns): most steps are asked and answered here

    def due(self, now_ns: int) -> FrozenSet[str]:
        """The streams due at the step at ``now_ns`` (each counted: asked once per step)."""
        if now_ns < self._next_ns:
            return NONE_DUE
        due = frozenset(name for name, counter in self._counters.items() if counter.due(now_ns))
        self._next_ns = min(((counter.count + 1) * counter.period_ns - TickCounter.SLACK_NS
                             for counter in self._counters.values()), default=NO_STREAM_EVER)
        return due
