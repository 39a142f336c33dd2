#!/usr/bin/env python3
"""A stand-in for twist_mux (not packaged in Debian) with husky_control's configuration: the freshest input of
the highest priority wins (joy_teleop/cmd_vel 10, cmd_vel 1, 0.5 s timeouts), the e_stop lock silences both;
the winner goes to husky_velocity_controller/cmd_vel, as twist_mux's cmd_vel_out does on a Husky."""
import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Bool

INPUTS = (("joy_teleop/cmd_vel", 10), ("cmd_vel", 1))
TIMEOUT = 0.5


def main() -> None:
    rospy.init_node("twist_mux")
    out = rospy.Publisher("husky_velocity_controller/cmd_vel", Twist, queue_size=1)
    latest = {}
    locked = [False]

    def on_input(msg: Twist, topic: str) -> None:
        latest[topic] = (rospy.get_time(), msg)
        now = rospy.get_time()
        fresh = [(priority, name) for name, priority in INPUTS
                 if name in latest and now - latest[name][0] <= TIMEOUT]
        if fresh and not locked[0] and max(fresh)[1] == topic:
            out.publish(msg)

    for name, _ in INPUTS:
        rospy.Subscriber(name, Twist, on_input, callback_args=name, queue_size=1)
    rospy.Subscriber("e_stop", Bool, lambda msg: locked.__setitem__(0, bool(msg.data)), queue_size=1)
    rospy.spin()


if __name__ == "__main__":
    main()
