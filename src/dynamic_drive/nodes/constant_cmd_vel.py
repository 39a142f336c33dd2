"""``constant_cmd_vel`` node: the thesis's "Teleop" baseline, a constant cmd_vel with no correction.

Publishes ``cmd_vel`` (geometry_msgs/Twist) = (``~speed``, 0, 0; 0, 0, ``~angular``) at ``~rate`` Hz on a
rospy.Timer until ``~duration`` s have passed or, with ``~distance`` > 0, until ``odom`` (nav_msgs/Odometry)
shows the robot that far along its start heading; then zero Twists. A zero Twist on shutdown.
"""
import math

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from dynamic_drive.analysis import along_line
from dynamic_drive.angles import yaw_from_quaternion
from dynamic_drive.nodes.common import load_params
from dynamic_drive.params import ParamSpec

TELEOP_SPECS = [
    ParamSpec("speed", 0.5, "linear.x, m/s", float, -5.0, 5.0),
    ParamSpec("angular", 0.0, "angular.z, rad/s", float, -10.0, 10.0),
    ParamSpec("rate", 20.0, "publish rate, Hz", float, 0.0, 1000.0, min_exclusive=True),
    ParamSpec("duration", 0.0, "drive this long (s), then publish zero Twists; 0 = forever", float, 0.0),
    ParamSpec("distance", 0.0, "drive this far along the start heading (m, from odom), then stop; 0 = unlimited",
              float, 0.0),
]


def main() -> None:
    """Entry point of ``rosrun dynamic_drive constant_cmd_vel``."""
    rospy.init_node("constant_cmd_vel")
    params = load_params(TELEOP_SPECS)
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    start = [None]
    state = {"origin": None, "along": 0.0}

    def on_odom(msg: Odometry) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        if not all(math.isfinite(v) for v in (p.x, p.y, q.z, q.w)):
            return
        if state["origin"] is None:
            state["origin"] = (p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        state["along"] = abs(along_line(p.x, p.y, state["origin"]))

    if params["distance"] > 0.0:
        rospy.Subscriber("odom", Odometry, on_odom, queue_size=1)

    def tick(_event: rospy.timer.TimerEvent) -> None:
        now = rospy.get_time()
        if start[0] is None or now < start[0]:   # first tick, or the clock jumped back
            start[0] = now
        twist = Twist()
        in_time = params["duration"] == 0.0 or now - start[0] < params["duration"]
        in_distance = params["distance"] == 0.0 or state["along"] < params["distance"]
        if in_time and in_distance:
            twist.linear.x, twist.angular.z = params["speed"], params["angular"]
        pub.publish(twist)

    timer = rospy.Timer(rospy.Duration(1.0 / params["rate"]), tick, reset=True)

    def stop() -> None:
        timer.shutdown()
        pub.publish(Twist())

    rospy.on_shutdown(stop)
    rospy.spin()
