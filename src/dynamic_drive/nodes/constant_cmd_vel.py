"""``constant_cmd_vel`` node: the thesis's "Teleop" baseline, a constant cmd_vel with no correction.

Publishes ``cmd_vel`` (geometry_msgs/Twist) = (``~speed``, 0, 0; 0, 0, ``~angular``) at ``~rate`` Hz on a
rospy.Timer until ``~duration`` s have passed (0 = forever), then zero Twists; a zero Twist on shutdown.
"""
import rospy
from geometry_msgs.msg import Twist

from dynamic_drive.nodes.common import load_params
from dynamic_drive.params import ParamSpec

TELEOP_SPECS = [
    ParamSpec("speed", 0.5, "linear.x, m/s", float, -5.0, 5.0),
    ParamSpec("angular", 0.0, "angular.z, rad/s", float, -10.0, 10.0),
    ParamSpec("rate", 20.0, "publish rate, Hz", float, 0.0, 1000.0, min_exclusive=True),
    ParamSpec("duration", 0.0, "drive this long (s), then publish zero Twists; 0 = forever", float, 0.0),
]


def main() -> None:
    """Entry point of ``rosrun dynamic_drive constant_cmd_vel``."""
    rospy.init_node("constant_cmd_vel")
    params = load_params(TELEOP_SPECS)
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    start = [None]

    def tick(_event: rospy.timer.TimerEvent) -> None:
        now = rospy.get_time()
        if start[0] is None or now < start[0]:   # first tick, or the clock jumped back
            start[0] = now
        twist = Twist()
        if params["duration"] == 0.0 or now - start[0] < params["duration"]:
            twist.linear.x, twist.angular.z = params["speed"], params["angular"]
        pub.publish(twist)

    timer = rospy.Timer(rospy.Duration(1.0 / params["rate"]), tick, reset=True)

    def stop() -> None:
        timer.shutdown()
        pub.publish(Twist())

    rospy.on_shutdown(stop)
    rospy.spin()
