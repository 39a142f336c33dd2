"""The lockstep handshake between the simulator and the node that drives it (control2 or Teleop), so that a run
is the same run after run: its schedule and the bookkeeping of both sides. ROS-free; the rospy half is
:mod:`dynamic_drive.nodes.common`.

Free running, the simulator follows its inputs (:mod:`dynamic_drive.simulation.pacing`); in lockstep
(``~lockstep``) a handshake replaces that: the simulator publishes the sensors due at a control tick, waits
until the stamped topics it follows carry that instant, publishes /clock, and steps on only when the command
for that tick (a TwistStamped on ``cmd_vel_stamped``, stamped with the tick's time) has arrived; the node
ticking on /clock waits, before it computes, until its stamped inputs carry the tick's instant. Every message
then meets the same state in every run, whatever the machine's scheduling. It needs the IMU, odometry and
/clock at the control rate.

With a GNSS receiver, fixes come on their own topic, which races the tick's other inputs: at each tick the
simulator also says how many fixes it has sent by then (FIX_COUNT_TOPIC), and control2 takes exactly those at
that tick (:class:`FixSchedule`).
"""
from dataclasses import dataclass
from typing import Dict, Generic, List, Optional, Tuple, TypeVar

from dynamic_drive.params import param

COMMAND_TOPIC = "cmd_vel_stamped"   # the driving node's command of each tick, stamped with the tick
FIX_COUNT_TOPIC = "lockstep/fixes"  # the simulator's count of fixes sent, at each tick (PointStamped, x)


@dataclass(frozen=True)
class LockstepConfig:
    """The lockstep handshake, on the simulator and on the node that drives it (control2 or Teleop)."""

    lockstep: bool = param(False, "in lockstep with the simulator (docs/pacing.md)")
    lockstep_timeout: float = param(5.0, "lockstep: wall s to wait for the other side",
                                    0.0, 600.0, min_exclusive=True)


class TickCounter:
    """Which clock readings are a lockstep tick: the first reading at or past each period k / rate (k = 1, 2,
    ...), counted in whole nanoseconds (as /clock carries time), so that the simulator and the node that
    ticks on its /clock agree on every one."""

    SLACK_NS = 1000   # a time through a float and back may lose a nanosecond
    SLACK = SLACK_NS * 1e-9   # the same, s: how far a stamp may fall short of a tick's instant and still be it

    def __init__(self, rate: float) -> None:
        self.period_ns = int(round(1e9 / rate))
        self.count = 0

    def due(self, clock_ns: int) -> bool:
        """True (and counted) when ``clock_ns`` is a tick: one tick, even after a jump over several periods."""
        if (self.count + 1) * self.period_ns <= clock_ns + self.SLACK_NS:
            self.count = (clock_ns + self.SLACK_NS) // self.period_ns
            return True
        return False


Command = Tuple[float, float]   # linear m/s, angular rad/s


class StampedCommands:
    """The simulator's side: the commands heard, by their tick's stamp (ns)."""

    def __init__(self) -> None:
        self._commands: Dict[int, Command] = {}

    def heard(self, stamp_ns: int, command: Command) -> None:
        self._commands[stamp_ns] = command

    def any_heard(self) -> bool:
        """Whether the driving node has said anything yet (its hello, stamped 0, included)."""
        return bool(self._commands)

    def take(self, tick_ns: int) -> Optional[Command]:
        """The command of the tick at ``tick_ns`` if it has arrived (None: not yet); once there, it and every
        older one are forgotten."""
        wanted = tick_ns - TickCounter.SLACK_NS   # the node's stamp went through a float
        ready = [stamp for stamp in self._commands if stamp >= wanted]
        if not ready:
            return None
        command = self._commands[min(ready)]
        for stamp in [s for s in self._commands if s <= wanted]:
            del self._commands[stamp]
        return command


Fix = TypeVar("Fix")


class FixSchedule(Generic[Fix]):
    """control2's side with a receiver: the fixes received, and at each tick how many the simulator had sent."""

    def __init__(self) -> None:
        self.pending: List[Fix] = []
        self.taken = 0
        self._sent: Dict[int, int] = {}   # tick stamp (ns) -> fixes sent by then

    def received(self, fix: Fix) -> None:
        self.pending.append(fix)

    def sent(self, tick_ns: int, count: int) -> None:
        self._sent[tick_ns] = count

    def ready(self, tick_ns: int) -> bool:
        """Whether the tick's count has come and every fix it counts has arrived."""
        counts = [count for stamp, count in self._sent.items() if abs(stamp - tick_ns) <= TickCounter.SLACK_NS]
        return bool(counts) and len(self.pending) + self.taken >= counts[0]

    def take(self, tick_ns: int) -> List[Fix]:
        """The fixes of the tick at ``tick_ns``: those its count includes (all received, when its count never
        came)."""
        count: Optional[int] = None
        for stamp in sorted(s for s in self._sent if s <= tick_ns + TickCounter.SLACK_NS):
            count = self._sent.pop(stamp)
        due = (count - self.taken) if count is not None else len(self.pending)
        fixes, self.pending = self.pending[:due], self.pending[due:]
        self.taken += len(fixes)
        return fixes
