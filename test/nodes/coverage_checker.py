#!/usr/bin/env python3
"""rostest checker for coverage.test: the coverage node's ~plan service, its latched path and markers."""
import json
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Path
from visualization_msgs.msg import MarkerArray

from dynamic_drive.geodesy import LocalEnu
from dynamic_drive.srv import PlanCoverage

FIELD = "POLYGON((0 0, 30 0, 30 20, 0 20, 0 0), (10 8, 18 8, 18 12, 10 12, 10 8))"
DATUM = LocalEnu(40.2069, -8.4254, 60.0)


class CoverageWiring(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/coverage/plan", timeout=60)
        cls.plan = rospy.ServiceProxy("/coverage/plan", PlanCoverage)

    def test_a_local_field_is_planned_and_shown(self):
        paths, markers = [], []
        done = self.plan(field=FIELD, frame="", params=["overlap=0.05"])
        self.assertTrue(done.success, done.message)
        self.assertGreater(done.swaths, 10)
        self.assertGreaterEqual(done.planned_share, 0.99)
        self.assertEqual(done.path.header.frame_id, "odom")
        kinds = {f["properties"]["kind"] for f in json.loads(done.geojson)["features"]}
        self.assertTrue({"field", "swath", "turn", "headland"} <= kinds, kinds)
        rospy.Subscriber("/coverage/path", Path, paths.append)
        rospy.Subscriber("/coverage/markers", MarkerArray, markers.append)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not (paths and markers):
            time.sleep(0.05)
        self.assertTrue(paths and markers, "latched ~path and ~markers")
        self.assertEqual(len(paths[-1].poses), len(done.path.poses))
        self.assertIn("swath", {m.ns for m in markers[-1].markers})

    def test_a_wgs84_field_is_placed_by_the_datum(self):
        ring = []
        for x, y in ((0, 0), (25, 0), (25, 15), (0, 15), (0, 0)):
            latitude, longitude, _ = DATUM.to_geodetic(x, y, 0.0)
            ring.append([longitude, latitude])
        field = json.dumps({"type": "Polygon", "coordinates": [ring]})
        done = self.plan(field=field, frame="wgs84", params=[])
        self.assertTrue(done.success, done.message)
        xs = [p.pose.position.x for p in done.path.poses]
        self.assertTrue(min(xs) >= 0.0 and max(xs) <= 25.0, (min(xs), max(xs)))

    def test_bad_requests_are_refused_with_their_reason(self):
        for field, frame, params, reason in (
                ("POLYGON((0 0, 10 0, 0 10, 10 10, 0 0))", "", [], "self_intersecting"),
                ("POLYGON((0 0, 10 0, 10 10, 0 10, 0 0))", "", ["tool_width=-1"], "bad_param"),
                ("POLYGON((0 0, 10 0, 10 10, 0 10, 0 0))", "map", [], "bad_param"),
                ("POLYGON((0 0, 10 0, 10 10, 0 10, 0 0))", "", ["headland_width=6"], "headland_too_wide"),
                ("", "", [], "empty")):
            done = self.plan(field=field, frame=frame, params=params)
            self.assertFalse(done.success)
            self.assertEqual(done.reason, reason, done.message)


if __name__ == "__main__":
    rospy.init_node("coverage_checker")
    rostest.rosrun("dynamic_drive", "coverage_wiring", CoverageWiring)
