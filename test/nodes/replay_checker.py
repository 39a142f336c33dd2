#!/usr/bin/env python3
"""rostest checker for replay.test: live euler_angles and control2 outputs against the recording."""
import math
import threading
import time
import unittest

import rosbag
import rospy
import rostest
from geometry_msgs.msg import Twist
from std_msgs.msg import Float64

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
        yaw_initial = {}
        rospy.Subscriber("yaw_initial", Float64, lambda m: yaw_initial.setdefault("live", m.data))
        with rosbag.Bag(rospy.get_param("~bag")) as bag:   # played unlatched: read it from the file
            yaw_initial["recorded"] = next(m.data for _, m, _ in bag.read_messages(["/yaw_initial"]))
        rospy.Subscriber("cmd_vel", Twist, lambda m: cmds.append((rospy.get_time(), m.linear.x, m.angular.z)))
        deadline = time.monotonic() + 90.0
        while time.monotonic() < deadline and len(recorded) < 680:   # the bag has 721 IMU messages
            time.sleep(0.2)
        time.sleep(2.0)
        with lock:
            common = sorted(set(live) & set(recorded))
            self.assertGreater(len(common), 0.95 * len(recorded), "live euler_angles missing for recorded stamps")
            errors = {s: max(abs(a - b) for a, b in zip(live[s], recorded[s])) for s in common}
        # euler_angles is per message and exact, except while the stand-still hold differs: the live
        # euler_angles holds yaw until the live control2's first moving command, whose start depends on ROS
        # timing (the recording's control2 drove from t = 0). Up to then within 0.01 rad; after it, exact.
        moving = [t for t, v, _ in cmds if v != 0.0]
        self.assertTrue(moving, "live control2 never drove")
        settled = moving[0] + 0.2   # s of sim time: that command reaching euler_angles, plus what was in flight
        late = [s for s in common if s * 1e-9 > settled]
        self.assertGreater(len(late), 0.9 * len(common), "live control2 started driving late")
        # If the live euler_angles took yaw_initial from another IMU message than the recording did (it
        # connected to the player late), yaw snaps to a different yaw_initial inside the deadband (1e-5 rad).
        same_start = yaw_initial["live"] == yaw_initial["recorded"]
        tolerance = 1e-9 if same_start else 1e-5 + 1e-9
        inexact = [(s * 1e-9, errors[s]) for s in late if errors[s] > tolerance]
        self.assertFalse(inexact, "euler_angles differs from the recording after the start (same yaw_initial: {})"
                         .format(same_start))
        self.assertLess(max(errors.values()), 0.01)
        # control2 ticks on /clock: about as many states as recorded, the same speed, bounded steering,
        # and an estimated offset that ends close to the recorded one.
        self.assertGreater(len(live_states), 0.8 * len(recorded_states))
        driving = [s for s in live_states if s.linear != 0.0]
        self.assertGreater(len(driving), 0.8 * len(live_states))
        self.assertTrue(all(s.linear == 0.5 for s in driving))
        self.assertTrue(all(math.isfinite(a) and abs(a) <= 0.2 * 0.5 + 1e-9 for _, _, a in cmds))
        self.assertAlmostEqual(live_states[-1].lateral_offset, recorded_states[-1].lateral_offset, delta=0.05)


if __name__ == "__main__":
    rospy.init_node("replay_checker")
    rostest.rosrun("dynamic_drive", "replay_compare", ReplayCompare)
