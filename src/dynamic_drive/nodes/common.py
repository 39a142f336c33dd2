"""rospy helpers shared by the nodes (not a node itself): validated private parameters, clean start-up failures,
publishers, a last zero Twist that no tick follows, throttled warnings, /tf_static's mounts, and how a node meets
the clock, chosen once when it starts from ``~lockstep`` (:func:`timing_for`): :class:`FreeRunning` (ticks on a
rospy.Timer, inputs taken when they arrive) or :class:`Lockstep` (the rospy half of
:mod:`dynamic_drive.lockstep`'s handshake: ticks on the simulator's /clock boundaries, inputs taken at their
stamps once the tick's have all arrived, each tick's command said back stamped). The nodes call the same
methods either way and never ask which it is."""
import dataclasses
import math
import sys
import threading
import time
import warnings
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, NamedTuple, Optional, Sequence, Tuple, Type, Union

import rospy
from geometry_msgs.msg import PointStamped, Twist, TwistStamped
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage

from dynamic_drive import params
from dynamic_drive.control.gnss_pose import FixInput
from dynamic_drive.lockstep import COMMAND_TOPIC, FIX_COUNT_TOPIC, FixSchedule, LockstepConfig, TickCounter
from dynamic_drive.params import Config, ParameterError, param

WARN_PERIOD = 5.0   # s between repeated (throttled) warnings of one kind, in every node


class Mount(NamedTuple):
    """A static transform: ``child`` in ``parent``, its rotation (x, y, z, w) and translation (m)."""

    parent: str
    child: str
    rotation: Tuple[float, float, float, float]
    translation: Tuple[float, float, float]


def static_mounts(msg: TFMessage) -> List[Mount]:
    """The mounts a /tf_static message carries."""
    mounts = []
    for transform in msg.transforms:
        t, r = transform.transform.translation, transform.transform.rotation
        mounts.append(Mount(transform.header.frame_id, transform.child_frame_id, (r.x, r.y, r.z, r.w),
                            (t.x, t.y, t.z)))
    return mounts


class Throttle:
    """Whether a repeated warning is due: the first time, then once ``period`` s of the node's clock have passed
    (or the clock went back). rospy.logwarn_throttle decides per call site by inspecting the caller's frame and
    statting its source file, on every call: too costly on paths taken at every tick or message."""

    def __init__(self, period: float = WARN_PERIOD) -> None:
        self.period = period
        self.last: Optional[float] = None

    def due(self, now: float) -> bool:
        """Whether to warn at ``now`` (s); if so, the next warning is due ``period`` s later."""
        if self.last is not None and 0.0 <= now - self.last < self.period:
            return False
        self.last = now
        return True


