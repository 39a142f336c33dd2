"""How the simulator's stepping loop meets the graph, chosen once when the node starts: :class:`FreeRunning`
(the loop follows its inputs, :mod:`dynamic_drive.simulation.pacing`) or :class:`Lockstep` (the handshake of
:mod:`dynamic_drive.lockstep`). The loop asks its strategy what to do before a step, around an instant's
sensors, and what is missing before sim time may start."""
import threading
import time
from typing import AbstractSet, List, Optional

import rospy
from rosgraph_msgs.msg import Clock

from dynamic_drive.lockstep import LockstepConfig, TickCounter
from dynamic_drive.nodes.common import WARN_PERIOD
from dynamic_drive.nodes.sim.command_inputs import CommandInput, StampedCommandInput
from dynamic_drive.nodes.sim.gnss_output import GnssOutput
from dynamic_drive.nodes.sim.sync_inputs import SyncInputs
from dynamic_drive.nodes.sim.topics import ros_time
from dynamic_drive.simulation.pacing import InputPacer, PacingConfig
from dynamic_drive.simulation.schedule import CLOCK, IMU, TICK
from dynamic_drive.simulation.world import Simulation


class _Stepping:
    """What both strategies share: the simulation, /clock, the followed topics and the loop's condition."""

    def __init__(self, sim: Simulation, clock_pub: rospy.Publisher, sync: SyncInputs,
                 arrived: threading.Condition) -> None:
        self.sim, self.clock_pub, self.sync, self.arrived = sim, clock_pub, sync, arrived
        self.rejected_cmds = 0   # commands with NaN/inf, not executed
        self.stopping = False

    def publish_clock(self, now: float) -> None:
        self.clock_pub.publish(Clock(clock=ros_time(now)))

    def execute(self, command: Optional[tuple]) -> None:
        """Hand a command (linear m/s, angular rad/s) to the robot; counted and warned of if it has NaN/inf."""
        if command is not None and not self.sim.set_cmd_vel(*command):
            self.rejected_cmds += 1
            rospy.logwarn_throttle(WARN_PERIOD, "pybullet_sim: ignored %d commands with NaN/inf", self.rejected_cmds)

    def missing(self) -> List[str]:
        """What sim time waits for before it starts (~sync_topics not heard yet, the lockstep hello)."""
        return ["{} (not heard)".format(t) for t in self.sync.unheard()]

    def waits_at_start(self) -> bool:
        """Whether anything of :meth:`missing` is to be waited for."""
        return bool(self.sync.topics)


class FreeRunning(_Stepping):
    """Free running: before each step the loop waits while an input lags more than ~max_lag behind sim time
    (at most ~max_wait wall s), executes the newest ``cmd_vel``, and publishes /clock ahead of the sensors of
    its instant, so that a message is never stamped ahead of it."""

    tick_rate = 0.0   # Hz: no lockstep ticks

    def __init__(self, sim: Simulation, clock_pub: rospy.Publisher, sync: SyncInputs, arrived: threading.Condition,
                 pacer: InputPacer, pacing: PacingConfig) -> None:
        super().__init__(sim, clock_pub, sync, arrived)
        self.pacer, self.max_wait = pacer, pacing.max_wait
        self.commands = CommandInput(sim, arrived, pacer)

    def before_step(self) -> None:
        self._wait_for_inputs()   # do not outrun the nodes in the loop (see simulation.pacing)
        self.execute(self.commands.take())

    def before_sensors(self, now: float, due: AbstractSet[str]) -> None:
        if CLOCK in due:
            self.publish_clock(now)

    def after_sensors(self, now: float, due: AbstractSet[str]) -> None:
        pass

    def summary(self) -> str:
        return ""

    def _wait_for_inputs(self) -> None:
        """Block (wall clock, at most ~max_wait) while an input lags more than ~max_lag behind sim time."""
        now = self.sim.time
        deadline = None
        with self.arrived:
            while True:
                behind = self.pacer.lagging(now)
                if not behind:
                    return
                if deadline is None:
                    deadline = time.monotonic() + self.max_wait
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    self.pacer.give_up(behind)
                    rospy.loginfo("pybullet_sim: no %s for %.1f s wall at t = %.2f; not waiting for it until it "
                                  "publishes again", " or ".join(behind), self.max_wait, now)
                    return
                self.arrived.wait(remaining)


class Lockstep(_Stepping):
    """Lockstep: at each control tick (~lockstep_rate) the sensors of the instant go out first, then the loop
    waits until ~sync_topics carry the instant, publishes the fix count and /clock, and steps on only with the
    tick's command (at most ~lockstep_timeout wall s, then without it, counted)."""

    def __init__(self, sim: Simulation, clock_pub: rospy.Publisher, sync: SyncInputs, arrived: threading.Condition,
                 pacing: PacingConfig, config: LockstepConfig, gnss: Optional[GnssOutput]) -> None:
        super().__init__(sim, clock_pub, sync, arrived)
        self.tick_rate = pacing.lockstep_rate
        self.timeout, self.gnss = config.lockstep_timeout, gnss
        self.commands = StampedCommandInput(arrived)
        self.misses = 0   # ticks that went on without their command

    def before_step(self) -> None:
        pass   # the commands are taken at the ticks

    def before_sensors(self, now: float, due: AbstractSet[str]) -> None:
        pass   # /clock goes out after the sensors: the node ticking on it must find them

    def after_sensors(self, now: float, due: AbstractSet[str]) -> None:
        if TICK in due:
            self._tick(now, IMU in due)
        elif CLOCK in due:
            self.publish_clock(now)

    def missing(self) -> List[str]:
        missing = super().missing()
        if not self.commands.any_heard():
            missing.append("cmd_vel_stamped (the driving node's first word: lockstep)")
        return missing

    def waits_at_start(self) -> bool:
        return True

    def summary(self) -> str:
        return ", lockstep, {} ticks without their command".format(self.misses)

    def _tick(self, now: float, published_imu: bool) -> None:
        """The IMU's euler_angles back first, then /clock, then the tick's command before the next step."""
        deadline = time.monotonic() + self.timeout
        with self.arrived:
            while published_imu and self.sync.topics and not self.stopping:
                remaining = deadline - time.monotonic()
                if not self.sync.behind(now, TickCounter.SLACK) or remaining <= 0.0:
                    break
                self.arrived.wait(remaining)
        if self.gnss is not None:
            self.gnss.publish_count(now)
        self.publish_clock(now)
        tick_ns = ros_time(now).to_nsec()
        with self.arrived:
            while True:
                command = self.commands.take(tick_ns)
                remaining = deadline - time.monotonic()
                if command is not None or remaining <= 0.0 or self.stopping or rospy.core.is_shutdown():
                    break
                self.arrived.wait(min(remaining, 0.5))
        if command is None:
            self.misses += 1
            rospy.logwarn_throttle(WARN_PERIOD, "pybullet_sim: lockstep: no command stamped %.3f s after %.1f s "
                                   "wall (%d times); going on without", now, self.timeout, self.misses)
        self.execute(command)
