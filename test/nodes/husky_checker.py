#!/usr/bin/env python3
"""rostest checker for husky.test: control2 idle and silent until asked, never fighting the joystick, driven by
its ~drive action (bad goals rejected, a goal's distance kept, cancel stops at once) and its ~enable service."""
import math
import threading
import time
import unittest

import actionlib
import rosgraph
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point, Twist
from nav_msgs.msg import Odometry
from std_srvs.srv import SetBool

from dynamic_drive.msg import DriveStraightAction, DriveStraightGoal, EulerAngles

PERIOD = 1.0 / 50.0   # control2's ~rate


def is_zero(command):
    """A recorded (time, linear, angular) command is a zero Twist."""
    return command[1] == 0.0 and command[2] == 0.0


class HuskyProfile(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.control = []   # (sim time, linear, angular) that control2 published on twist_mux's input
        cls.base = []      # what the base received
        cls.yaws = []
        cls.pose = None
        rospy.Subscriber("/cmd_vel", Twist, lambda m: cls._add(cls.control, m))
        rospy.Subscriber("/husky_velocity_controller/cmd_vel", Twist, lambda m: cls._add(cls.base, m))
        rospy.Subscriber("/euler_angles", EulerAngles, lambda m: cls.yaws.append(m.yaw))
        # The odometry control2 drives by (the simulator's model of the Husky's EKF): its distance is the one a
        # goal asks for.
        rospy.Subscriber("/odometry/filtered", Odometry, cls._on_odom)
        cls.client = actionlib.SimpleActionClient("/control2/drive", DriveStraightAction)
        cls.raw_client = actionlib.ActionClient("/control2/drive", DriveStraightAction)
        if not (cls.client.wait_for_server(rospy.Duration(60.0))
                and cls.raw_client.wait_for_server(rospy.Duration(30.0))):
            raise RuntimeError("no /control2/drive action server")
        rospy.wait_for_service("/control2/enable", 30.0)
        cls.enable = rospy.ServiceProxy("/control2/enable", SetBool)
        deadline = time.monotonic() + 30.0
        while (cls.pose is None or not cls.yaws) and time.monotonic() < deadline:
            time.sleep(0.05)

    @classmethod
    def _add(cls, store, msg):
        with cls.lock:
            store.append((rospy.get_time(), msg.linear.x, msg.angular.z))

    @classmethod
    def _on_odom(cls, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        cls.pose = (p.x, p.y, math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)))

    def control_since(self, t):
        with self.lock:
            return [c for c in self.control if c[0] >= t]

    def wait_sim(self, seconds):
        end = rospy.get_time() + seconds
        while rospy.get_time() < end and not rospy.is_shutdown():
            time.sleep(0.01)

    def test_1_silent_until_asked(self):
        self.wait_sim(3.0)
        self.assertEqual(self.control_since(0.0), [], "control2 published before it was asked to drive")

    def test_1_one_source_per_odometry_topic(self):
        # Two publishers on one odometry topic (a remap of the ground truth onto odometry/filtered did that) give
        # every subscriber two interleaved poses: a drive's origin from one and its end from the other.
        publishers = dict(rosgraph.Master(rospy.get_name()).getSystemState()[0])
        for topic in ("/odometry/filtered", "/odometry/ground_truth"):
            self.assertEqual(len(publishers.get(topic, [])), 1, "{}: {}".format(topic, publishers.get(topic)))

    def test_2_a_joystick_is_never_fought_and_its_turn_is_not_frozen(self):
        joystick = rospy.Publisher("/joy_teleop/cmd_vel", Twist, queue_size=1)
        start, yaw0 = rospy.get_time(), self.yaws[-1]
        while rospy.get_time() < start + 3.0:
            twist = Twist()
            twist.linear.x, twist.angular.z = 0.3, 0.4
            joystick.publish(twist)
            time.sleep(0.05)
        self.assertEqual(self.control_since(0.0), [], "control2 fought the joystick")
        with self.lock:
            self.assertTrue(any(b[1] == 0.3 for b in self.base), "the joystick did not reach the base")
        self.assertGreater(abs(self.yaws[-1] - yaw0), 0.2, "euler_angles froze the yaw during a joystick turn")
        self.wait_sim(1.0)

    def test_3_every_bad_goal_is_rejected_and_never_driven(self):
        before = rospy.get_time()
        for goal in (DriveStraightGoal(distance=float("nan")), DriveStraightGoal(distance=0.0),
                     DriveStraightGoal(distance=1.0, speed=9.0),
                     DriveStraightGoal(distance=1.0, line=DriveStraightGoal.AB, a=Point(1, 1, 0), b=Point(1, 1, 0))):
            # actionlib's ActionClient, not the simple one: a goal rejected at once can have its transition come
            # before SimpleActionClient has taken the handle it is for, which it then drops as "not tracking".
            handle = self.raw_client.send_goal(goal)
            deadline = time.monotonic() + 10.0
            while handle.get_comm_state() != actionlib.CommState.DONE and time.monotonic() < deadline:
                time.sleep(0.02)
            self.assertEqual(handle.get_goal_status(), GoalStatus.REJECTED, goal)
            self.assertTrue(handle.get_goal_status_text(), "rejected without a reason")
        self.wait_sim(0.5)
        self.assertEqual(self.control_since(before), [], "a rejected goal was driven")

    def test_4_a_goal_drives_its_distance_then_goes_silent(self):
        x0, y0, yaw0 = self.pose
        self.client.send_goal(DriveStraightGoal(distance=2.0, speed=0.4))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        result = self.client.get_result()
        self.assertEqual(result.stop_reason, "distance_reached")
        end = rospy.get_time()
        x, y, _ = self.pose   # where the drive ended (the base then decelerates on a few centimetres)
        along = (x - x0) * math.cos(yaw0) + (y - y0) * math.sin(yaw0)
        self.assertAlmostEqual(along, 2.0, delta=0.05)
        self.wait_sim(1.5)   # stop_hold (0.5 s) and the base's deceleration
        after_hold = [c for c in self.control_since(end) if c[0] > end + 0.5 + 2 * PERIOD]
        self.assertEqual(after_hold, [], "control2 kept publishing after stop_hold")
        # Once the stop's zero Twist is out, nothing but zeros. Judged in publication order (one connection
        # delivers in order), not by when each arrived: the drive's last command can reach this checker after
        # the action's result, which comes on a connection of its own.
        ending = self.control_since(end - 1.0)
        first_zero = next((i for i, c in enumerate(ending) if is_zero(c)), None)
        self.assertIsNotNone(first_zero, "no zero Twist at the end of the drive")
        self.assertTrue(all(is_zero(c) for c in ending[first_zero:]),
                        "a command after the stop's zero Twist")

    def test_5_a_cancel_stops_within_two_control_periods(self):
        self.client.send_goal(DriveStraightGoal(distance=30.0, speed=0.4))
        deadline = time.monotonic() + 20.0
        while not any(c[1] > 0.0 for c in self.control_since(0.0)[-3:]) and time.monotonic() < deadline:
            time.sleep(0.01)
        self.wait_sim(1.0)
        cancelled = rospy.get_time()
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.wait_sim(0.2)
        zeros = [c for c in self.control_since(cancelled) if is_zero(c)]
        self.assertTrue(zeros, "no zero Twist after the cancel")
        self.assertLess(zeros[0][0] - cancelled, 2 * PERIOD + 1e-6)
        self.wait_sim(1.0)

    def test_6_enable_drives_until_disabled(self):
        start = rospy.get_time()
        self.assertTrue(self.enable(True).success)
        self.wait_sim(1.0)
        self.assertTrue(any(c[1] == 0.5 for c in self.control_since(start)), "~enable true did not drive")
        stopped = rospy.get_time()
        self.assertTrue(self.enable(False).success)
        self.wait_sim(1.0)
        late = [c for c in self.control_since(stopped) if c[0] > stopped + 2 * PERIOD]
        self.assertTrue(late and all(c[1] == 0.0 for c in late), "~enable false did not stop")


if __name__ == "__main__":
    rospy.init_node("husky_checker")
    rostest.rosrun("dynamic_drive", "husky_profile", HuskyProfile)
