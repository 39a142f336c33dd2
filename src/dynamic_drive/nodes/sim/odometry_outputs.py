"""The robot's odometries and its /tf: ``odometry/ground_truth`` (for evaluation only: no robot has it), the wheel
odometry ``husky_velocity_controller/odom``, the Husky's EKF ``odometry/filtered``
(:mod:`~dynamic_drive.simulation.fused_odometry`), and /tf (world -> odom -> base_link, REP-105)."""
import math
from typing import Dict, Optional, Tuple

import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from tf2_msgs.msg import TFMessage

from dynamic_drive.frames import odom_tree
from dynamic_drive.geometry import quat_conjugate, rotate, yaw_from_quaternion
from dynamic_drive.nodes.sim.imu_output import ImuOutput
from dynamic_drive.nodes.sim.topics import ros_time
from dynamic_drive.nodes.sim.trajectory_log import TrajectoryLog
from dynamic_drive.simulation.fused_odometry import FusedOdometry
from dynamic_drive.simulation.world import Simulation


class OdometryOutputs:
    """The odometries and /tf of an instant, and the ground truth into the trajectory log (if one is kept)."""

    def __init__(self, sim: Simulation, publishers: Dict[str, rospy.Publisher], imu: ImuOutput, odom_frame: str,
                 base_frame: str, start_z: float, trajectory: Optional[TrajectoryLog]) -> None:
        """``imu``: the IMU output whose last heading the EKF fuses; ``start_z``: the start's height in the world
        (m: odom is level at it, frames.odom_tree)."""
        self.sim, self.imu, self.trajectory = sim, imu, trajectory
        self.odom_frame, self.base_frame, self.start_z = odom_frame, base_frame, start_z
        self.truth_pub = publishers["odometry/ground_truth"]
        self.wheel_pub = publishers["husky_velocity_controller/odom"]
        self.filtered_pub = publishers["odometry/filtered"]
        self.tf_pub = publishers["/tf"]
        self.fused = FusedOdometry()

    def _odometry(self, now: float, frame: str) -> Odometry:
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id, msg.child_frame_id = ros_time(now), frame, self.base_frame
        return msg

    def publish(self, now: float) -> None:
        """The ground truth of sim time ``now`` (s); the wheel odometry, the EKF's and /tf when anyone listens."""
        sim = self.sim
        (x, y, z), q = sim.pose()
        if self.trajectory is not None:
            self.trajectory.record(now, x, y, yaw_from_quaternion(*q))
        truth = self._odometry(now, "world")
        pose = truth.pose.pose
        pose.position.x, pose.position.y, pose.position.z = x, y, z
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = q
        (vx, vy, vz), (wx, wy, wz) = sim.velocity()
        # Odometry twist is in child_frame_id: rotate the world velocity into base_link.
        inverse = quat_conjugate(q)
        t = truth.twist.twist
        t.linear.x, t.linear.y, t.linear.z = rotate(inverse, (vx, vy, vz))
        t.angular.x, t.angular.y, t.angular.z = rotate(inverse, (wx, wy, wz))
        self.truth_pub.publish(truth)
        if not (self.wheel_pub.get_num_connections() or self.tf_pub.get_num_connections()
                or self.filtered_pub.get_num_connections()):
            return   # nobody listens (the campaign's graph without them): building the messages costs the loop
        filtered, fused = self._publish_wheel_and_filtered(now)
        self._publish_tf(filtered, (x, y, z), q, fused)

    def _publish_wheel_and_filtered(self, now: float) -> Tuple[Odometry, Tuple[float, float, float]]:
        """The wheel odometry and the EKF's fusion of it with the IMU's heading; the EKF's message and (x, y, yaw)."""
        odom = self.sim.odometry
        wheel = self._odometry(now, self.odom_frame)
        wp = wheel.pose.pose
        wp.position.x, wp.position.y = odom.x, odom.y
        wp.orientation.z, wp.orientation.w = math.sin(odom.yaw / 2.0), math.cos(odom.yaw / 2.0)
        wheel.twist.twist.linear.x, wheel.twist.twist.angular.z = odom.linear, odom.angular
        wheel.pose.covariance[0] = wheel.pose.covariance[7] = 1e-3
        wheel.pose.covariance[35] = 1e-2
        self.wheel_pub.publish(wheel)

        imu_yaw, imu_yaw_rate = self.imu.heading
        fused = self.fused.update(now, (odom.x, odom.y, odom.yaw), imu_yaw, odom.linear, imu_yaw_rate)
        filtered = self._odometry(now, self.odom_frame)
        fp = filtered.pose.pose
        fp.position.x, fp.position.y = fused.x, fused.y
        fp.orientation.z, fp.orientation.w = math.sin(fused.yaw / 2.0), math.cos(fused.yaw / 2.0)
        filtered.twist.twist.linear.x, filtered.twist.twist.angular.z = fused.linear, fused.angular
        filtered.pose.covariance[0], filtered.pose.covariance[7], filtered.pose.covariance[35] = fused.variances
        self.filtered_pub.publish(filtered)
        return filtered, (fused.x, fused.y, fused.yaw)

    def _publish_tf(self, filtered: Odometry, position: Tuple[float, float, float],
                    orientation: Tuple[float, float, float, float], fused: Tuple[float, float, float]) -> None:
        """odom -> base_link at odometry/filtered's x, y, yaw (robot_localization publishes it on a Husky), with
        the true height, roll and pitch; world -> odom: the localisation the robot does not have, from ground
        truth (REP-105), odom level at the start's height (frames.odom_tree)."""
        localisation, transform = TransformStamped(), TransformStamped()
        localisation.header.stamp, localisation.header.frame_id = filtered.header.stamp, "world"
        localisation.child_frame_id = self.odom_frame
        transform.header, transform.child_frame_id = filtered.header, self.base_frame
        for message, (xyz, rotation) in zip((localisation, transform),
                                            odom_tree(position, orientation, *fused, self.start_z)):
            t, r = message.transform.translation, message.transform.rotation
            t.x, t.y, t.z = xyz
            r.x, r.y, r.z, r.w = rotation
        self.tf_pub.publish(TFMessage([localisation, transform]))
