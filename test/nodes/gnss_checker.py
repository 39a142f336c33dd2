#!/usr/bin/env python3
"""rostest checker for gnss.test: the simulator's pose sources are a robot's, and control2 drives its line on
the fixes (and says so in its diagnostics)."""
import math
import unittest

import rospy
import rostest
from diagnostics_watch import DiagnosticsWatch
from nav_msgs.msg import Odometry
from sensor_msgs.msg import NavSatFix, NavSatStatus
from tf2_msgs.msg import TFMessage

from dynamic_drive.msg import ControllerState, SlipEstimate


class GnssDrive(unittest.TestCase):
    def test_control2_drives_on_the_fixes_of_a_receiver_on_the_mast(self):
        diagnostics = DiagnosticsWatch()
        fix = rospy.wait_for_message("navsat/fix", NavSatFix, timeout=30.0)
        self.assertEqual((fix.header.frame_id, fix.status.status), ("navsat_link", NavSatStatus.STATUS_GBAS_FIX))
        self.assertEqual(fix.position_covariance_type, NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN)
        self.assertLess(math.sqrt(fix.position_covariance[0]), 0.02)   # RTK: about a centimetre
        filtered = rospy.wait_for_message("odometry/filtered", Odometry, timeout=10.0)
        self.assertEqual((filtered.header.frame_id, filtered.child_frame_id), ("odom", "base_link"))
        mounts = rospy.wait_for_message("/tf_static", TFMessage, timeout=10.0)
        antenna = [t for t in mounts.transforms if t.child_frame_id == "navsat_link"]
        self.assertEqual(len(antenna), 1)
        self.assertGreater(antenna[0].transform.translation.z, 0.7)   # on the Husky's sensor arch
        slips, truths = [], []
        rospy.Subscriber("control2/slip", SlipEstimate, lambda m: slips.append(m))
        rospy.Subscriber("odometry/ground_truth", Odometry, lambda m: truths.append(m.twist.twist.linear.y))
        rospy.sleep(8.0)   # sim s of driving
        state = rospy.wait_for_message("control2/state", ControllerState, timeout=10.0)
        self.assertEqual((state.mode, state.phase, state.stop_reason), ("line", "TRACKING", ""))
        self.assertGreater(state.distance, 3.0)
        self.assertLess(abs(state.lateral_offset), 0.3)
        valid = [m for m in slips if m.valid]
        self.assertTrue(valid, "no valid slip estimate on control2/slip")
        self.assertEqual({m.source for m in valid}, {"gnss"})
        recent, truth = valid[-50:], truths[-50:]   # the last second of each (50 Hz)
        lateral = sum(m.lateral_velocity for m in recent) / len(recent)
        self.assertLess(abs(lateral - sum(truth) / len(truth)), 0.1)   # sideways m/s against the true one
        values = diagnostics.values("control2", 10.0, key="gnss fixes accepted")
        self.assertEqual(values["pose source"], "gnss")
        self.assertGreater(int(values["gnss fixes accepted"]), 30)
        self.assertEqual(values["gnss fixes refused: no_transform"], "0")


if __name__ == "__main__":
    rospy.init_node("gnss_checker")
    rostest.rosrun("dynamic_drive", "gnss_drive", GnssDrive)
