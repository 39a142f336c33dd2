"""Sensor models: an IMU like hector_gazebo's (gaussian noise plus a drifting bias), and GNSS. ROS-free.

IMU values are in the IMU frame (= base_link orientation here), REP-145: orientation of the IMU frame in
the world (ENU), angular velocity (rad/s) and linear acceleration (m/s^2, with gravity: +9.81 on z at rest).
Rates and accelerations are computed over the publish period (the mean over it), as a real IMU's filter does.
"""
import math
import random
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

from dynamic_drive.geometry import Quat, Vec, quat_conjugate, quat_multiply, rotate
from dynamic_drive.params import param

GRAVITY = 9.80665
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


class GaussMarkov:
    """hector_gazebo's sensor error: white noise plus a bias that drifts (first-order Gauss-Markov)."""

    def __init__(self, rng: random.Random, noise: float, drift: float = 0.0, drift_frequency: float = 1.0 / 3600.0,
                 offset: float = 0.0) -> None:
        self.rng, self.noise, self.drift, self.drift_frequency = rng, noise, drift, drift_frequency
        self.bias = offset

    def __call__(self, dt: float) -> float:
        if self.drift > 0.0 and dt > 0.0:
            keep = math.exp(-dt * self.drift_frequency)
            self.bias = keep * self.bias + math.sqrt(1.0 - keep * keep) * self.rng.gauss(0.0, self.drift)
        return self.bias + (self.rng.gauss(0.0, self.noise) if self.noise > 0.0 else 0.0)


@dataclass(frozen=True)
class ImuNoise:
    """The IMU's errors, as hector_gazebo's: white noise plus a drifting bias (random walk, 1 h correlation)."""

    rate_noise: float = param(0.005, "angular velocity noise, rad/s", 0.0, 10.0)
    accel_noise: float = param(0.005, "linear acceleration noise, m/s^2", 0.0, 100.0)
    rate_drift: float = param(0.0, "angular velocity bias random walk, rad/s (1 sigma)", 0.0, 10.0)
    accel_drift: float = param(0.0, "linear acceleration bias random walk, m/s^2 (1 sigma)", 0.0, 100.0)
    # ~ the thesis's Gazebo IMU: orientation_covariance 2.6e-7 rad^2
    orientation_noise: float = param(5.1e-4, "roll and pitch noise, rad", 0.0, 1.0)
    yaw_noise: float = param(5.1e-4, "yaw noise, rad", 0.0, 1.0)
    yaw_drift: float = param(0.0, "yaw bias random walk, rad (1 sigma)", 0.0, 1.0)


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


def _with_errors(values: Vec, errors: Sequence[GaussMarkov], dt: float) -> Vec:
    """Each axis plus its own error process, sampled x, y, z in that order (the noise sequence is the seed's)."""
    x = values[0] + errors[0](dt)
    y = values[1] + errors[1](dt)
    return x, y, values[2] + errors[2](dt)


class ImuModel:
    """Turns the true orientation and world velocity, sampled at each publish, into an ImuReading."""

    def __init__(self, noise: ImuNoise, seed: int = 0) -> None:
        self.noise = noise
        rng = random.Random(seed)
        self.rate = [GaussMarkov(rng, noise.rate_noise, noise.rate_drift) for _ in range(3)]
        self.accel = [GaussMarkov(rng, noise.accel_noise, noise.accel_drift) for _ in range(3)]
        self.tilt = [GaussMarkov(rng, noise.orientation_noise) for _ in range(2)]
        self.yaw = GaussMarkov(rng, noise.yaw_noise, noise.yaw_drift)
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
        specific_force = rotate(quat_conjugate(orientation), accel_world)   # into the IMU frame
        n = self.noise
        error = quat_from_rotation_vector(self.tilt[0](dt), self.tilt[1](dt), self.yaw(dt))
        q = quat_multiply(error, orientation)   # error applied in the world frame: yaw error is about world z
        return ImuReading(
            orientation=q,
            angular_velocity=_with_errors(angular, self.rate, dt),
            linear_acceleration=_with_errors(specific_force, self.accel, dt),
            orientation_covariance=_diagonal([max(n.orientation_noise, 1e-9) ** 2] * 2 + [max(n.yaw_noise, 1e-9) ** 2]),
            angular_velocity_covariance=_diagonal([max(n.rate_noise, 1e-9) ** 2] * 3),
            linear_acceleration_covariance=_diagonal([max(n.accel_noise, 1e-9) ** 2] * 3),
        )


# GNSS: a local tangent plane around a datum (Coimbra, where the thesis was written), WGS-84 sphere radius.
EARTH_RADIUS = 6378137.0
DATUM = (40.2069, -8.4254, 60.0)   # latitude deg, longitude deg, altitude m


def navsat_from_xyz(x: float, y: float, z: float, datum: Tuple[float, float, float] = DATUM) -> Vec:
    """(latitude deg, longitude deg, altitude m) of ENU (x east, y north, z up) m around ``datum``."""
    lat0, lon0, alt0 = datum
    lat = lat0 + math.degrees(y / EARTH_RADIUS)
    lon = lon0 + math.degrees(x / (EARTH_RADIUS * math.cos(math.radians(lat0))))
    return lat, lon, alt0 + z
