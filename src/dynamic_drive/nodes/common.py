"""rospy helpers shared by the nodes (not a node itself): validated private parameters, clean start-up failures,
publishers."""
import sys
import warnings
from dataclasses import dataclass
from typing import Any, Optional, Type

import rospy

from dynamic_drive import params
from dynamic_drive.params import Config, ParameterError, param

WARN_PERIOD = 5.0   # s between repeated (throttled) warnings of one kind, in every node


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
