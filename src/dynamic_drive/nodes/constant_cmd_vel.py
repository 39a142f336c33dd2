"""``constant_cmd_vel`` node: the thesis's "Teleop" baseline, a constant cmd_vel with no correction.

Publishes ``cmd_vel`` (geometry_msgs/Twist) = (``~speed``, 0, 0; 0, 0, ``~angular``) at ``~rate`` Hz on a
rospy.Timer until ``~duration`` s have passed or, with ``~distance`` > 0, until ``odom`` (nav_msgs/Odometry)
shows the robot that far along its start heading; then zero Twists. A zero Twist on shutdown. The logic is
in :mod:`dynamic_drive.teleop`.
"""
import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from dynamic_drive.geometry import yaw_from_quaternion
from dynamic_drive.lockstep import LockstepConfig
from dynamic_drive.nodes.common import LastWord, load_config, timing_for
from dynamic_drive.teleop import ConstantCommand, TeleopConfig

CONFIGS = (TeleopConfig, LockstepConfig)   # every ~parameter of the node


def main() -> None:
    """Entry point of ``rosrun dynamic_drive constant_cmd_vel``."""
    rospy.init_node("constant_cmd_vel")
    config = load_config(TeleopConfig)
    core = ConstantCommand(config)
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    timing = timing_for(load_config(LockstepConfig))   # in lockstep: ticks from /clock, each command said back

    def on_odom(msg: Odometry) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        core.on_odom(p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        timing.heard("odom", msg.header.stamp.to_sec())

    if config.distance > 0.0:
        rospy.Subscriber("odom", Odometry, on_odom, queue_size=1)

    def tick() -> None:
        now = rospy.get_time()
        timing.wait(now, ("odom",))
        twist = Twist()
        twist.linear.x, twist.angular.z = core.command(now)

        def publish() -> None:
            pub.publish(twist)
            timing.said(twist.linear.x, twist.angular.z, now)
        last_word.send(publish)

    last_word = LastWord()
    timer = timing.start_ticks(config.rate, tick)

    def stop() -> None:
        timer.shutdown()
        last_word.say(lambda: pub.publish(Twist()))   # no tick's command after it

    rospy.on_shutdown(stop)
    rospy.spin()
