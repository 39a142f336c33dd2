"""odometry/filtered as the Husky's EKF gives it (simulation.fused_odometry): wheel travel along the IMU's
heading, blind to sliding."""
import math

import pytest

from dynamic_drive.simulation.fused_odometry import FusedOdometry


def test_it_follows_the_imus_heading_and_the_wheels_travel():
    ekf = FusedOdometry()
    # The wheels say: straight on along their own x, 1 m per step; the IMU: turned by 90 deg after step 2.
    for k in range(5):
        yaw = 0.0 if k <= 2 else math.pi / 2.0
        pose = ekf.update(float(k), (float(k), 0.0, 0.0), yaw, 1.0, 0.0)
    assert (pose.x, pose.y) == pytest.approx((2.0 + math.cos(math.pi / 4.0), math.sin(math.pi / 4.0) + 1.0))
    assert pose.yaw == pytest.approx(math.pi / 2.0)


def test_a_sideways_slide_the_wheels_do_not_see_is_not_in_it():
    ekf = FusedOdometry()
    # Ground truth slides 1 m sideways while the wheels (and so wheel odometry) roll 1 m forward.
    ekf.update(0.0, (0.0, 0.0, 0.0), 0.0, 1.0, 0.0)
    pose = ekf.update(1.0, (1.0, 0.0, 0.0), 0.0, 1.0, 0.0)
    assert (pose.x, pose.y) == pytest.approx((1.0, 0.0))


def test_its_covariance_only_grows():
    ekf = FusedOdometry()
    variances = [ekf.update(t, (t, 0.0, 0.0), 0.0, 1.0, 0.0).variances for t in (0.0, 1.0, 2.0)]
    assert variances[0] == (0.0, 0.0, 0.0) and variances[1][0] < variances[2][0]
