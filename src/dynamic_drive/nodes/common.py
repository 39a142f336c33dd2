"""rospy helpers shared by the nodes (not a node itself): validated private parameters, clean start-up failures,
publishers, a last zero Twist that no tick follows, throttled warnings, /tf_static's mounts."""
import sys
import threading
import warnings
from dataclasses import dataclass
from typing import Any, Callable, List, NamedTuple, Optional, Tuple, Type

import rospy
from tf2_msgs.msg import TFMessage

from dynamic_drive import params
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
