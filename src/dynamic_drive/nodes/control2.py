"""``control2`` node: straight-line control (thesis Annex B, cleaned up, and better modes).

Subscribes ``euler_angles`` (dynamic_drive/EulerAngles), ``yaw_initial`` (std_msgs/Float64), ``odom``
(nav_msgs/Odometry, used by line mode and for the distance) and ``e_stop`` (std_msgs/Bool). Publishes
``cmd_vel`` (geometry_msgs/Twist) and ``~state`` (dynamic_drive/ControllerState) on a rospy.Timer at
``~rate``. Live changes through dynamic_reconfigure. All the logic is in :mod:`dynamic_drive.heading_control`.
"""
import threading

import roslib.launcher
import rospy

# dynamic_reconfigure.server calls roslib.load_manifest (a rosbuild relic: catkin already has every path),
# which parses manifests with rosdep: CPU time at every start, and "the rosdep view is empty" on a
# machine without `rosdep init`. Marking it loaded skips just that.
if hasattr(roslib.launcher, "_bootstrapped") and "dynamic_reconfigure" not in roslib.launcher._bootstrapped:
    roslib.launcher._bootstrapped.append("dynamic_reconfigure")
from dynamic_reconfigure.server import Server as ReconfigureServer  # after the lines above
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Float64

from dynamic_drive.cfg import Control2Config
from dynamic_drive.heading_control import LIVE_PARAMS, ControlConfig, ControlOutput, StraightLineController
from dynamic_drive.msg import ControllerState, EulerAngles
from dynamic_drive.node_support import WARN_PERIOD, PublishConfig, load_config, make_publisher
from dynamic_drive.params import ParameterError

CONFIGS = (ControlConfig, PublishConfig)   # every ~parameter of the node, in table order


class Control2Node:
    """rospy wiring around StraightLineController. Callbacks and the timer share the core under one lock."""

    def __init__(self) -> None:
        self.core = StraightLineController(load_config(ControlConfig))
        self.lock = threading.Lock()
        self.last_stop_reason = ""
        cfg = self.core.config
        synchronous = load_config(PublishConfig).synchronous_publish
        self.cmd_pub = make_publisher("cmd_vel", Twist, 1, synchronous)
        self.state_pub = make_publisher("~state", ControllerState, 10, synchronous)
        rospy.Subscriber("yaw_initial", Float64, self._on_yaw_initial, queue_size=1)
        rospy.Subscriber("euler_angles", EulerAngles, self._on_euler, queue_size=1, tcp_nodelay=True)
        rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=1, tcp_nodelay=True)
        rospy.Subscriber("e_stop", Bool, self._on_e_stop, queue_size=1)
        self.reconfigure = ReconfigureServer(Control2Config, self._on_reconfigure)
        rospy.on_shutdown(self._on_shutdown)
        # reset=True: when /clock jumps back (bag loop, sim reset) the timer restarts instead of dying.
        self.timer = rospy.Timer(rospy.Duration(1.0 / cfg.rate), self._on_timer, reset=True)
        rospy.loginfo("control2: mode %s, speed %.3f m/s, rate %.0f Hz, distance %s", cfg.mode, cfg.speed,
                      cfg.rate, cfg.distance or "unlimited")

    def _on_yaw_initial(self, msg: Float64) -> None:
        with self.lock:
            self.core.set_yaw_initial(msg.data)

    def _on_euler(self, msg: EulerAngles) -> None:
        with self.lock:
            self.core.on_euler(msg.roll, msg.pitch, msg.yaw, rospy.get_time())

    def _on_odom(self, msg: Odometry) -> None:
        p = msg.pose.pose.position
        with self.lock:
            self.core.on_odom(p.x, p.y, rospy.get_time())

    def _on_e_stop(self, msg: Bool) -> None:
        with self.lock:
            changed = self.core.e_stop != bool(msg.data)
            self.core.set_e_stop(msg.data)
        if changed:   # e-stop publishers often repeat their state at a rate: log the changes only
            (rospy.logwarn if msg.data else rospy.loginfo)("control2: e_stop %s", "ON" if msg.data else "released")

    def _on_reconfigure(self, config: Control2Config, _level: int) -> Control2Config:
        changes = {name: config[name] for name in LIVE_PARAMS}
        with self.lock:
            try:
                applied = self.core.reconfigure(changes)
            except ParameterError as error:
                rospy.logerr("control2: rejected reconfigure: %s", error)
                applied = self.core.config
        for name in LIVE_PARAMS:
            config[name] = getattr(applied, name)
        return config

    def _on_timer(self, _event: rospy.timer.TimerEvent) -> None:
        with self.lock:
            out = self.core.step(rospy.get_time())
            rejected = self.core.rejected_inputs
        self._publish(out)
        if out.stop_reason and out.stop_reason != self.last_stop_reason:
            rospy.loginfo("control2: zero Twist (%s)", out.stop_reason)
        elif out.stop_reason:
            rospy.logwarn_throttle(WARN_PERIOD, "control2: zero Twist (%s)", out.stop_reason)
        self.last_stop_reason = out.stop_reason
        if rejected:
            rospy.logwarn_throttle(WARN_PERIOD, "control2: ignored %d inputs with NaN/inf", rejected)

    def _publish(self, out: ControlOutput) -> None:
        twist = Twist()
        twist.linear.x, twist.angular.z = out.linear, out.angular
        self.cmd_pub.publish(twist)
        state = ControllerState()
        state.header.stamp = rospy.Time.now()
        state.mode, state.phase, state.stop_reason = out.mode, out.phase, out.stop_reason
        state.yaw_error, state.lateral_offset, state.distance = out.yaw_error, out.lateral_offset, out.distance
        state.linear, state.angular = out.linear, out.angular
        self.state_pub.publish(state)

    def _on_shutdown(self) -> None:
        self.timer.shutdown()
        self.cmd_pub.publish(Twist())   # the last word to the motors is "stop"


def main() -> None:
    """Entry point of ``rosrun dynamic_drive control2``."""
    rospy.init_node("control2")
    Control2Node()
    rospy.spin()
