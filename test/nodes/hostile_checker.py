#!/usr/bin/env python3
"""rostest checker for hostile.test: both nodes survive a looped bag of bad input and never output NaN."""
import math
import time
import unittest

import rosnode
import rospy
import rostest
from diagnostics_watch import DiagnosticsWatch
from geometry_msgs.msg import Twist

from dynamic_drive.msg import EulerAngles


class HostileSurvives(unittest.TestCase):
    def test_survives_and_counts(self):
        eulers, cmds = [], []
        diagnostics = DiagnosticsWatch()
        rospy.Subscriber("euler_angles", EulerAngles, lambda m: eulers.append((time.monotonic(), m)))
        rospy.Subscriber("cmd_vel", Twist, lambda m: cmds.append((m.linear.x, m.angular.z)))
        # The bag lasts 20 s and plays at 4x: 16 s of wall time covers three loops (/clock jumps back each).
        time.sleep(16.0)
        self.assertTrue(eulers, "euler_angles published nothing")
        self.assertTrue(all(math.isfinite(m.roll) and math.isfinite(m.pitch) and math.isfinite(m.yaw)
                            for _, m in eulers))
        self.assertGreater(eulers[-1][0], time.monotonic() - 2.0, "euler_angles stopped after a loop")
        self.assertTrue(all(math.isfinite(v) and math.isfinite(w) and abs(w) <= 0.5 and abs(v) <= 0.5
                            for v, w in cmds))
        for node in ("/euler_angles", "/control2"):
            self.assertTrue(rosnode.rosnode_ping(node, max_count=1), node + " died")
        values = diagnostics.values("orientation", 10.0, key="dropped")
        self.assertGreater(int(values["dropped"]), 0)
        self.assertGreater(int(values["accepted"]), 0)


if __name__ == "__main__":
    rospy.init_node("hostile_checker")
    rostest.rosrun("dynamic_drive", "hostile_survives", HostileSurvives)
