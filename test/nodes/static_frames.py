#!/usr/bin/env python3
"""Publishes fixed, unrotated sensor mounts on /tf_static (latched), as static_transform_publisher would:
``static_frames.py PARENT CHILD [PARENT CHILD ...]`` (the golden bags' IMU messages are in imu_link)."""
import sys

import rospy
from geometry_msgs.msg import TransformStamped
from tf2_msgs.msg import TFMessage


def main() -> None:
    rospy.init_node("static_frames")
    names = rospy.myargv(sys.argv)[1:]
    transforms = []
    for parent, child in zip(names[::2], names[1::2]):
        mount = TransformStamped()
        mount.header.frame_id, mount.child_frame_id = parent, child
        mount.transform.rotation.w = 1.0
        transforms.append(mount)
    rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True).publish(TFMessage(transforms))
    rospy.spin()


if __name__ == "__main__":
    main()
