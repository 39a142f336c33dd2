"""The drive controller (simulation.drive)."""

import pytest

from dynamic_drive.simulation.drive import DiffDriveController, TrackDisturbance
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.sensors import ImuNoise

QUIET = dict(disturbance=TrackDisturbance(0.0, 0.0, 0.0), imu_model="custom", imu_noise=ImuNoise(0, 0, 0, 0, 0, 0, 0))


def test_drive_controller_refuses_nan_and_applies_limits():
    ctrl = DiffDriveController(ROBOTS["husky"], disturbance=TrackDisturbance(0.0, 0.0, 0.0))
    assert not ctrl.set_command(float("nan"), 0.0, 0.0)
    assert ctrl.wheel_speeds(0.0, 0.01) == (0.0, 0.0)
    ctrl.set_command(1.0, 0.0, 0.0)
    left, right = ctrl.wheel_speeds(0.01, 0.01)
    assert left == right == pytest.approx(0.03 / 0.1651)     # 3 m/s^2 for 10 ms
    ctrl.set_command(0.0, 2.0, 0.02)
    ctrl.wheel_speeds(0.02, 0.01)
    assert ctrl.angular == pytest.approx(0.06)                 # 6 rad/s^2 for 10 ms
