"""``imu/data``: the simulated IMU's reading at an instant, as sensor_msgs/Imu in the IMU's frame."""
from typing import Tuple

import rospy
from sensor_msgs.msg import Imu

from dynamic_drive.geometry import yaw_from_quaternion
from dynamic_drive.nodes.sim.topics import ros_time
from dynamic_drive.simulation.world import Simulation


class ImuOutput:
    """The IMU's messages; keeps the last one's heading for the simulated EKF (it fuses the IMU's yaw)."""

    def __init__(self, sim: Simulation, publisher: rospy.Publisher, imu_frame: str) -> None:
        self.sim, self.publisher, self.imu_frame = sim, publisher, imu_frame
        self.heading: Tuple[float, float] = (0.0, 0.0)   # the last published message's yaw (rad), yaw rate (rad/s)

    def publish(self, now: float) -> None:
        """The reading of sim time ``now`` (s): one draw of the IMU's noise."""
        msg = self.message(now)
        o = msg.orientation
        self.heading = (yaw_from_quaternion(o.x, o.y, o.z, o.w), msg.angular_velocity.z)
        self.publisher.publish(msg)

    def message(self, now: float) -> Imu:
        """The reading of sim time ``now`` as a message, not published (the start's hold repeats one)."""
        reading = self.sim.imu()
        msg = Imu()
        msg.header.stamp, msg.header.frame_id = ros_time(now), self.imu_frame
        o = msg.orientation
        o.x, o.y, o.z, o.w = reading.orientation
        msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = reading.angular_velocity
        a = msg.linear_acceleration
        a.x, a.y, a.z = reading.linear_acceleration
        msg.orientation_covariance = reading.orientation_covariance
        msg.angular_velocity_covariance = reading.angular_velocity_covariance
        msg.linear_acceleration_covariance = reading.linear_acceleration_covariance
        return msg
