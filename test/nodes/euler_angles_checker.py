#!/usr/bin/env python3
"""rostest checker for euler_angles (see euler_angles.test)."""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped, Twist
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64
from std_srvs.srv import Trigger
from tf.transformations import quaternion_from_euler, quaternion_multiply
from tf2_msgs.msg import TFMessage

from dynamic_drive.msg import EulerAngles


def imu(roll, pitch, yaw, stamp, frame="imu_link", cov0=0.0):
    msg = Imu()
    msg.header.stamp, msg.header.frame_id = stamp, frame
    q = quaternion_from_euler(roll, pitch, yaw)
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = q
    msg.orientation_covariance[0] = cov0
    return msg


# The IMU mounts the checker publishes on /tf_static: base_link -> frame (roll, pitch, yaw of the mount).
MOUNTS = {"imu_link": (0.0, 0.0, 0.0), "imu_b": (0.0, 0.0, 0.0), "imu_c": (0.0, 0.0, 0.0),
          "imu_flipped": (math.pi, 0.0, math.pi / 2.0)}   # upside down and yawed 90 degrees


def publish_mounts():
    transforms = []
    for frame, rpy in MOUNTS.items():
        mount = TransformStamped()
        mount.header.frame_id, mount.child_frame_id = "base_link", frame
        r = mount.transform.rotation
        r.x, r.y, r.z, r.w = quaternion_from_euler(*rpy)
        transforms.append(mount)
    publisher = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
    publisher.publish(TFMessage(transforms))
    return publisher


