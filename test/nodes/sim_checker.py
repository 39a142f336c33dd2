#!/usr/bin/env python3
"""rostest checker for sim.launch (see sim.test): sim time runs, IMU is sane, the robot drives forward."""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, NavSatFix


class SimMoves(unittest.TestCase):
    def test_robot_moves_on_sim_time(self):
        rospy.wait_for_message("/clock", Clock, timeout=30.0)
        first = rospy.wait_for_message("odometry/ground_truth", Odometry, timeout=30.0)
        imu = rospy.wait_for_message("imu/data", Imu, timeout=10.0)
        self.assertEqual(imu.header.frame_id, "imu_link")
        self.assertAlmostEqual(math.sqrt(imu.linear_acceleration.x ** 2 + imu.linear_acceleration.y ** 2
                                         + imu.linear_acceleration.z ** 2), 9.81, delta=0.5)
        self.assertGreater(imu.orientation_covariance[0], 0.0)
        fix = rospy.wait_for_message("navsat/fix", NavSatFix, timeout=10.0)
        self.assertTrue(math.isfinite(fix.latitude) and math.isfinite(fix.longitude))
        wheel = rospy.wait_for_message("husky_velocity_controller/odom", Odometry, timeout=10.0)
        self.assertEqual(wheel.child_frame_id, "base_link")
        rospy.sleep(4.0)   # sim seconds
        last = rospy.wait_for_message("odometry/ground_truth", Odometry, timeout=10.0)
        elapsed = (last.header.stamp - first.header.stamp).to_sec()
        moved = last.pose.pose.position.x - first.pose.pose.position.x
        self.assertGreater(elapsed, 3.5)
        self.assertGreater(moved, 0.3 * elapsed, "the robot should drive forward at about 0.5 m/s")
        self.assertAlmostEqual(last.twist.twist.linear.x, 0.5, delta=0.1)


if __name__ == "__main__":
    rospy.init_node("sim_checker")
    rostest.rosrun("dynamic_drive", "sim_moves", SimMoves)
