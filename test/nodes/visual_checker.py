#!/usr/bin/env python3
"""rostest checker for visual.test: what rviz shows is published, in the frames it belongs to."""
import math
import time
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Path
from visualization_msgs.msg import Marker


class Visual(unittest.TestCase):
    def test_tf_tree_terrain_line_and_path(self):
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        for parent, child in (("world", "odom"), ("odom", "base_link"), ("world", "imu_link"),
                              ("base_link", "navsat_link")):
            self.assertTrue(buffer.can_transform(parent, child, rospy.Time(0), rospy.Duration(30.0)),
                            "no transform {} -> {}".format(parent, child))
        terrain = rospy.wait_for_message("/pybullet_sim/terrain", Marker, timeout=30.0)
        self.assertEqual((terrain.type, terrain.header.frame_id), (Marker.TRIANGLE_LIST, "world"))
        self.assertGreater(len(terrain.points), 3000)
        self.assertEqual(len(terrain.points) % 3, 0)
        line = rospy.wait_for_message("/control2/line", Marker, timeout=30.0)   # latched
        self.assertEqual(line.header.frame_id, "odom")   # sim.launch's control2 odometry: odometry/filtered
        (a, b) = line.points
        self.assertAlmostEqual(math.hypot(b.x - a.x, b.y - a.y), 6.0, places=6)   # the drive's distance
        paths = []
        rospy.Subscriber("/control2/path", Path, paths.append)
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and not (paths and len(paths[-1].poses) > 40):
            time.sleep(0.2)
        poses = [(p.pose.position.x, p.pose.position.y) for p in paths[-1].poses]
        gaps = [math.hypot(x1 - x0, y1 - y0) for (x0, y0), (x1, y1) in zip(poses, poses[1:])]
        self.assertGreaterEqual(min(gaps), 0.1 - 1e-9)   # at most 10 poses per metre
        self.assertLess(max(gaps), 0.3)
        self.assertEqual(paths[-1].header.frame_id, "odom")
        # the drive ends after its distance: the line is deleted
        deleted = rospy.wait_for_message("/control2/line", Marker, timeout=60.0)
        while deleted.action != Marker.DELETE and time.monotonic() < deadline + 30.0:
            deleted = rospy.wait_for_message("/control2/line", Marker, timeout=60.0)
        self.assertEqual(deleted.action, Marker.DELETE)


if __name__ == "__main__":
    rospy.init_node("visual_checker")
    rostest.rosrun("dynamic_drive", "visual", Visual)