class LastWord:
    """A node's outputs that end for good with one last message (a zero Twist to the motors): the timer's
    publishing and the shutdown's last message exclude each other, and once that is out nothing is sent again.
    Without it, a tick that computed its command as the node was stopped would send it after the zero, and the
    motors would keep it."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.said = False

    def send(self, publish: Callable[[], None]) -> bool:
        """Run ``publish`` (a tick's messages) unless the last word was said; whether it ran."""
        with self._lock:
            if self.said:
                return False
            publish()
            return True

    def say(self, publish: Callable[[], None]) -> None:
        """Run ``publish`` (the last message) and close: no ``send`` runs after it."""
        with self._lock:
            self.said = True
            publish()


def load_config(config_class: Type[Config]) -> Config:
    """Read ``~name`` for every parameter of ``config_class``, validate, and exit (status 2) with a message
    naming a bad parameter."""
    raw = {spec.name: rospy.get_param("~" + spec.name, spec.default) for spec in params.specs(config_class)}
    try:
        return params.load(config_class, raw)
    except ParameterError as error:
        fail_startup(str(error))
        raise  # not reached


def fail_startup(message: str) -> None:
    """Log fatal, print to stderr (roslaunch shows it even without a log), and exit with status 2."""
    rospy.logfatal("%s: %s", rospy.get_name(), message)
    sys.stderr.write(f"{rospy.get_name()}: {message}\n")
    sys.stderr.flush()
    rospy.signal_shutdown(message)
    sys.exit(2)


@dataclass(frozen=True)
class PublishConfig:
    """How a node hands its messages to rospy (euler_angles, control2)."""

    synchronous_publish: bool = param(
        False, "publish from the calling thread (rospy queue_size=None): less CPU flat out (sim.launch sets it), "
        "but a subscriber with a full socket blocks the node: off on a robot")


def make_publisher(topic: str, msg_class: type, queue_size: Optional[int], synchronous: bool = False,
                   **kwargs: Any) -> rospy.Publisher:
    """``rospy.Publisher``, synchronous (queue_size=None, without rospy's warning about it) if asked."""
    if not synchronous:
        return rospy.Publisher(topic, msg_class, queue_size=queue_size, **kwargs)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*explicit keyword argument 'queue_size'")
        return rospy.Publisher(topic, msg_class, queue_size=None, **kwargs)


CommandCallback = Callable[[float, float, float], None]   # linear m/s, angular rad/s, when (s)


class LockstepInputs:
    """A lockstep node's view of its stamped inputs: the newest header stamp of each (s), and a wait, at a
    tick, until each one it has heard of carries that tick's instant (dynamic_drive.lockstep)."""

    def __init__(self, timeout: float) -> None:
        self.timeout = timeout
        self.misses = 0
        self._latest: Dict[str, float] = {}
        self._changed = threading.Condition()

    def heard(self, name: str, stamp: float) -> None:
        with self._changed:
            self._latest[name] = max(stamp, self._latest.get(name, stamp))
            self._changed.notify_all()

    def newest(self) -> float:
        """The newest stamp heard of any input (s; -inf before any)."""
        with self._changed:
            return max(self._latest.values(), default=-math.inf)

    def wait(self, now: float, names: Sequence[str], unheard_too: bool = False) -> bool:
        """Wait (at most ``timeout`` wall s) until every one of ``names`` heard so far (``unheard_too``: every
        one) is stamped >= ``now``; False (counted) when it timed out."""
        deadline = time.monotonic() + self.timeout
        with self._changed:
            while True:
                behind = [n for n in names if (unheard_too or n in self._latest)
                          and self._latest.get(n, -math.inf) < now - TickCounter.SLACK]
                remaining = deadline - time.monotonic()
                if not behind:
                    return True
                if remaining <= 0.0 or rospy.is_shutdown():
                    self.misses += 1
                    rospy.logwarn_throttle(WARN_PERIOD, "%s: lockstep: no %s stamped %.3f s after %.1f s wall "
                                           "(%d times)", rospy.get_name(), ", ".join(behind), now, self.timeout,
                                           self.misses)
                    return False
                self._changed.wait(remaining)


def lockstep_hello() -> rospy.Publisher:
    """``cmd_vel_stamped``, with a zero command stamped t = 0 published latched: the lockstep simulator holds its
    clock at 0 until it hears this, whenever it connects."""
    publisher = rospy.Publisher(COMMAND_TOPIC, TwistStamped, queue_size=10, latch=True)
    publish_stamped_command(publisher, 0.0, 0.0, rospy.Time(0))
    return publisher


class ClockTicks:
    """A node's ticks in lockstep: ``callback`` at each period k / ``rate`` (k = 1, 2, ...) of sim time, called
    from /clock the moment the clock reaches it. rospy.Timer counts its first period from the first non-zero
    clock it sees, and a late period from when it woke (rospy.sleep), so its ticks would drift away from the
    simulator's; these fall on the simulator's boundaries in every run (dynamic_drive.lockstep)."""

    def __init__(self, rate: float, callback: Callable[[], None]) -> None:
        self.ticks = TickCounter(rate)
        self.callback = callback
        self.subscriber = rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=10, tcp_nodelay=True)

    def _on_clock(self, msg: Clock) -> None:
        if self.ticks.due(msg.clock.to_nsec()):
            self.callback()

    def shutdown(self) -> None:
        self.subscriber.unregister()


