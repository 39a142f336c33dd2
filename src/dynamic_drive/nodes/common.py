"""Helpers shared by the nodes: private parameters with validation, clean exits."""
import sys
from typing import Any, Dict, Iterable

import rospy

from dynamic_drive.params import ParameterError, ParamSpec, validate


def load_params(specs: Iterable[ParamSpec]) -> Dict[str, Any]:
    """Read ``~name`` for every spec, validate, and exit (status 2) with a message naming a bad parameter."""
    specs = list(specs)
    raw = {spec.name: rospy.get_param("~" + spec.name, spec.default) for spec in specs}
    try:
        return validate(specs, raw)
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

