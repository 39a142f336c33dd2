#!/usr/bin/env python3
"""rostest checker for replay.test: live euler_angles and control2 outputs against the recording."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist

from dynamic_drive.msg import ControllerState, EulerAngles


class ReplayCompare(unittest.TestCase):
    def test_live_outputs_match_the_recording(self):
        lock = threading.Lock()
        live, recorded = {}, {}
        live_states, recorded_states, cmds = [], [], []

        def keep(store):
            def callback(msg):
                with lock:
                    store[msg.header.stamp.to_nsec()] = (msg.roll, msg.pitch, msg.yaw)
            return callback

        rospy.Subscriber("euler_angles", EulerAngles, keep(live))
        rospy.Subscriber("recorded/euler_angles", EulerAngles, keep(recorded))
        rospy.Subscriber("control2/state", ControllerState, lambda m: live_states.append(m))
        rospy.Subscriber("recorded/control2/state", ControllerState, lambda m: recorded_states.append(m))
        rospy.Subscriber("cmd_vel", Twist, lambda m: cmds.append((m.linear.x, m.angular.z)))
        deadline = time.monotonic() + 90.0
        while time.monotonic() < deadline and len(recorded) < 700:   # the bag has 751 IMU messages
            time.sleep(0.2)
        time.sleep(2.0)
        with lock:
            common = sorted(set(live) & set(recorded))
            self.assertGreater(len(common), 0.95 * len(recorded), "live euler_angles missing for recorded stamps")
            errors = [max(abs(a - b) for a, b in zip(live[s], recorded[s])) for s in common]
        exact = sum(1 for e in errors if e <= 1e-9)
        # Tolerances: euler_angles is per message and exact, except where the stand-still hold differs
        # (live control2 starts from a zero Twist at its own time): 98 % exact, all within 0.01 rad.
        self.assertGreater(exact, 0.98 * len(common), "euler_angles differs from the recording")
        self.assertLess(max(errors), 0.01)
        # control2 ticks on /clock: about as many states as recorded, the same speed, bounded steering,
        # and an estimated offset that ends close to the recorded one.
        self.assertGreater(len(live_states), 0.8 * len(recorded_states))
        driving = [s for s in live_states if s.linear != 0.0]
        self.assertGreater(len(driving), 0.8 * len(live_states))
        self.assertTrue(all(s.linear == 0.5 for s in driving))
        self.assertTrue(all(math.isfinite(a) and abs(a) <= 0.2 * 0.5 + 1e-9 for _, a in cmds))
        self.assertAlmostEqual(live_states[-1].lateral_offset, recorded_states[-1].lateral_offset, delta=0.05)


if __name__ == "__main__":
    rospy.init_node("replay_checker")
    rostest.rosrun("dynamic_drive", "replay_compare", ReplayCompare)