def publish_stamped_command(publisher: rospy.Publisher, linear: float, angular: float, stamp: rospy.Time) -> None:
    """The command of a tick, stamped with the tick's time, for a lockstep simulator."""
    command = TwistStamped()
    command.header.stamp = stamp
    command.twist.linear.x, command.twist.angular.z = linear, angular
    publisher.publish(command)


class ImmediateFixes:
    """Free running: a fix is taken the moment it arrives."""

    def received(self, fix: FixInput) -> List[FixInput]:
        """(Under the node's lock) the fixes to take now: this one."""
        return [fix]

    def due(self, now: float) -> List[FixInput]:
        """(Under the node's lock) the fixes to take at the tick of ``now``: none held back."""
        return []


class LockstepFixes:
    """Lockstep with GNSS: each tick takes the fixes the simulator had sent by it (the count it publishes on
    FIX_COUNT_TOPIC, stamped with the tick), so that every run takes the same fixes at the same tick (a fix's own
    topic races the tick's inputs). Shares the node's lock."""

    def __init__(self, lock: threading.Lock, timeout: float) -> None:
        self.schedule: FixSchedule[FixInput] = FixSchedule()
        self.arrived = threading.Condition(lock)
        self.timeout = timeout   # wall s
        rospy.Subscriber(FIX_COUNT_TOPIC, PointStamped, self._on_fix_count, queue_size=100, tcp_nodelay=True)

    def received(self, fix: FixInput) -> List[FixInput]:
        """(Under the lock) a fix has arrived: held for its tick, none to take now."""
        self.schedule.received(fix)
        self.arrived.notify_all()
        return []

    def _on_fix_count(self, msg: PointStamped) -> None:
        with self.arrived:
            self.schedule.sent(msg.header.stamp.to_nsec(), int(msg.point.x))
            self.arrived.notify_all()

    def due(self, now: float) -> List[FixInput]:
        """(Under the lock) the fixes the simulator had sent by the tick at ``now`` (s), once all have arrived (at
        most ``timeout`` wall s), their arrival set to the tick."""
        tick_ns = rospy.Time.from_sec(now).to_nsec()
        deadline = time.monotonic() + self.timeout
        while not self.schedule.ready(tick_ns) and not rospy.is_shutdown():
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                rospy.logwarn_throttle(WARN_PERIOD, "%s: lockstep: the fixes of %.3f s did not all arrive",
                                       rospy.get_name(), now)
                break
            self.arrived.wait(remaining)
        return [dataclasses.replace(fix, arrival=now) for fix in self.schedule.take(tick_ns)]


class FreeRunning:
    """Free running: the node's clock decides; nothing is said to a simulator."""

    def arrival(self, stamp: rospy.Time) -> float:
        """When an input stamped ``stamp`` is taken to arrive (s): now, on the node's clock."""
        return rospy.get_time()

    def request_time(self) -> float:
        """When a request (a goal, a service call) arrives, s: now, on the node's clock."""
        return rospy.get_time()

    def heard(self, name: str, stamp: float) -> None:
        """An input of ``name`` stamped ``stamp`` (s) was heard (nothing to wait for free running)."""

    def wait(self, now: float, names: Sequence[str]) -> bool:
        """Before a tick's computation: nothing to wait for."""
        return True

    def start_ticks(self, rate: float, tick: Callable[[], None]) -> Union[rospy.Timer, ClockTicks]:
        """``tick`` at ``rate`` Hz of the node's clock; reset=True: when /clock jumps back (bag loop, sim reset)
        the timer restarts instead of dying."""
        return rospy.Timer(rospy.Duration(1.0 / rate), lambda _event: tick(), reset=True)

    def said(self, linear: float, angular: float, now: float) -> None:
        """A tick's command (m/s, rad/s): only a lockstep simulator is told."""

    def fixes(self, lock: threading.Lock) -> Union[ImmediateFixes, LockstepFixes]:
        """How the node takes GNSS fixes."""
        return ImmediateFixes()

    def watch_commands(self, topic: str, on_command: CommandCallback) -> None:
        """Listen to the commands the robot executes on ``topic`` (geometry_msgs/Twist), timed on arrival."""
        rospy.Subscriber(topic, Twist, lambda msg: on_command(msg.linear.x, msg.angular.z, rospy.get_time()),
                         queue_size=10)

    def after_previous_command(self, stamp: rospy.Time) -> float:
        """When a sensor message stamped ``stamp`` is taken to arrive, behind the command it follows: now."""
        return rospy.get_time()


