"""The two cores wired as the nodes wire them (pipeline)."""
import math

import pytest

from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.pipeline import DrivePipeline


def yaw_quaternion(yaw):
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def test_the_first_orientation_starts_the_line_and_later_ones_steer():
    pipeline = DrivePipeline(controller=ControllerConfig(control=ControlConfig(autostart=True, mode="pid", speed=0.5)))
    first = pipeline.on_imu(*yaw_quaternion(0.3), 0.0, 0.0)
    assert first.yaw_initial_captured and first.yaw_initial == pytest.approx(0.3)
    assert pipeline.tick(0.0).linear == 0.5
    pipeline.on_imu(*yaw_quaternion(0.35), 0.0, 0.02)   # turned left of the line
    assert pipeline.tick(0.02).angular < 0.0            # so it steers right
    assert pipeline.on_imu(float("nan"), 0.0, 0.0, 1.0, 0.0, 0.04) is None


def test_the_command_the_base_receives_holds_the_yaw_when_it_stands_still():
    pipeline = DrivePipeline()
    pipeline.on_imu(*yaw_quaternion(0.0), 0.0, 0.0)
    pipeline.on_cmd_vel(0.0, 0.0, 0.01)
    assert pipeline.on_imu(*yaw_quaternion(0.2), 0.0, 0.02).held


def test_a_teleop_pipeline_cannot_be_ticked():
    pipeline = DrivePipeline()
    pipeline.on_odom(1.0, 2.0, 0.0)    # nothing to feed: ignored
    with pytest.raises(RuntimeError):
        pipeline.tick(0.0)
