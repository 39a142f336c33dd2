"""The two cores wired as the nodes wire them: IMU samples through the orientation core (euler_angles) into the
straight-line controller (control2). ROS-free; time passed in (s).

Everything that runs the cores without ROS goes through :class:`DrivePipeline`: the kinematic robot, the
golden-bag recorder, the bag replay and the benchmarks, so that none of them can wire them differently from
the nodes (euler_angles publishes ``yaw_initial`` when it captures it; control2 starts a line from it).
"""
from typing import Optional

from dynamic_drive.control.config import ControlConfig
from dynamic_drive.control.controller import ControlOutput, StraightLineController
from dynamic_drive.control.gnss_pose import GnssPoseConfig
from dynamic_drive.orientation import EulerResult, OrientationConfig, OrientationFilter


class DrivePipeline:
    """euler_angles' core feeding control2's. Without a control config it is Teleop: the orientation core alone
    (sim.launch runs euler_angles in Teleop too) and :meth:`tick` must not be called."""

    def __init__(self, orientation: Optional[OrientationConfig] = None,
                 control: Optional[ControlConfig] = None, gnss: Optional[GnssPoseConfig] = None) -> None:
        self.orientation = OrientationFilter(orientation)
        self.controller = None if control is None else StraightLineController(control, gnss)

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
            self.controller.on_euler(result.roll, result.pitch, result.yaw, now)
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