class Lockstep:
    """Lockstep: stamps decide, and the node waits, at each tick, for its inputs of that instant."""

    def __init__(self, timeout: float) -> None:
        self.inputs = LockstepInputs(timeout)
        self.stamped: Optional[rospy.Publisher] = None
        self.previous_stamp: Optional[float] = None   # after_previous_command's last message (s)

    def arrival(self, stamp: rospy.Time) -> float:
        """Its stamp, which does not depend on which thread ran first."""
        return stamp.to_sec()

    def request_time(self) -> float:
        """Now, or the newest input's stamp if later: the simulator sends an instant's sensors before its
        /clock, so between the two a request would find its inputs "from the future", and not fresh."""
        return max(rospy.get_time(), self.inputs.newest())

    def heard(self, name: str, stamp: float) -> None:
        self.inputs.heard(name, stamp)

    def wait(self, now: float, names: Sequence[str]) -> bool:
        """Until each of ``names`` heard so far carries the tick's instant ``now`` (s); False when it timed out."""
        return self.inputs.wait(now, names)

    def start_ticks(self, rate: float, tick: Callable[[], None]) -> Union[rospy.Timer, ClockTicks]:
        """Ticks from /clock itself, on the simulator's boundaries, after the hello it waits for."""
        self.stamped = lockstep_hello()
        return ClockTicks(rate, tick)

    def said(self, linear: float, angular: float, now: float) -> None:
        """Every tick, idle or not: the lockstep simulator steps on when it has the tick's command."""
        if self.stamped is not None:
            publish_stamped_command(self.stamped, linear, angular, rospy.Time.from_sec(now))

    def fixes(self, lock: threading.Lock) -> Union[ImmediateFixes, LockstepFixes]:
        return LockstepFixes(lock, self.inputs.timeout)

    def watch_commands(self, topic: str, on_command: CommandCallback) -> None:
        """The commands the simulator executes, stamped by their tick (COMMAND_TOPIC; ``topic`` is the robot's)."""
        def on_stamped(msg: TwistStamped) -> None:
            stamp = msg.header.stamp.to_sec()
            on_command(msg.twist.linear.x, msg.twist.angular.z, stamp)
            self.inputs.heard("command", stamp)

        rospy.Subscriber(COMMAND_TOPIC, TwistStamped, on_stamped, queue_size=100, tcp_nodelay=True)

    def after_previous_command(self, stamp: rospy.Time) -> float:
        """Its stamp, once the command of the tick before it has been heard: the stand-still hold sees, for the
        IMU message of each tick, the command of the tick before, whatever order the connections' threads run in."""
        now = stamp.to_sec()
        previous, self.previous_stamp = self.previous_stamp, now
        if previous is not None and now > previous:
            self.inputs.wait(previous, ("command",), unheard_too=True)
        return now


Timing = Union[FreeRunning, Lockstep]


def timing_for(config: LockstepConfig) -> Timing:
    """The node's timing, from its ~lockstep parameters."""
    return Lockstep(config.lockstep_timeout) if config.lockstep else FreeRunning()
