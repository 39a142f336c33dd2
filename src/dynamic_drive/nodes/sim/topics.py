"""The topics the simulator publishes at its sensors' rates, their types, and how it publishes them."""
from typing import Dict

import rospy
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, NavSatFix
from tf2_msgs.msg import TFMessage

from dynamic_drive.nodes.common import make_publisher

# Every topic the simulator publishes at its sensors' rates, and its type (~wait_for_subscribers names these).
PUBLISHED_TOPICS = {"/clock": Clock, "imu/data": Imu, "odometry/ground_truth": Odometry,
                    "husky_velocity_controller/odom": Odometry, "odometry/filtered": Odometry,
                    "navsat/fix": NavSatFix, "/tf": TFMessage}


def sensor_publishers() -> Dict[str, rospy.Publisher]:
    """A synchronous publisher (queue_size=None) for each of PUBLISHED_TOPICS.

    rospy's queued publish ends in time.sleep(0), a thread switch per message that took much of the stepping
    loop's time (docs/pacing.md). Writing directly also keeps the order of /clock and sensor messages, and
    a subscriber that falls far behind slows the simulation down instead of losing messages."""
    return {topic: make_publisher(topic, msg_class, None, synchronous=True)
            for topic, msg_class in PUBLISHED_TOPICS.items()}


def ros_time(seconds: float) -> rospy.Time:
    """A sim time (s) as a message stamp."""
    return rospy.Time.from_sec(seconds)
