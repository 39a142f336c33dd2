"""Skid-steer drive as Clearpath's husky_velocity_controller (diff_drive_controller) does it, plus the
disturbances that make an uncontrolled robot drift, and wheel odometry. ROS-free; time passed in (s).
"""
import math
import random
from dataclasses import dataclass
from typing import Optional, Tuple

from angles import normalize_angle

from dynamic_drive.params import param
from dynamic_drive.simulation.robots import RobotSpec


def _limit(value: float, previous: float, max_value: float, max_rate: float, dt: float) -> float:
    value = max(-max_value, min(max_value, value))
    step = max_rate * dt
    return previous + max(-step, min(step, value - previous))


@dataclass(frozen=True)
class TrackDisturbance:
    """What pushes an uncontrolled robot off its line (seeded by the simulation's seed).

    ``yaw_rate_bias``: a speed-independent difference between the tracks (motor controller offset), added to
    the robot's own ``track_bias`` (the Turtlebot's is fitted to Table 6, docs/worlds.md); for experiments.
    ``traction_asymmetry``: a worn or muddy track, a drift proportional to distance.
    """

    yaw_rate_bias: float = param(0.0, "speed-independent track difference, (right - left track speed) / "
                                      "separation, rad/s, added to the robot's own (the Turtlebot's, fitted to the "
                                      "thesis's Table 6)", -1.0, 1.0)
    traction_asymmetry: float = param(0.0, "right/left achieved track speed ratio - 1 (the right track runs "
                                           "(1 + a/2) times, the left (1 - a/2) times the command)", -0.5, 0.5)
    traction_noise: float = param(0.0, "1 s correlated extra traction asymmetry, 1 sigma (ours, for Monte Carlo: "
                                       "Gazebo has none)", 0.0, 0.5)


class DiffDriveController:
    """cmd_vel -> wheel angular speeds (rad/s), with the controller's limits and its cmd_vel timeout."""

    def __init__(self, robot: RobotSpec, cmd_timeout: float = 0.25, max_linear: Optional[float] = None,
                 disturbance: Optional[TrackDisturbance] = None, seed: int = 0) -> None:
        self.robot = robot
        self.cmd_timeout = cmd_timeout
        self.max_linear = robot.max_linear if max_linear is None else max_linear
        self.disturbance = disturbance or TrackDisturbance()
        self._rng = random.Random(seed)
        self._noise = 0.0
        self._cmd: Tuple[float, float] = (0.0, 0.0)
        self._cmd_time: Optional[float] = None
        self.linear = 0.0     # m/s after limits
        self.angular = 0.0    # rad/s after limits

    def set_command(self, linear: float, angular: float, now: float) -> bool:
        """A cmd_vel received at ``now``. NaN/inf commands are refused (False): they never reach the wheels."""
        if not (math.isfinite(linear) and math.isfinite(angular)):
            return False
        self._cmd, self._cmd_time = (linear, angular), now
        return True

    def wheel_speeds(self, now: float, dt: float) -> Tuple[float, float]:
        """(left, right) wheel angular speeds in rad/s for the next ``dt`` s."""
        r = self.robot
        linear, angular = self._cmd
        if self._cmd_time is None or not (0.0 <= now - self._cmd_time <= self.cmd_timeout):
            linear = angular = 0.0   # no fresh command: stop, as diff_drive_controller does
        self.linear = _limit(linear, self.linear, self.max_linear, r.max_linear_accel, dt)
        self.angular = _limit(angular, self.angular, r.max_angular, r.max_angular_accel, dt)
        separation = r.wheel_separation * r.wheel_separation_multiplier
        d = self.disturbance
        moving = self.linear != 0.0 or self.angular != 0.0
        # Slowly varying traction noise: first-order Gauss-Markov with a 1 s correlation time (none drawn without
        # it: the generator serves nothing else, and a step costs less).
        if d.traction_noise:
            keep = math.exp(-dt / 1.0)
            self._noise = keep * self._noise + math.sqrt(1.0 - keep * keep) * self._rng.gauss(0.0, d.traction_noise)
        asymmetry = d.traction_asymmetry + self._noise
        bias = (d.yaw_rate_bias + r.track_bias) * separation / 2.0 if moving else 0.0
        left = (self.linear - self.angular * separation / 2.0 - bias) * (1.0 - asymmetry / 2.0)
        right = (self.linear + self.angular * separation / 2.0 + bias) * (1.0 + asymmetry / 2.0)
        return left / r.wheel_radius, right / r.wheel_radius


class WheelOdometry:
    """Dead reckoning from the wheels' measured speeds, like diff_drive_controller's odom: drifts with slip."""

    def __init__(self, robot: RobotSpec, x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> None:
        self.robot = robot
        self.x, self.y, self.yaw = x, y, yaw
        self.linear = 0.0
        self.angular = 0.0

    def update(self, left: float, right: float, dt: float) -> None:
        """``left``/``right``: mean measured wheel speeds of each side (rad/s) over ``dt`` s."""
        r = self.robot
        v_left, v_right = left * r.wheel_radius, right * r.wheel_radius
        self.linear = (v_left + v_right) / 2.0
        self.angular = (v_right - v_left) / (r.wheel_separation * r.wheel_separation_multiplier)
        heading = self.yaw + self.angular * dt / 2.0   # midpoint integration
        self.x += self.linear * math.cos(heading) * dt
        self.y += self.linear * math.sin(heading) * dt
        self.yaw = normalize_angle(self.yaw + self.angular * dt)
