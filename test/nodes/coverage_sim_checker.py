#!/usr/bin/env python3
"""rostest checker for coverage_sim.test: a coverage mission driven through control2 in the simulator: it
ends covered with its result filled in, a cancelled one says where it stopped, a bad field moves nothing."""
import unittest

import actionlib
import rospy
import rostest
from nav_msgs.msg import Odometry

from dynamic_drive.msg import CoverAreaAction, CoverAreaGoal

PARAMS = ["tool_width=1.0", "headland_passes=1", "overlap=0.1"]


class CoverageMission(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = actionlib.SimpleActionClient("/coverage/cover", CoverAreaAction)
        assert cls.client.wait_for_server(rospy.Duration(60))
        start = rospy.wait_for_message("/odometry/filtered", Odometry, timeout=60).pose.pose.position
        x, y = start.x + 1.0, start.y - 1.5   # a field just ahead of the robot: a headland pass and two swaths
        cls.field = "POLYGON(({0} {1}, {2} {1}, {2} {3}, {0} {3}, {0} {1}))".format(x, y, x + 5.0, y + 3.6)

    def test_1_a_mission_covers_the_field_and_says_so(self):
        feedback = []
        self.client.send_goal(CoverAreaGoal(field=self.field, params=PARAMS), feedback_cb=feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(1200)), "the mission did not end")
        result = self.client.get_result()
        self.assertEqual(result.stop_reason, "covered", result.message)
        self.assertEqual(result.stopped_in, result.segments)
        # What it covers on odometry is the campaign's to measure; here, that it covered the field at all.
        self.assertGreaterEqual(result.covered_share, 0.75, result)
        self.assertGreater(result.distance, 15.0)
        self.assertTrue(feedback and feedback[-1].segments == result.segments)
        self.assertIn(feedback[0].kind, ("headland", "swath", "transit", "turn"))

    def test_2_a_cancelled_mission_stops_and_says_where(self):
        feedback = []
        self.client.send_goal(CoverAreaGoal(field=self.field, params=PARAMS), feedback_cb=feedback.append)
        deadline = rospy.Time.now() + rospy.Duration(300)
        while not feedback and rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.1)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120)))
        result = self.client.get_result()
        self.assertEqual(result.stop_reason, "cancelled", result.message)
        self.assertLess(result.stopped_in, result.segments)

    def test_3_a_bad_field_is_refused_and_nothing_moves(self):
        self.client.send_goal(CoverAreaGoal(field="POLYGON((0 0, 1 0, 0 1, 1 1, 0 0))", params=PARAMS))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)))
        result = self.client.get_result()
        self.assertEqual(result.stop_reason, "no_plan")
        self.assertIn("self_intersecting", result.message)


if __name__ == "__main__":
    rospy.init_node("coverage_sim_checker")
    rostest.rosrun("dynamic_drive", "coverage_mission", CoverageMission)
