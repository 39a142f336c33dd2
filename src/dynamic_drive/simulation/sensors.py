"""Sensor models: an IMU like hector_gazebo's (gaussian noise plus a drifting bias), and GNSS. ROS-free.

IMU values are in the IMU frame (= base_link orientation here), REP-145: orientation of the IMU frame in
the world (ENU), angular velocity (rad/s) and linear acceleration (m/s^2, with gravity: +9.81 on z at rest).
Rates and accelerations are computed over the publish period (the mean over it), as a real IMU's filter does.
"""
import math
import random
from dataclasses import dataclass, fields
from typing import List, Optional, Sequence, Tuple

from dynamic_drive.geometry import GRAVITY, Quat, Vec, quat_conjugate, quat_multiply, rotate
from dynamic_drive.params import param


def quat_from_rotation_vector(rx: float, ry: float, rz: float) -> Quat:
    angle = math.sqrt(rx * rx + ry * ry + rz * rz)
    if angle < 1e-12:
        return (rx / 2.0, ry / 2.0, rz / 2.0, 1.0)
    s = math.sin(angle / 2.0) / angle
    return (rx * s, ry * s, rz * s, math.cos(angle / 2.0))


def rotation_vector(q: Quat) -> Vec:
    """Axis * angle (rad) of unit quaternion ``q`` (shortest rotation)."""
    x, y, z, w = q
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return 2.0 * x, 2.0 * y, 2.0 * z
    angle = 2.0 * math.atan2(s, w)
    return x / s * angle, y / s * angle, z / s * angle


class HectorError:
    """hector_gazebo_plugins' SensorModel for one axis: an offset, a bias that drifts (its update, as written
    there: bias -= dt * (bias * drift_frequency + N(0, sqrt(2 drift_frequency) drift))) and white noise."""

    def __init__(self, rng: random.Random, noise: float, drift: float = 0.0, drift_frequency: float = 1.0 / 3600.0,
                 offset: float = 0.0) -> None:
        self.rng, self.noise, self.drift, self.drift_frequency, self.offset = rng, noise, drift, drift_frequency, offset
        self.bias = 0.0
        self.current = 0.0   # the error of the last update (getCurrentError)

    def __call__(self, dt: float) -> float:
        if self.drift > 0.0:
            kick = self.rng.gauss(0.0, math.sqrt(2.0 * self.drift_frequency) * self.drift)
            self.bias -= dt * (self.bias * self.drift_frequency + kick)
        self.current = self.offset + self.bias + (self.rng.gauss(0.0, self.noise) if self.noise > 0.0 else 0.0)
        return self.current


@dataclass(frozen=True)
class ImuNoise:
    """An IMU's errors, as hector_gazebo_ros_imu makes them (units per axis): white noise and a drifting bias
    on the rates and accelerations; roll and pitch err as the accelerometer's error tilts gravity, yaw by
    its own error model. Defaults: husky_description's plugin block as Noetic's plugin reads it (it reads
    ``yaw*``; husky.urdf.xacro sets ``heading*``, so yaw has no error)."""

    rate_noise: float = param(0.005, "angular velocity white noise, rad/s (1 sigma)", 0.0, 10.0)
    rate_drift: float = param(0.005, "angular velocity bias drift, rad/s (hector's rateDrift)", 0.0, 10.0)
    accel_noise: float = param(0.005, "linear acceleration white noise, m/s^2 (1 sigma)", 0.0, 100.0)
    accel_drift: float = param(0.005, "linear acceleration bias drift, m/s^2 (hector's accelDrift)", 0.0, 100.0)
    yaw_noise: float = param(0.0, "yaw white noise, rad (1 sigma)", 0.0, 1.0)
    yaw_drift: float = param(0.0, "yaw bias drift, rad (hector's yawDrift)", 0.0, 1.0)
    drift_frequency: float = param(1.0 / 3600.0, "the biases' drift frequency, Hz (hector's default)", 0.0, 10.0)

    @property
    def silent(self) -> bool:
        """No error at all: the readings are the truth's, whatever the seed. Every field but the drift frequency
        is an error's size; a field added later counts as one unless named here (erring towards "not silent",
        which only keeps a campaign's repeats)."""
        return not any(getattr(self, f.name) for f in fields(self) if f.name != "drift_frequency")


HUSKY_IMU = ImuNoise()   # husky_description: rate and accel noise and drift 0.005; heading* (unread): none
SILENT_IMU = ImuNoise(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)   # turtlebot3: gazebo_ros_imu, gaussianNoise 0


@dataclass
class ImuReading:
    orientation: Quat
    angular_velocity: Vec
    linear_acceleration: Vec
    orientation_covariance: List[float]
    angular_velocity_covariance: List[float]
    linear_acceleration_covariance: List[float]


