#!/usr/bin/env python3
"""rostest checker for control2 (see control2.test)."""
import math
import os
import signal
import subprocess
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from std_msgs.msg import Bool, Float64

from dynamic_drive.msg import ControllerState, EulerAngles


class Control2Wiring(unittest.TestCase):
    def setUp(self):
        self.cmds = []
        self.states = []
        self.lock = threading.Lock()
        rospy.Subscriber("cmd_vel", Twist, self._on_cmd)
        rospy.Subscriber("control2/state", ControllerState, self._on_state)
        self.euler_pub = rospy.Publisher("euler_angles", EulerAngles, queue_size=10)
        self.yaw0_pub = rospy.Publisher("yaw_initial", Float64, queue_size=1, latch=True)
        self.e_stop_pub = rospy.Publisher("e_stop", Bool, queue_size=1, latch=True)
        self.feeding = threading.Event()
        self.feed_lock = threading.Lock()   # held while publishing: once stop_feeding returns, nothing more goes out
        self.feeder = threading.Thread(target=self._feed, daemon=True)
        self.feeder.start()

    def _on_cmd(self, msg):
        with self.lock:
            self.cmds.append((time.monotonic(), msg.linear.x, msg.angular.z))

    def _on_state(self, msg):
        with self.lock:
            self.states.append(msg)

    def _feed(self):
        rate = rospy.Rate(50)
        while not rospy.is_shutdown():   # the test's IMU stand-in, not a node under test
            with self.feed_lock:
                if self.feeding.is_set():
                    self.euler_pub.publish(EulerAngles(yaw=0.0))
            rate.sleep()

    def stop_feeding(self):
        with self.feed_lock:
            self.feeding.clear()

    def wait_for(self, predicate, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                if predicate():
                    return
            time.sleep(0.01)
        self.fail("timed out waiting for " + what)

    def last_cmd(self):
        return self.cmds[-1] if self.cmds else (0.0, None, None)

    def test_wiring(self):
        self.wait_for(lambda: self.cmds, 20, "any cmd_vel")
        self.wait_for(lambda: self.states and self.states[-1].stop_reason == "no_yaw_initial", 5, "no_yaw_initial")
        self.yaw0_pub.publish(Float64(0.0))
        self.feeding.set()
        self.wait_for(lambda: self.last_cmd()[1] == 0.5, 5, "driving at 0.5 m/s")

        # The IMU stream stops: a zero Twist within sensor_timeout + one cycle.
        self.stop_feeding()
        stopped_at = time.monotonic()
        self.wait_for(lambda: self.last_cmd()[1] == 0.0, 2, "zero Twist after the stall")
        with self.lock:
            first_zero = next(t for t, v, _ in self.cmds if t >= stopped_at and v == 0.0)
        self.assertLess(first_zero - stopped_at, 0.2 + 0.02 + 0.1, "zero Twist came too late")
        # ~state comes on a connection of its own: its message of that tick may follow the zero Twist
        self.wait_for(lambda: self.states[-1].stop_reason == "euler_angles_stale", 1, "stop reason euler_angles_stale")
        self.feeding.set()
        self.wait_for(lambda: self.last_cmd()[1] == 0.5, 2, "resume when data returns")

        self.e_stop_pub.publish(Bool(True))
        self.wait_for(lambda: self.last_cmd()[1] == 0.0, 2, "stop on e_stop")
        time.sleep(0.3)
        self.assertEqual(self.last_cmd()[1], 0.0, "e_stop must stay latched")
        self.e_stop_pub.publish(Bool(False))
        self.wait_for(lambda: self.last_cmd()[1] == 0.5, 2, "resume after e_stop release")

        # distance 1.5 m at 0.5 m/s (dead-reckoned, no odom): about 3 s of driving in all.
        self.wait_for(lambda: self.states and self.states[-1].stop_reason == "distance_reached", 10,
                      "distance stop")
        time.sleep(0.3)
        self.assertEqual(self.last_cmd()[1:], (0.0, 0.0))
        with self.lock:
            self.assertTrue(all(math.isfinite(v) and math.isfinite(w) and abs(w) <= 1.0 for _, v, w in self.cmds))

    def test_bad_parameter_exits_naming_it(self):
        cases = (("_gain:=-1.0", "~gain"), ("_rate:=0", "~rate"), ("_mode:=fast", "~mode"))
        for index, (param, fragment) in enumerate(cases):
            # A fresh node name each time: private parameters stay on the parameter server.
            name = f"__name:=bad_control2_{index}"
            proc = subprocess.run(["rosrun", "dynamic_drive", "control2", name, param],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=30)
            self.assertEqual(proc.returncode, 2, proc.stdout)
            self.assertIn(fragment, proc.stdout)
            self.assertIn("allowed", proc.stdout)

    def test_zero_twist_on_sigint_and_sigterm(self):
        for index, sig in enumerate((signal.SIGINT, signal.SIGTERM)):
            self._zero_twist_on(sig, "/sig{}".format(index))

    def _zero_twist_on(self, sig, ns):
        received = []
        rospy.Subscriber(ns + "/cmd_vel", Twist, lambda m: received.append((m.linear.x, m.angular.z)))
        feed = rospy.Publisher(ns + "/euler_angles", EulerAngles, queue_size=10)
        yaw0 = rospy.Publisher(ns + "/yaw_initial", Float64, queue_size=1, latch=True)
        yaw0.publish(Float64(0.0))
        proc = subprocess.Popen(["rosrun", "dynamic_drive", "control2", "__name:=sig_control2", "__ns:=" + ns,
                                 "_autostart:=true",
                                 "_speed:=0.3"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        try:
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and (not received or received[-1][0] != 0.3):
                feed.publish(EulerAngles(yaw=0.0))
                time.sleep(0.02)
            self.assertTrue(received and received[-1][0] == 0.3, "control2 under test never drove")
            os.killpg(proc.pid, sig)
            # Keep the data fresh until it exits, so only the shutdown hook can produce the final zero.
            deadline = time.monotonic() + 10
            while proc.poll() is None and time.monotonic() < deadline:
                feed.publish(EulerAngles(yaw=0.0))
                time.sleep(0.02)
            time.sleep(0.3)
            self.assertEqual(received[-1], (0.0, 0.0), "last command before exit ({}) was not a zero Twist".format(sig))
        finally:
            if proc.poll() is None:
                proc.kill()


if __name__ == "__main__":
    rospy.init_node("control2_checker")
    rostest.rosrun("dynamic_drive", "control2_wiring", Control2Wiring)
