"""The sensor models (simulation.sensors): the IMU and GNSS."""
import math

import pytest

from dynamic_drive.geometry import rotate
from dynamic_drive.orientation import euler_from_quaternion
from dynamic_drive.simulation.sensors import (
    GRAVITY,
    HUSKY_IMU,
    HectorError,
    ImuModel,
    ImuNoise,
    attitude_error,
)

SILENT = ImuNoise(0, 0, 0, 0, 0, 0, 0)


def test_at_rest_the_imu_reads_gravity_in_its_own_frame():
    imu = ImuModel(SILENT)
    pitched = (0.0, math.sin(0.1), 0.0, math.cos(0.1))     # 0.2 rad nose down about y
    imu.measure(0.0, pitched, (0.0, 0.0, 0.0))
    reading = imu.measure(0.02, pitched, (0.0, 0.0, 0.0))
    expected = rotate((0.0, -math.sin(0.1), 0.0, math.cos(0.1)), (0.0, 0.0, GRAVITY))
    assert reading.linear_acceleration == pytest.approx(expected, abs=1e-12)
    assert reading.angular_velocity == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


def test_a_turn_reads_as_the_mean_rate_over_the_period_and_noise_is_seeded():
    imu = ImuModel(SILENT)
    imu.measure(0.0, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0))
    turned = imu.measure(0.5, (0.0, 0.0, math.sin(0.05), math.cos(0.05)), (0.0, 0.0, 0.0))
    assert turned.angular_velocity[2] == pytest.approx(0.2)
    readings = [ImuModel(ImuNoise(), seed=4).measure(0.0, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0)) for _ in range(2)]
    assert readings[0] == readings[1]
    # hector's covariances: roll and pitch from the accelerometer's noise over g, yaw from its own (0 here).
    assert readings[0].orientation_covariance[0] == pytest.approx((ImuNoise().accel_noise / GRAVITY) ** 2)
    assert readings[0].orientation_covariance[8] == 0.0


def test_roll_and_pitch_err_as_the_accelerometer_error_tilts_gravity_and_yaw_has_none_on_the_husky():
    # hector_gazebo_ros_imu: the attitude error turns gravity onto gravity + the accelerometer's current error.
    # As the plugin writes it, the quaternion's vector part is (g x e) / (|g| |g + e|) * sin(alpha / 2): of
    # second order in the tilt alpha = |e| / g, so a tilt of alpha reads as about alpha ** 2.
    alpha = math.atan2(0.05, GRAVITY)
    x, y, z, w = attitude_error((0.0, 0.0, -GRAVITY), (0.05, 0.0, 0.0))
    assert (x, z) == (0.0, 0.0) and w == pytest.approx(math.cos(alpha / 2.0))
    assert y == pytest.approx(-math.sin(alpha) * math.sin(alpha / 2.0), rel=1e-9)
    imu = ImuModel(HUSKY_IMU, seed=3)
    level = (0.0, 0.0, 0.0, 1.0)
    angles = [euler_from_quaternion(*imu.measure(0.02 * k, level, (0.0, 0.0, 0.0)).orientation) for k in range(500)]
    assert 0.0 < max(abs(a[0]) for a in angles) < (HUSKY_IMU.accel_noise / GRAVITY) ** 2 * 20
    assert max(abs(a[2]) for a in angles) < 1e-9   # the Husky's heading* parameters are not read: no yaw error


def test_the_bias_drifts_as_hectors_sensor_model_writes_it():
    import random
    error = HectorError(random.Random(1), noise=0.0, drift=1.0, drift_frequency=0.5)
    kicks = random.Random(1)
    bias = 0.0
    for _ in range(100):
        bias -= 0.1 * (bias * 0.5 + kicks.gauss(0.0, math.sqrt(2.0 * 0.5) * 1.0))
        assert error(0.1) == pytest.approx(bias, abs=1e-15)




def test_an_imu_is_silent_exactly_when_every_error_is_zero():
    # campaign.grid drops the repeats of a run whose IMU is silent: an error left out of `silent` would drop
    # repeats that the seed does change.
    import dataclasses

    assert SILENT.silent and dataclasses.replace(SILENT, drift_frequency=1.0).silent
    assert not HUSKY_IMU.silent
    errors = [f.name for f in dataclasses.fields(ImuNoise) if f.name != "drift_frequency"]
    assert len(errors) == 6
    for name in errors:
        assert not dataclasses.replace(SILENT, **{name: 1e-6}).silent, name
