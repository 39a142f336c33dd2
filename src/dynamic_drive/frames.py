"""The static frames a sensor is mounted by (what /tf_static says), and an IMU's orientation turned into the
robot's. ROS-free.

A transform parent -> child is the child frame's rotation in the parent (quaternion x, y, z, w) and its origin
in the parent (m), as geometry_msgs/TransformStamped gives them; an orientation needs only the rotations, a
GNSS antenna's lever arm the translations too.
"""
import math
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

from dynamic_drive.geometry import Quat, Vec, quat_conjugate, quat_multiply, rotate, yaw_from_quaternion
from dynamic_drive.params import param

MAX_DEPTH = 32   # frames between a sensor and the base; a longer chain is taken for a loop


class StaticFrames:
    """The static tree: each frame's parent and its rotation in it."""

    def __init__(self) -> None:
        self._parent: Dict[str, Tuple[str, Quat]] = {}
        self._origin: Dict[str, Vec] = {}

    def add(self, parent: str, child: str, rotation: Quat, translation: Vec = (0.0, 0.0, 0.0)) -> bool:
        """A transform parent -> child; False (ignored) when the rotation is not a finite non-zero quaternion or
        the translation not finite."""
        norm = math.sqrt(sum(c * c for c in rotation))
        if not (math.isfinite(norm) and norm > 1e-9) or not parent or not child:
            return False
        if not all(math.isfinite(c) for c in translation):
            return False
        x, y, z, w = (c / norm for c in rotation)
        self._parent[child.lstrip("/")] = (parent.lstrip("/"), (x, y, z, w))
        self._origin[child.lstrip("/")] = (float(translation[0]), float(translation[1]), float(translation[2]))
        return True

    def position(self, base: str, frame: str) -> Optional[Vec]:
        """``frame``'s origin in ``base`` (m) through its chain of parents; None when base is not among them."""
        base, frame = base.lstrip("/"), frame.lstrip("/")
        point: Vec = (0.0, 0.0, 0.0)
        for _ in range(MAX_DEPTH):
            if frame == base:
                return point
            link = self._parent.get(frame)
            if link is None:
                return None
            offset = self._origin[frame]
            frame, step = link
            moved = rotate(step, point)
            point = (moved[0] + offset[0], moved[1] + offset[1], moved[2] + offset[2])
        return None

    def rotation(self, base: str, frame: str) -> Optional[Quat]:
        """``frame``'s rotation in ``base`` through its chain of parents; None when base is not among them."""
        base, frame = base.lstrip("/"), frame.lstrip("/")
        rotation: Quat = (0.0, 0.0, 0.0, 1.0)
        for _ in range(MAX_DEPTH):
            if frame == base:
                return rotation
            link = self._parent.get(frame)
            if link is None:
                return None
            frame, step = link
            rotation = quat_multiply(step, rotation)
        return None


def imu_to_base(imu_in_world: Quat, imu_in_base: Quat) -> Quat:
    """The base's orientation in the world from an IMU's (its frame's orientation in the world) and the IMU
    frame's rotation in the base: q_world_base = q_world_imu q_base_imu^-1 (REP-145: what an IMU reports is
    its own frame's orientation)."""
    return quat_multiply(imu_in_world, quat_conjugate(imu_in_base))


@dataclass(frozen=True)
class MountConfig:
    """Which frame the robot's attitude and position are given in."""

    base_frame: str = param("base_link", "the robot's frame: messages in another frame are turned into it by "
                                         "/tf_static (the IMU's orientation; with gnss, the antenna's lever arm), "
                                         "and dropped without a transform")


class ImuMount:
    """An IMU's orientation in the robot's frame, by the static tree (euler_angles and the bag replay)."""

    def __init__(self, config: Optional[MountConfig] = None) -> None:
        self.base_frame = (config or MountConfig()).base_frame.lstrip("/")
        self.frames = StaticFrames()

    def to_base(self, frame: str, orientation: Quat) -> Optional[Quat]:
        """The base's orientation from an IMU message's (``frame``: its header.frame_id; empty is taken to be
        the base); None when ``frame`` has no static transform to the base. A non-finite orientation is
        passed on as it is, for the orientation core to count."""
        if frame == self.base_frame or not frame:
            return orientation
        frame = frame.lstrip("/")
        if not frame or frame == self.base_frame:
            return orientation
        mount = self.frames.rotation(self.base_frame, frame)
        if mount is None:
            return None
        if not all(math.isfinite(c) for c in orientation):
            return orientation
        return imu_to_base(orientation, mount)


Pose = Tuple[Vec, Quat]   # translation m, rotation


def odom_tree(base_xyz: Vec, base_in_world: Quat, odom_x: float, odom_y: float, odom_yaw: float,
              odom_height: float) -> Tuple[Pose, Pose]:
    """(world -> odom, odom -> base_link) such that world -> odom -> base_link is the base's true pose, given
    its planar pose in odom (odometry's x, y, yaw): what a localisation publishes, as REP-105 has it.

    odom stays level (turned about z only, its origin at ``odom_height`` m in the world), so that what lives in
    odom (control2's line, its path) is drawn level at that height whatever the robot's attitude; the base's
    true height and its roll and pitch go into odom -> base_link, its x, y and yaw are odometry's."""
    true_yaw = yaw_from_quaternion(*base_in_world)
    turn = true_yaw - odom_yaw
    odom_rotation = (0.0, 0.0, math.sin(turn / 2.0), math.cos(turn / 2.0))
    moved = rotate(odom_rotation, (odom_x, odom_y, 0.0))
    world_to_odom = ((base_xyz[0] - moved[0], base_xyz[1] - moved[1], odom_height), odom_rotation)
    odom_to_base = ((odom_x, odom_y, base_xyz[2] - odom_height), quat_multiply(quat_conjugate(odom_rotation),
                                                                               base_in_world))
    return world_to_odom, odom_to_base
