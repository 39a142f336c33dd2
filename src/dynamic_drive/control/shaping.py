"""Output shaping, the same for every control law: the angular command is rate limited against the last one and
saturated; a command that is not finite is taken as a stop.

ROS-free; rad/s, rad/s^2, s.
"""
import math
from typing import Tuple

from dynamic_drive.control.config import ControlConfig
from dynamic_drive.control.laws import clamp


class CommandShaper:
    """The last command sent (linear m/s, angular rad/s), and the shaping of the next against it."""

    def __init__(self) -> None:
        self.linear = 0.0
        self.angular = 0.0

    def halt(self) -> None:
        """The robot was told to stop: the next command is limited against a zero one."""
        self.linear = self.angular = 0.0

    def shape(self, linear: float, angular: float, dt: float, cfg: ControlConfig) -> Tuple[float, float]:
        """The command sent for the law's (``linear``, ``angular``), ``dt`` s after the last: ``angular``
        changed by at most ``max_angular_accel * dt`` (not limited when ``dt`` is 0) and within
        ``max_angular``; a command that is not finite is taken as (0, 0)."""
        # Unreachable with finite inputs; checked before the limits, which would turn a NaN into a full turn.
        if not (math.isfinite(linear) and math.isfinite(angular)):
            linear = angular = 0.0
        if dt > 0.0:
            angular = self.angular + clamp(angular - self.angular, cfg.max_angular_accel * dt)
        angular = clamp(angular, cfg.max_angular)
        self.linear, self.angular = linear, angular
        return linear, angular
