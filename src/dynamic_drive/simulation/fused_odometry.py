"""``odometry/filtered`` as a stock Husky has it: robot_localization's EKF as husky_control's localization.yaml
sets it up, modelled by the properties of its output (robot_localization is not packaged in Debian). ROS-free;
time (s) is passed in.

localization.yaml: ``two_d_mode: true``, 50 Hz, world_frame odom; ``odom0`` (husky_velocity_controller/odom)
x, y, z and yaw, differential; ``imu0`` (imu/data) roll, pitch, yaw and their rates, differential. So:

- it is planar (z, roll and pitch 0) and starts at the origin of odom with yaw 0;
- each update moves it by the wheel odometry's displacement since the last one, in the robot's own frame:
  wheel odometry integrates the wheels' speeds, so that displacement is the travel along the robot's heading
  and never the sideways slide of a robot slipping down a cross slope;
- its heading changes as the IMU's does: husky_velocity_controller gives the wheel yaw a variance of 1000
  rad^2 (pose_covariance_diagonal), the IMU's orientation covariance is a few 1e-5 rad^2, and the EKF's gain
  weighs the two by them: the fused heading follows the IMU;
- its covariance only grows (no absolute measurement): here the process noise robot_localization's default
  ``process_noise_covariance`` sets (x, y 0.05, yaw 0.06 per second), integrated.

What this leaves out: the EKF's small lag behind its inputs and the wheel yaw's share (1e-8 of the IMU's).
"""
import math
from dataclasses import dataclass
from typing import Optional, Tuple

from dynamic_drive.geometry import angle_diff

PROCESS_NOISE = (0.05, 0.05, 0.06)   # robot_localization's default process noise of x, y, yaw (per second)


@dataclass(frozen=True)
class FusedPose:
    """x, y (m), yaw (rad) in odom; forward speed (m/s) and yaw rate (rad/s) in base_link; variances of x, y
    (m^2) and yaw (rad^2)."""

    x: float
    y: float
    yaw: float
    linear: float
    angular: float
    variances: Tuple[float, float, float]


class FusedOdometry:
    """Feed it the wheel odometry's pose and the IMU's heading at each update (:meth:`update`)."""

    def __init__(self) -> None:
        self.x = self.y = self.yaw = 0.0
        self._variances = [0.0, 0.0, 0.0]
        self._wheel: Optional[Tuple[float, float, float]] = None
        self._imu_yaw: Optional[float] = None
        self._time: Optional[float] = None

    def update(self, now: float, wheel: Tuple[float, float, float], imu_yaw: float, linear: float,
               angular: float) -> FusedPose:
        """The filter's output at ``now`` (s) from the wheel odometry's pose ``wheel`` (x m, y m, yaw rad, its
        own odom frame), the IMU's yaw (rad), the wheel odometry's forward speed (m/s) and the IMU's yaw rate
        (rad/s)."""
        if self._wheel is not None and self._imu_yaw is not None and self._time is not None:
            wx, wy, wyaw = self._wheel
            dx, dy = wheel[0] - wx, wheel[1] - wy
            # The wheels' displacement in the robot's frame at the last update (differential mode)...
            forward = math.cos(wyaw) * dx + math.sin(wyaw) * dy
            sideways = -math.sin(wyaw) * dx + math.cos(wyaw) * dy
            turn = angle_diff(imu_yaw, self._imu_yaw)
            # ... applied along the fused heading, taken at the middle of the step.
            heading = self.yaw + turn / 2.0
            self.x += math.cos(heading) * forward - math.sin(heading) * sideways
            self.y += math.sin(heading) * forward + math.cos(heading) * sideways
            self.yaw = angle_diff(self.yaw + turn, 0.0)
            dt = max(0.0, now - self._time)
            for axis, noise in enumerate(PROCESS_NOISE):
                self._variances[axis] += noise * dt
        self._wheel, self._imu_yaw, self._time = wheel, imu_yaw, now
        return FusedPose(self.x, self.y, self.yaw, linear, angular,
                         (self._variances[0], self._variances[1], self._variances[2]))
