#!/usr/bin/env python3
"""rostest checker for faults.test: an IMU driver process dies and comes back; the nodes follow it."""
import os
import signal
import subprocess
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist

from dynamic_drive.msg import EulerAngles

IMU = ("{header: {frame_id: imu_link}, orientation: {x: 0.0, y: 0.0, z: 0.0998, w: 0.9950},"
       " orientation_covariance: [2.6e-07, 0, 0, 0, 2.6e-07, 0, 0, 0, 2.6e-07]}")


def start_driver():
    """A stand-in IMU driver: its own process publishing imu/data at 50 Hz (stamps filled in by rostopic)."""
    return subprocess.Popen(["rostopic", "pub", "-r", "50", "-s", "imu/data", "sensor_msgs/Imu", IMU],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)


class ImuRestart(unittest.TestCase):
    def test_nodes_follow_the_driver(self):
        eulers, cmds = [], []
        rospy.Subscriber("euler_angles", EulerAngles, lambda m: eulers.append(time.monotonic()))
        rospy.Subscriber("cmd_vel", Twist, lambda m: cmds.append((time.monotonic(), m.linear.x)))

        def wait(predicate, timeout, what):
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline:
                if predicate():
                    return
                time.sleep(0.02)
            self.fail("timed out waiting for " + what)

        for attempt in range(2):
            driver = start_driver()
            try:
                wait(lambda: eulers and eulers[-1] > time.monotonic() - 0.2, 30, "euler_angles from the driver")
                wait(lambda: cmds and cmds[-1][1] == 0.3, 10, "control2 driving")
            finally:
                os.killpg(driver.pid, signal.SIGKILL)    # the driver crashes
                driver.wait()
            killed = time.monotonic()
            wait(lambda killed=killed: cmds and cmds[-1][1] == 0.0 and cmds[-1][0] > killed, 5,
                 "zero Twist after the crash")
            stopped = next(t for t, v in cmds if t > killed and v == 0.0)
            self.assertLess(stopped - killed, 0.5, "attempt {}: zero Twist too late".format(attempt))
            time.sleep(0.5)
            self.assertEqual(cmds[-1][1], 0.0, "must stay stopped while the driver is down")


if __name__ == "__main__":
    rospy.init_node("faults_checker")
    rostest.rosrun("dynamic_drive", "faults_imu_restart", ImuRestart)
