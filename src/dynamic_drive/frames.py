"""The static frames a sensor is mounted by (what /tf_static says), and an IMU's orientation turned into the
robot's. ROS-free.

A transform parent -> child is the child frame's rotation in the parent (quaternion x, y, z, w), as
geometry_msgs/TransformStamped gives it; translations do not matter to an orientation.
"""
import math
from typing import Dict, Optional, Tuple

from dynamic_drive.geometry import Quat, quat_conjugate, quat_multiply

MAX_DEPTH = 32   # frames between a sensor and the base; a longer chain is taken for a loop


class StaticFrames:
    """The static tree: each frame's parent and its rotation in it."""

    def __init__(self) -> None:
        self._parent: Dict[str, Tuple[str, Quat]] = {}

    def add(self, parent: str, child: str, rotation: Quat) -> bool:
        """A transform parent -> child; False (ignored) when the rotation is not a finite non-zero quaternion."""
        norm = math.sqrt(sum(c * c for c in rotation))
        if not (math.isfinite(norm) and norm > 1e-9) or not parent or not child:
            return False
        x, y, z, w = (c / norm for c in rotation)
        self._parent[child.lstrip("/")] = (parent.lstrip("/"), (x, y, z, w))
        return True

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