def _diagonal(values: Sequence[float]) -> List[float]:
    return [values[0], 0.0, 0.0, 0.0, values[1], 0.0, 0.0, 0.0, values[2]]


def _with_errors(values: Vec, errors: Sequence[HectorError], dt: float) -> Vec:
    """Each axis plus its own error process, sampled x, y, z in that order (the noise sequence is the seed's)."""
    x = values[0] + errors[0](dt)
    y = values[1] + errors[1](dt)
    return x, y, values[2] + errors[2](dt)


def attitude_error(gravity_body: Vec, accel_error: Vec) -> Quat:
    """hector's pseudo-AHRS: the rotation that turns the body's gravity vector (m/s^2) onto gravity plus the
    accelerometer's current error, as a quaternion (x, y, z, w)."""
    gx, gy, gz = gravity_body
    ex, ey, ez = accel_error
    tx, ty, tz = gx + ex, gy + ey, gz + ez
    normalization = math.sqrt(tx * tx + ty * ty + tz * tz) * math.sqrt(gx * gx + gy * gy + gz * gz)
    if normalization <= 0.0:
        return (0.0, 0.0, 0.0, 1.0)
    cos_alpha = (tx * gx + ty * gy + tz * gz) / normalization
    scale = math.sqrt(abs((1.0 - cos_alpha) / 2.0)) / normalization
    nx, ny, nz = gy * ez - gz * ey, gz * ex - gx * ez, gx * ey - gy * ex
    return (nx * scale, ny * scale, nz * scale, math.sqrt(abs((1.0 + cos_alpha) / 2.0)))


class ImuModel:
    """Turns the true orientation and world velocity, sampled at each publish, into an ImuReading with
    hector_gazebo_ros_imu's errors."""

    def __init__(self, noise: ImuNoise, seed: int = 0) -> None:
        self.noise = noise
        rng = random.Random(seed)
        f = noise.drift_frequency
        self.rate = [HectorError(rng, noise.rate_noise, noise.rate_drift, f) for _ in range(3)]
        self.accel = [HectorError(rng, noise.accel_noise, noise.accel_drift, f) for _ in range(3)]
        self.yaw = HectorError(rng, noise.yaw_noise, noise.yaw_drift, f)
        self._previous: Optional[Tuple[float, Quat, Vec]] = None   # (time, orientation, world velocity)

    def measure(self, now: float, orientation: Quat, velocity_world: Vec) -> ImuReading:
        """``orientation``: true IMU frame in world; ``velocity_world``: true IMU velocity, m/s."""
        angular: Vec = (0.0, 0.0, 0.0)
        accel_world = (0.0, 0.0, GRAVITY)
        dt = 0.0
        if self._previous is not None and now > self._previous[0]:
            t0, q0, v0 = self._previous
            dt = now - t0
            # Mean body rate over the period: the rotation from the last orientation to this one, in body axes.
            delta = quat_multiply(quat_conjugate(q0), orientation)
            rx, ry, rz = rotation_vector(delta)
            angular = (rx / dt, ry / dt, rz / dt)
            accel_world = ((velocity_world[0] - v0[0]) / dt, (velocity_world[1] - v0[1]) / dt,
                           (velocity_world[2] - v0[2]) / dt + GRAVITY)
        self._previous = (now, orientation, velocity_world)
        to_body = quat_conjugate(orientation)
        specific_force = rotate(to_body, accel_world)   # into the IMU frame
        n = self.noise
        rates = _with_errors(angular, self.rate, dt)
        accels = _with_errors(specific_force, self.accel, dt)
        yaw_error = self.yaw(dt)
        # hector: attitude error (world side, from the accelerometer's error) * orientation * heading error.
        current = (self.accel[0].current, self.accel[1].current, self.accel[2].current)
        tilt = attitude_error(rotate(to_body, (0.0, 0.0, -GRAVITY)), current)
        heading = (0.0, 0.0, math.sin(yaw_error / 2.0), math.cos(yaw_error / 2.0))
        q = quat_multiply(quat_multiply(tilt, orientation), heading)
        tilt_variance = max(n.accel_noise / GRAVITY, 1e-9) ** 2
        return ImuReading(
            orientation=q,
            angular_velocity=rates,
            linear_acceleration=accels,
            orientation_covariance=_diagonal([tilt_variance, tilt_variance, n.yaw_noise ** 2]),
            angular_velocity_covariance=_diagonal([max(n.rate_noise, 1e-9) ** 2] * 3),
            linear_acceleration_covariance=_diagonal([max(n.accel_noise, 1e-9) ** 2] * 3),
        )
