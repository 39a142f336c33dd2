"""``constant_cmd_vel`` node: the thesis's "Teleop" baseline, a constant cmd_vel with no correction.

Publishes ``cmd_vel`` (geometry_msgs/Twist) = (``~speed``, 0, 0; 0, 0, ``~angular``) at ``~rate`` Hz on a
rospy.Timer until ``~duration`` s have passed or, with ``~distance`` > 0, until ``odom`` (nav_msgs/Odometry)
shows the robot that far along its start heading; then zero Twists. A zero Twist on shutdown. The logic is
in :mod:`dynamic_drive.teleop`.
"""
from typing import Optional

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from dynamic_drive.geometry import yaw_from_quaternion
from dynamic_drive.lockstep import LockstepConfig
from dynamic_drive.nodes.common import (
    ClockTicks,
    LastWord,
    LockstepInputs,
    load_config,
    lockstep_hello,
    publish_stamped_command,
)
from dynamic_drive.teleop import ConstantCommand, TeleopConfig

CONFIGS = (TeleopConfig, LockstepConfig)   # every ~parameter of the node


def main() -> None:
    """Entry point of ``rosrun dynamic_drive constant_cmd_vel``."""
    rospy.init_node("constant_cmd_vel")
    config = load_config(TeleopConfig)
    core = ConstantCommand(config)
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    lockstep_config = load_config(LockstepConfig)
    lockstep = LockstepInputs(lockstep_config.lockstep_timeout) if lockstep_config.lockstep else None

    def on_odom(msg: Odometry) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        core.on_odom(p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        if lockstep is not None:
            lockstep.heard("odom", msg.header.stamp.to_sec())

    if config.distance > 0.0:
        rospy.Subscriber("odom", Odometry, on_odom, queue_size=1)

    def tick(_event: Optional[rospy.timer.TimerEvent] = None) -> None:
        now = rospy.get_time()
        if lockstep is not None:
            lockstep.wait(now, ("odom",))
        twist = Twist()
        twist.linear.x, twist.angular.z = core.command(now)

        def publish() -> None:
            pub.publish(twist)
            if stamped is not None:
                publish_stamped_command(stamped, twist.linear.x, twist.angular.z, rospy.Time.from_sec(now))
        last_word.send(publish)

    stamped = lockstep_hello() if lockstep is not None else None
    last_word = LastWord()
    # In lockstep the ticks come from /clock, on the simulator's boundaries (nodes.common.ClockTicks).
    timer = (ClockTicks(config.rate, tick) if lockstep is not None
             else rospy.Timer(rospy.Duration(1.0 / config.rate), tick, reset=True))

    def stop() -> None:
        timer.shutdown()
        last_word.say(lambda: pub.publish(Twist()))   # no tick's command after it

    rospy.on_shutdown(stop)
    rospy.spin()
