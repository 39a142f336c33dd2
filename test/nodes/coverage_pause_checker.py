#!/usr/bin/env python3
"""rostest checker for coverage_pause.test: a stand-in for control2's drive action and the robot's inputs."""
import json
import math
import os
import shutil
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import NavSatFix, NavSatStatus

from dynamic_drive.msg import (
    CoverAreaAction,
    CoverAreaGoal,
    DriveStraightAction,
    DriveStraightResult,
    EulerAngles,
)

FIELD = "POLYGON((1 -1.5, 5 -1.5, 5 1.5, 1 1.5, 1 -1.5))"
PARAMS = ["tool_width=1.0", "headland_passes=1"]
PIVOT = 3
ROLL, PITCH = 0.05, -0.03   # rad: the stand-in stands on a slight slope
OUTPUT = "/tmp/dynamic_drive_coverage_pause_test"   # the node's ~output_dir in coverage_pause.test


class StandIn:
    """control2's drive action on a robot that moves straight to where each goal sends it in 0.2 s; odometry,
    euler_angles and fixes at 100 Hz."""

    def __init__(self):
        self.lock = threading.Lock()
        self.x = self.y = self.yaw = 0.0
        self.status = NavSatStatus.STATUS_GBAS_FIX
        self.goals, self.cancels = [], 0
        self.refuse = False
        self.odom = rospy.Publisher("odom", Odometry, queue_size=10)
        self.euler = rospy.Publisher("euler_angles", EulerAngles, queue_size=10)
        self.fix = rospy.Publisher("fix", NavSatFix, queue_size=10)
        self.server = actionlib.SimpleActionServer("stand_in/drive", DriveStraightAction, self.execute, False)
        self.server.start()
        threading.Thread(target=self.publish, daemon=True).start()

    def execute(self, goal):
        with self.lock:
            self.goals.append((time.monotonic(), goal.line))
        if self.refuse:
            self.server.set_aborted(DriveStraightResult(stop_reason="e_stop"))
            return
        with self.lock:
            start = (self.x, self.y)
        for step in range(1, 21):   # there in 0.2 s, in 20 steps
            if self.server.is_preempt_requested():
                with self.lock:
                    self.cancels += 1
                self.server.set_preempted(DriveStraightResult(stop_reason="cancelled"))
                return
            time.sleep(0.01)
            with self.lock:
                if goal.line == PIVOT:
                    self.yaw = goal.heading
                else:
                    self.x = start[0] + (goal.b.x - start[0]) * step / 20
                    self.y = start[1] + (goal.b.y - start[1]) * step / 20
                    self.yaw = math.atan2(goal.b.y - goal.a.y, goal.b.x - goal.a.x) + (math.pi if goal.speed < 0
                                                                                     else 0.0)
        self.server.set_succeeded(DriveStraightResult(stop_reason="distance_reached"))

    def publish(self):
        while not rospy.is_shutdown():
            with self.lock:
                odom = Odometry()
                odom.header.stamp, odom.header.frame_id = rospy.Time.now(), "odom"
                odom.pose.pose.position.x, odom.pose.pose.position.y = self.x, self.y
                odom.pose.pose.orientation.z = math.sin(self.yaw / 2)
                odom.pose.pose.orientation.w = math.cos(self.yaw / 2)
                euler = EulerAngles(roll=ROLL, pitch=PITCH, yaw=self.yaw, yaw_measured=self.yaw)
                euler.header.stamp = odom.header.stamp
                fix = NavSatFix()
                fix.header.stamp, fix.status.status = odom.header.stamp, self.status
            self.odom.publish(odom)
            self.euler.publish(euler)
            self.fix.publish(fix)
            time.sleep(0.01)


class CoveragePause(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(OUTPUT, ignore_errors=True)
        cls.stand_in = StandIn()
        cls.client = actionlib.SimpleActionClient("coverage/cover", CoverAreaAction)
        assert cls.client.wait_for_server(rospy.Duration(60))

    def test_1_a_degraded_fix_pauses_the_mission_which_then_goes_on(self):
        stand_in = self.stand_in
        self.client.send_goal(CoverAreaGoal(field=FIELD, params=PARAMS))
        deadline = time.monotonic() + 30
        while len(stand_in.goals) < 3 and time.monotonic() < deadline:
            time.sleep(0.01)
        with stand_in.lock:
            stand_in.status = NavSatStatus.STATUS_SBAS_FIX   # RTK lost: a float solution
            degraded = time.monotonic()
        time.sleep(1.5)
        with stand_in.lock:
            during = [t for t, _ in stand_in.goals if t > degraded + 0.3]
            stand_in.status = NavSatStatus.STATUS_GBAS_FIX
        self.assertEqual(during, [], "goals sent while the fix was not RTK")
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)))
        result = self.client.get_result()
        self.assertEqual(result.stop_reason, "covered", result.message)
        self.assertGreaterEqual(result.covered_share, 0.9)   # the stand-in is where each goal sends it
        self.assertAlmostEqual(result.max_turn_roll, ROLL)
        self.assertAlmostEqual(result.max_turn_pitch, abs(PITCH))
        self.assertTrue(0.0 < result.swath_distance < result.distance, (result.swath_distance, result.distance))
        self.assertTrue(0.0 < result.swath_time < result.time)
        # What the mission drove, written: its path and cutting tracks, the plan, the map.
        with open(os.path.join(OUTPUT, "track.geojson")) as handle:
            track = json.load(handle)
        kinds = [f["properties"]["kind"] for f in track["features"]]
        self.assertEqual(kinds[0], "driven")
        self.assertIn("cutting", kinds)
        self.assertEqual(track["properties"]["stop_reason"], "covered")
        self.assertGreater(len(track["features"][0]["geometry"]["coordinates"]), 50)
        self.assertTrue(os.path.getsize(os.path.join(OUTPUT, "coverage.png")) > 10000)
        self.assertTrue(os.path.exists(os.path.join(OUTPUT, "plan.geojson")))

    def test_2_control2s_refusal_stops_the_mission_with_its_reason(self):
        self.stand_in.refuse = True
        self.client.send_goal(CoverAreaGoal(field=FIELD, params=PARAMS))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
        result = self.client.get_result()
        self.stand_in.refuse = False
        self.assertEqual(result.stop_reason, "e_stop")
        self.assertEqual(result.stopped_in, 0)


if __name__ == "__main__":
    rospy.init_node("coverage_pause_checker")
    rostest.rosrun("dynamic_drive", "coverage_pause", CoveragePause)
