"""The sensor models (simulation.sensors): the IMU and GNSS."""
import math

import pytest

from dynamic_drive.geometry import rotate
from dynamic_drive.simulation.sensors import DATUM, EARTH_RADIUS, GRAVITY, ImuModel, ImuNoise, navsat_from_xyz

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
    assert readings[0].orientation_covariance[0] == pytest.approx(ImuNoise().orientation_noise ** 2)


def test_navsat_is_a_tangent_plane_around_the_datum():
    lat, lon, alt = navsat_from_xyz(0.0, math.radians(0.001) * EARTH_RADIUS, 2.0)
    assert lat == pytest.approx(DATUM[0] + 0.001, abs=1e-12) and lon == DATUM[1] and alt == DATUM[2] + 2.0
