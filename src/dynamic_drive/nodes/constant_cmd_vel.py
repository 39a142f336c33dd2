"""``constant_cmd_vel`` node: the thesis's "Teleop" baseline, a constant cmd_vel with no correction.

Publishes ``cmd_vel`` (geometry_msgs/Twist) = (``~speed``, 0, 0; 0, 0, ``~angular``) at ``~rate`` Hz on a
rospy.Timer until ``~duration`` s have passed or, with ``~distance`` > 0, until ``odom`` (nav_msgs/Odometry)
shows the robot that far along its start heading; then zero Twists. A zero Twist on shutdown.
"""
import math

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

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
            yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
            state["origin"] = (p.x, p.y, yaw)
        x0, y0, yaw0 = state["origin"]
        state["along"] = abs((p.x - x0) * math.cos(yaw0) + (p.y - y0) * math.sin(yaw0))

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
