"""The two cores wired as the nodes wire them: IMU samples through the orientation core (euler_angles) into the
straight-line controller (control2). ROS-free; time passed in (s).

Everything that runs the cores goes through :class:`DrivePipeline`: euler_angles' IMU input (the mount of its
frame), the kinematic robot, the golden-bag recorder, the bag replay and the benchmarks, so that none of them
can wire them differently from the nodes (euler_angles publishes ``yaw_initial`` when it captures it; control2
starts a line from it).
"""
from collections import Counter
from typing import Optional, Tuple

from dynamic_drive.control.config import ControllerConfig
from dynamic_drive.control.controller import ControlOutput, StraightLineController
from dynamic_drive.frames import ImuMount, MountConfig
from dynamic_drive.geometry import Quat
from dynamic_drive.orientation import NO_TRANSFORM, EulerResult, OrientationConfig, OrientationFilter


class DrivePipeline:
    """euler_angles' core feeding control2's. Without a controller config it is Teleop: the orientation core
    alone (sim.launch runs euler_angles in Teleop too) and :meth:`tick` must not be called."""

    def __init__(self, orientation: Optional[OrientationConfig] = None,
                 controller: Optional[ControllerConfig] = None, mount: Optional[MountConfig] = None) -> None:
        self.orientation = OrientationFilter(orientation)
        self.controller = None if controller is None else StraightLineController(controller)
        self.mount = ImuMount(mount)
        # A recording without any static transform (common in old bags): its IMU is taken as mounted like
        # base_frame, and each such frame counted; a robot (or a bag) with transforms but not this one drops it.
        self.assume_unmounted_like_base = False
        self.assumed_frames: Counter = Counter()     # IMU frames taken as mounted like base_frame: messages
        self.unmounted_frames: Counter = Counter()   # IMU frames dropped without a transform: messages

    def add_mount(self, parent: str, child: str, rotation: Quat,
                  translation: Tuple[float, float, float] = (0.0, 0.0, 0.0)) -> bool:
        """A static transform parent -> child (/tf_static); False when it is not a valid one."""
        return self.mount.frames.add(parent, child, rotation, translation)

    def on_imu_message(self, frame: str, x: float, y: float, z: float, w: float, covariance0: float, now: float
                       ) -> Optional[EulerResult]:
        """An IMU message as received, its orientation in ``frame`` (its header's): turned into base_frame by the
        static transforms, then :meth:`on_imu`. None when dropped: without a transform for ``frame`` counted as
        NO_TRANSFORM in the orientation core's ``rejected``."""
        orientation = self.mount.to_base(frame, (x, y, z, w))
        if orientation is None and self.assume_unmounted_like_base:
            orientation = (x, y, z, w)
            self.assumed_frames[frame] += 1
        if orientation is None:
            self.unmounted_frames[frame] += 1
            self.orientation.rejected[NO_TRANSFORM] += 1
            self.orientation.last_rejected = NO_TRANSFORM
            return None
        return self.on_imu(*orientation, covariance0, now)

    def on_cmd_vel(self, linear: float, angular: float, now: float) -> bool:
        """The command the base receives (m/s, rad/s) at ``now``: euler_angles' stand-still hold watches it.
        False when it is dropped (NaN or inf)."""
        return self.orientation.on_cmd_vel(linear, angular, now)

    def on_imu(self, x: float, y: float, z: float, w: float, covariance0: float, now: float
               ) -> Optional[EulerResult]:
        """One IMU orientation: what euler_angles would publish (None when dropped), passed on to the controller."""
        result = self.orientation.on_imu(x, y, z, w, covariance0, now)
        if result is not None and self.controller is not None:
            if result.yaw_initial_captured:
                self.controller.set_yaw_initial(result.yaw_initial)
            self.controller.on_euler(result.roll, result.pitch, result.yaw, now, result.yaw_measured)
        return result

    def on_odom(self, x: float, y: float, now: float, yaw: Optional[float] = None) -> None:
        """A position (m) and, if known, heading (rad) in the odom frame."""
        if self.controller is not None:
            self.controller.on_odom(x, y, now, yaw)

    def on_e_stop(self, stop: bool) -> None:
        """control2's e_stop (latched until released)."""
        if self.controller is not None:
            self.controller.set_e_stop(stop)

    def tick(self, now: float) -> ControlOutput:
        """One control2 timer tick."""
        if self.controller is None:
            raise RuntimeError("a Teleop pipeline has no controller to tick")
        return self.controller.step(now)
