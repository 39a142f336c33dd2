#!/usr/bin/env python3
"""What any rospy node pays for control2's wiring, doing nothing else (run by bench/run.py, not a node of the
package): the topics control2 subscribes to without a GNSS pose source (``yaw_initial``, ``euler_angles``, ``odom``,
``e_stop``) with callbacks that return at once, and a Twist published on ``cmd_vel`` every tick of a 50 Hz
``rospy.Timer`` (``~rate``)."""
import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Float64

from dynamic_drive.msg import EulerAngles


def main():
    rospy.init_node("rospy_floor")
    rate = float(rospy.get_param("~rate", 50.0))
    rospy.Subscriber("yaw_initial", Float64, lambda _msg: None, queue_size=1)
    rospy.Subscriber("euler_angles", EulerAngles, lambda _msg: None, queue_size=1, tcp_nodelay=True)
    rospy.Subscriber("odom", Odometry, lambda _msg: None, queue_size=1, tcp_nodelay=True)
    rospy.Subscriber("e_stop", Bool, lambda _msg: None, queue_size=1)
    cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    rospy.Timer(rospy.Duration(1.0 / rate), lambda _event: cmd.publish(Twist()), reset=True)
    rospy.spin()


if __name__ == "__main__":
    main()