class EulerAnglesWiring(unittest.TestCase):
    def setUp(self):
        self.mounts = publish_mounts()
        self.received = []
        self.cond = threading.Condition()
        rospy.Subscriber("euler_angles", EulerAngles, self._on_euler)
        self.imu_pub = rospy.Publisher("imu/data", Imu, queue_size=10)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=10)
        deadline = rospy.Time.now() + rospy.Duration(20)
        # Connected to imu/data and to the mounts (latched: sent on connection), so that the first IMU message in
        # imu_link does not race the mounts (on a loaded machine it did: dropped as no_transform).
        while ((self.imu_pub.get_num_connections() == 0 or self.mounts.get_num_connections() == 0)
               and rospy.Time.now() < deadline):
            rospy.sleep(0.05)
        self.assertGreater(self.imu_pub.get_num_connections(), 0, "euler_angles did not subscribe to imu/data")
        self.assertGreater(self.mounts.get_num_connections(), 0, "euler_angles did not subscribe to /tf_static")
        rospy.sleep(0.5)   # the latched mounts on their way through euler_angles' callback

    def _on_euler(self, msg):
        with self.cond:
            self.received.append(msg)
            self.cond.notify_all()

    def send(self, msg, expect_output=True):
        with self.cond:
            before = len(self.received)
        self.imu_pub.publish(msg)
        with self.cond:
            self.cond.wait_for(lambda: len(self.received) > before, timeout=2.0 if expect_output else 0.5)
            out = self.received[before:] if len(self.received) > before else []
        if expect_output:
            self.assertEqual(len(out), 1, "expected exactly one euler_angles message")
            return out[0]
        self.assertEqual(out, [], "a bad IMU message produced output")
        return None

    def latched_yaw_initial(self):
        return rospy.wait_for_message("yaw_initial", Float64, timeout=5.0).data

    def test_everything_in_order(self):
        now = rospy.Time.now()
        bad = imu(0, 0, 0.1, now)
        bad.orientation.x = float("nan")
        self.send(bad, expect_output=False)
        self.send(imu(0, 0, 0, now, cov0=-1.0), expect_output=False)       # REP-145: no orientation
        zero = imu(0, 0, 0, now)
        zero.orientation.x = zero.orientation.y = zero.orientation.z = zero.orientation.w = 0.0
        self.send(zero, expect_output=False)

        stamp = rospy.Time(1234, 5678)
        out = self.send(imu(0.1, -0.2, 0.5, stamp))
        self.assertEqual((out.header.stamp, out.header.frame_id), (stamp, "base_link"))   # turned into base_link
        self.assertAlmostEqual(out.roll, 0.1, places=9)
        self.assertAlmostEqual(out.pitch, -0.2, places=9)
        self.assertAlmostEqual(out.yaw, 0.5, places=9)
        # A late subscriber still gets the latched yaw_initial.
        self.assertAlmostEqual(self.latched_yaw_initial(), 0.5, places=9)

        self.assertEqual(self.send(imu(0, 0, 0.5 + 5e-4, now)).yaw, out.yaw)    # inside the 1e-3 deadband
        # A frame_id that changes, and stamps of zero, far in the future and going back: stamps passed through.
        for stamp, frame in ((rospy.Time(0), "imu_b"), (rospy.Time(4e9), "imu_link"), (rospy.Time(10), "imu_c")):
            moved = self.send(imu(0, 0, 0.6, stamp, frame=frame))
            self.assertEqual((moved.header.stamp, moved.header.frame_id), (stamp, "base_link"))
            self.assertAlmostEqual(moved.yaw, 0.6, places=9)
        # An IMU mounted upside down and yawed 90 degrees reports its own frame: base_link's attitude comes out.
        mount = quaternion_from_euler(*MOUNTS["imu_flipped"])
        flipped = imu(0, 0, 0, now, frame="imu_flipped")
        o = flipped.orientation
        o.x, o.y, o.z, o.w = quaternion_multiply(quaternion_from_euler(0.05, -0.1, 0.7), mount)
        base = self.send(flipped)
        for got, want in zip((base.roll, base.pitch, base.yaw), (0.05, -0.1, 0.7)):
            self.assertAlmostEqual(got, want, delta=1e-6)
        # A frame with no transform: dropped (counted), never published unrotated.
        self.send(imu(0, 0, 0.6, now, frame="camera_link"), expect_output=False)
        self.assertAlmostEqual(self.send(imu(0, 0, 0.8, now)).yaw, 0.8, places=9)

        self.cmd_pub.publish(Twist())                                          # commanded to stand still
        rospy.sleep(0.2)
        self.assertEqual(self.send(imu(0, 0, 0.9, now)).yaw, out.yaw)
        rospy.sleep(0.6)                                                       # the stop command expires
        self.assertAlmostEqual(self.send(imu(0, 0, 0.9, now)).yaw, 0.9, places=9)

        rospy.wait_for_service("euler_angles/reset", timeout=5.0)
        self.assertTrue(rospy.ServiceProxy("euler_angles/reset", Trigger)().success)
        self.assertAlmostEqual(self.send(imu(0, 0, -3.0, now)).yaw, -3.0, places=9)
        rospy.sleep(0.2)
        self.assertAlmostEqual(self.latched_yaw_initial(), -3.0, places=9)
        # Across the +-pi seam: 3.1415 and -3.1415 are 1.85e-4 apart, inside the deadband after a reset.
        self.assertTrue(rospy.ServiceProxy("euler_angles/reset", Trigger)().success)
        first = self.send(imu(0, 0, 3.1415, now))
        self.assertEqual(self.send(imu(0, 0, -3.1415, now)).yaw, first.yaw)

        diag = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=5.0)
        status = {s.name: {kv.key: kv.value for kv in s.values} for s in diag.status}
        orientation = [v for k, v in status.items() if "orientation" in k]
        self.assertTrue(orientation, f"no orientation diagnostics: {list(status)}")
        self.assertEqual(orientation[0]["dropped"], "4")
        self.assertEqual(orientation[0]["dropped no_transform"], "1")
        self.assertTrue(all(math.isfinite(m.yaw) for m in self.received))


if __name__ == "__main__":
    rospy.init_node("euler_angles_checker")
    rostest.rosrun("dynamic_drive", "euler_angles_wiring", EulerAnglesWiring)
