"""Static frames and an IMU's orientation turned into the robot's (frames)."""
import pytest
from tf.transformations import euler_from_quaternion, quaternion_from_euler, quaternion_multiply

from dynamic_drive.frames import ImuMount, MountConfig, StaticFrames, imu_to_base


def test_an_imu_mounted_upside_down_and_yawed_gives_the_bases_attitude():
    mount = tuple(quaternion_from_euler(3.14159265358979, 0.0, 1.5707963267948966))   # upside down, 90 deg
    base = tuple(quaternion_from_euler(0.1, -0.2, 0.3))
    imu = tuple(quaternion_multiply(base, mount))   # what the IMU reports: its own frame in the world
    frames = StaticFrames()
    assert frames.add("base_link", "imu_link", mount)
    got = euler_from_quaternion(imu_to_base(imu, frames.rotation("base_link", "imu_link")))
    assert got == pytest.approx((0.1, -0.2, 0.3), abs=1e-9)


def test_chains_compose_and_unknown_frames_have_no_rotation():
    frames = StaticFrames()
    half = tuple(quaternion_from_euler(0.0, 0.0, 0.25))
    frames.add("base_link", "mast", half)
    frames.add("/mast", "/imu", half)          # tf's leading slashes are ignored
    got = frames.rotation("base_link", "imu")
    assert euler_from_quaternion(got)[2] == pytest.approx(0.5)
    assert frames.rotation("base_link", "base_link") == (0.0, 0.0, 0.0, 1.0)
    assert frames.rotation("base_link", "camera") is None
    assert not frames.add("base_link", "bad", (0.0, 0.0, 0.0, 0.0))
    assert not frames.add("base_link", "nan", (float("nan"), 0.0, 0.0, 1.0))
    frames.add("a", "b", half)
    frames.add("b", "a", half)                 # a loop is no path to the base
    assert frames.rotation("base_link", "a") is None


def test_the_mount_turns_other_frames_and_passes_the_base_and_bad_input_on():
    mount = ImuMount(MountConfig(base_frame="/base_link"))
    nan = (float("nan"), 0.0, 0.0, 1.0)
    quarter = tuple(quaternion_from_euler(0.0, 0.0, 0.25))
    assert mount.to_base("base_link", quarter) == quarter and mount.to_base("", quarter) == quarter
    assert mount.to_base("imu_link", quarter) is None            # no transform yet: dropped by the caller
    mount.frames.add("base_link", "imu_link", quarter)
    assert euler_from_quaternion(mount.to_base("/imu_link", quarter))[2] == pytest.approx(0.0, abs=1e-12)
    assert mount.to_base("imu_link", nan) is nan                # the orientation core counts it


def test_world_odom_base_is_the_true_pose_with_odom_level_and_the_base_at_odometrys_planar_pose():
    from dynamic_drive.frames import odom_tree
    from dynamic_drive.geometry import quat_multiply, rotate

    truth_xyz, truth_q = (12.0, -3.0, 5.4), tuple(quaternion_from_euler(0.05, -0.1, 1.2))
    odom_x, odom_y, odom_yaw = 11.5, -2.0, 1.1           # odometry has drifted
    (to_odom, odom_q), (in_odom, base_q) = odom_tree(truth_xyz, truth_q, odom_x, odom_y, odom_yaw, 5.0)
    composed_q = quat_multiply(odom_q, base_q)
    composed_xyz = [t + r for t, r in zip(to_odom, rotate(odom_q, in_odom))]
    assert composed_xyz == pytest.approx(truth_xyz, abs=1e-12)
    assert euler_from_quaternion(composed_q) == pytest.approx(euler_from_quaternion(truth_q), abs=1e-12)
    roll, pitch, _ = euler_from_quaternion(odom_q)
    assert (roll, pitch, to_odom[2]) == pytest.approx((0.0, 0.0, 5.0), abs=1e-12)   # odom is level, at 5 m
    assert in_odom[:2] == (odom_x, odom_y) and euler_from_quaternion(base_q)[2] == pytest.approx(odom_yaw)


def test_a_frames_origin_in_the_base_goes_through_its_chain_of_mounts():
    # The GNSS antenna's lever arm: a mast on a plate that is turned by 90 deg about z on the base.
    import math

    from dynamic_drive.frames import StaticFrames

    frames = StaticFrames()
    assert frames.add("base_link", "plate", (0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)), (0.1, 0.0, 0.2))
    assert frames.add("plate", "navsat_link", (0.0, 0.0, 0.0, 1.0), (0.3, 0.0, 0.5))
    x, y, z = frames.position("base_link", "navsat_link")
    assert (round(x, 9), round(y, 9), round(z, 9)) == (0.1, 0.3, 0.7)
    assert frames.position("base_link", "base_link") == (0.0, 0.0, 0.0)
    assert frames.position("base_link", "elsewhere") is None
    assert not frames.add("base_link", "bad", (0.0, 0.0, 0.0, 1.0), (float("nan"), 0.0, 0.0))
