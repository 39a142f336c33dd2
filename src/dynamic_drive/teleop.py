"""The thesis's "Teleop" baseline as a core: a constant velocity command with no correction. ROS-free; time
passed in (s). The ``constant_cmd_vel`` node publishes what :meth:`ConstantCommand.command` returns.
"""
from dataclasses import dataclass
from typing import Optional, Tuple

from dynamic_drive.control.config import CONTROL_MODES
from dynamic_drive.geometry import Line, along_line, is_finite
from dynamic_drive.params import param

TELEOP = "teleop"   # the one name of the uncontrolled baseline: sim.launch's driver, campaign rows, tables
DRIVERS = (TELEOP,) + CONTROL_MODES   # what can drive a run: Teleop or a control2 mode


@dataclass(frozen=True)
class TeleopConfig:
    """Parameters of the constant_cmd_vel node."""

    speed: float = param(0.5, "linear.x, m/s", -5.0, 5.0)
    angular: float = param(0.0, "angular.z, rad/s", -10.0, 10.0)
    rate: float = param(20.0, "publish rate, Hz", 0.0, 1000.0, min_exclusive=True)
    duration: float = param(0.0, "drive this long (s), then publish zero Twists; 0 = forever", 0.0)
    distance: float = param(0.0, "drive this far along the start heading (m, from odom), then stop; 0 = unlimited",
                            0.0)


class ConstantCommand:
    """(speed, angular) until ``duration`` has passed or the robot is ``distance`` along its start heading."""

    def __init__(self, config: Optional[TeleopConfig] = None) -> None:
        self.config = config or TeleopConfig()
        self._start_time: Optional[float] = None
        self._origin: Optional[Line] = None
        self.along = 0.0   # m travelled along the start heading (from odom)

    def on_odom(self, x: float, y: float, yaw: float) -> None:
        """The robot's pose in the odom frame (m, rad); the first valid one is the start of the line."""
        if not is_finite(x, y, yaw):
            return
        if self._origin is None:
            self._origin = (x, y, yaw)
        self.along = abs(along_line(x, y, self._origin))

    def command(self, now: float) -> Tuple[float, float]:
        """(linear m/s, angular rad/s) for the tick at ``now``; the clock jumping back restarts the duration."""
        if self._start_time is None or now < self._start_time:
            self._start_time = now
        cfg = self.config
        in_time = cfg.duration == 0.0 or now - self._start_time < cfg.duration
        in_distance = cfg.distance == 0.0 or self.along < cfg.distance
        return (cfg.speed, cfg.angular) if in_time and in_distance else (0.0, 0.0)
