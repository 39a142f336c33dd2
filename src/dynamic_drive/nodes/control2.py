"""``control2`` node: straight-line control (thesis Annex B, cleaned up, and better modes).

Subscribes ``euler_angles`` (dynamic_drive/EulerAngles), ``yaw_initial`` (std_msgs/Float64), ``odom``
(nav_msgs/Odometry: line mode's line, the distance), ``e_stop`` (std_msgs/Bool); with ``~pose_source:=gnss``
also ``fix`` (sensor_msgs/NavSatFix) and ``/tf_static`` (the antenna's mount in ``~base_frame``). Idle and
silent until asked to drive: action ``~drive`` (dynamic_drive/DriveStraight), service ``~enable`` (std_srvs/SetBool), or
``~autostart``. While driving it publishes ``cmd_vel`` (geometry_msgs/Twist) and ``~state``
(dynamic_drive/ControllerState) on a rospy.Timer at ``~rate``; after every stop, zero Twists for
``~stop_hold``, then nothing. For rviz, in odometry's frame: ``~line`` (visualization_msgs/Marker, latched: the
line being driven, deleted when the drive ends) and ``~path`` (nav_msgs/Path: the positions driven along it,
10 per metre at most). Health on /diagnostics; live changes through dynamic_reconfigure. All the logic is
in :mod:`dynamic_drive.control`.
"""
import math
import threading
from typing import Optional, Union

import roslib.launcher
import rospy

# dynamic_reconfigure.server calls roslib.load_manifest (a rosbuild relic: catkin already has every path),
# which parses manifests with rosdep: CPU time at every start, and "the rosdep view is empty" on a
# machine without `rosdep init`. Marking it loaded skips just that.
if hasattr(roslib.launcher, "_bootstrapped") and "dynamic_reconfigure" not in roslib.launcher._bootstrapped:
    roslib.launcher._bootstrapped.append("dynamic_reconfigure")
import actionlib
import diagnostic_updater
from dynamic_reconfigure.server import Server as ReconfigureServer  # after the lines above
from geometry_msgs.msg import Point, PoseStamped, Twist
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import NavSatFix
from std_msgs.msg import Bool, Float64
from std_srvs.srv import SetBool, SetBoolRequest, SetBoolResponse
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker

from dynamic_drive.cfg import Control2Config
from dynamic_drive.control.config import (
    LIVE_PARAMS,
    ControlConfig,
    ControllerConfig,
    LineGains,
    PidGains,
    PivotConfig,
    ThesisGains,
)
from dynamic_drive.control.controller import ControlOutput, StraightLineController
from dynamic_drive.control.diagnosis import diagnose
from dynamic_drive.control.drive import PIVOT, DriveRequest
from dynamic_drive.control.gnss_pose import FixInput, GnssPoseConfig
from dynamic_drive.control.inputs import EULER_ANGLES, ODOM
from dynamic_drive.control.slip import NOT_OBSERVABLE, SlipConfig, SlipEstimate
from dynamic_drive.control.speed_policy import SpeedPolicyConfig
from dynamic_drive.control.states import CANCELLED, DISABLED, IDLE, PREEMPTED
from dynamic_drive.control.tilt import TiltConfig
from dynamic_drive.frames import MountConfig, StaticFrames
from dynamic_drive.geometry import yaw_from_quaternion
from dynamic_drive.lockstep import LockstepConfig
from dynamic_drive.markers import PathDecimator, line_points
from dynamic_drive.msg import (
    ControllerState,
    DriveStraightAction,
    DriveStraightFeedback,
    DriveStraightResult,
    EulerAngles,
)
from dynamic_drive.msg import SlipEstimate as SlipEstimateMsg
from dynamic_drive.nodes.common import (
    WARN_PERIOD,
    ImmediateFixes,
    LastWord,
    LockstepFixes,
    PublishConfig,
    Throttle,
    fail_startup,
    load_config,
    make_publisher,
    static_mounts,
    timing_for,
)
from dynamic_drive.params import ParameterError

# every ~parameter of the node, in table order (GNSS_CONFIGS: their own table, in docs/pose_sources.md)
GNSS_CONFIGS = (GnssPoseConfig, MountConfig, SlipConfig)
CONFIGS = ((ControlConfig, ThesisGains, PidGains, LineGains, PivotConfig) + GNSS_CONFIGS
           + (TiltConfig, SpeedPolicyConfig, PublishConfig, LockstepConfig))
LINE_COLOUR = (1.0, 0.0, 1.0, 1.0)   # ~line's RGBA: magenta, found by the rviz screenshot test


class LineDrawing:
    """control2's view of the drive for rviz, in odometry's frame: ``~line`` (visualization_msgs/Marker, latched:
    the line being driven, deleted when the drive ends) and ``~path`` (nav_msgs/Path: the positions driven along
    it, 10 per metre at most). Odometry's callback and the timer share it under its own lock."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.line_pub = rospy.Publisher("~line", Marker, queue_size=1, latch=True)
        self.path_pub = rospy.Publisher("~path", Path, queue_size=1)
        self.drawn_line: Optional[tuple] = None
        self.path = PathDecimator()
        self.path_changed = False
        self.path_published = -math.inf
        self.odom_frame = "odom"
        self.odom_z = 0.0   # m: the line is drawn at the height odometry had when it was drawn

    def on_odom(self, frame_id: str, x: float, y: float, z: float) -> None:
        """An odometry position (m): odometry's frame and height for the line, a point of the path."""
        with self.lock:
            self.odom_frame = frame_id or self.odom_frame
            self.odom_z = z if math.isfinite(z) else 0.0
            if self.drawn_line is not None and self.path.add(x, y, z):
                self.path_changed = True

    def draw(self, line: Optional[tuple]) -> None:
        """~line when the line changes (a new drive, its start from odometry, its end); ~path at most twice a
        second while it grows."""
        now = rospy.get_time()
        if line != self.drawn_line:
            marker = Marker()
            # Stamp 0: drawn with the latest transform of its frame (the line is fixed in odometry's frame; at the
            # stamp of its drawing, rviz may not have the transform yet and drops a latched marker for good).
            marker.header.stamp, marker.header.frame_id = rospy.Time(0), self.odom_frame
            marker.ns, marker.id, marker.type = "control2_line", 0, Marker.LINE_STRIP
            if line is None:
                marker.action = Marker.DELETE
            else:
                origin, direction, length = line
                for x, y, z in line_points(origin, direction, length, self.odom_z):
                    marker.points.append(Point(x, y, z))
                marker.action, marker.scale.x = Marker.ADD, 0.05
                marker.color.r, marker.color.g, marker.color.b, marker.color.a = LINE_COLOUR
                marker.pose.orientation.w = 1.0
            self.line_pub.publish(marker)
            with self.lock:
                self.drawn_line = line
                if line is not None:
                    self.path.clear()
        if (self.path_changed and (now - self.path_published >= 0.5 or now < self.path_published)
                and self.path_pub.get_num_connections()):   # building it costs: only for a listener
            path = Path()
            path.header.stamp, path.header.frame_id = rospy.Time.now(), self.odom_frame
            with self.lock:
                points = list(self.path.points)
                self.path_changed = False
            for x, y, z in points:
                pose = PoseStamped()
                pose.header = path.header
                pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = x, y, z
                pose.pose.orientation.w = 1.0
                path.poses.append(pose)
            self.path_pub.publish(path)
            self.path_published = now


class DriveOutputs:
    """What control2 publishes each tick of a drive: ``cmd_vel``, ``~state`` and ``~slip`` (in ``base_frame``)."""

    def __init__(self, synchronous: bool, base_frame: str) -> None:
        self.cmd = make_publisher("cmd_vel", Twist, 1, synchronous)
        self.state = make_publisher("~state", ControllerState, 10, synchronous)
        self.slip = make_publisher("~slip", SlipEstimateMsg, 10, synchronous)
        self.base_frame = base_frame

    def publish(self, out: ControlOutput, slip: SlipEstimate) -> None:
        """The tick's command, and for their listeners its state and the side slip behind it (messages that
        nobody receives would still be built at every tick)."""
        twist = Twist()
        twist.linear.x, twist.angular.z = out.linear, out.angular
        self.cmd.publish(twist)
        stamp = rospy.Time.now()
        if self.state.get_num_connections():
            self._publish_state(out, stamp)
        if self.slip.get_num_connections():
            self._publish_slip(slip, stamp)

    def _publish_state(self, out: ControlOutput, stamp: rospy.Time) -> None:
        state = ControllerState()
        state.header.stamp = stamp
        state.mode, state.phase, state.stop_reason = out.mode, out.phase, out.stop_reason
        state.yaw_error, state.lateral_offset, state.distance = out.yaw_error, out.lateral_offset, out.distance
        state.linear, state.angular = out.linear, out.angular
        self.state.publish(state)

    def _publish_slip(self, slip: SlipEstimate, stamp: rospy.Time) -> None:
        estimate = SlipEstimateMsg()
        estimate.header.stamp = rospy.Time.from_sec(slip.stamp) if slip.valid else stamp
        estimate.header.frame_id = self.base_frame
        estimate.lateral_velocity, estimate.slip_angle = slip.lateral_velocity, slip.slip_angle
        estimate.longitudinal_slip, estimate.source, estimate.valid = slip.longitudinal_slip, slip.source, slip.valid
        self.slip.publish(estimate)


class Control2Node:
    """rospy wiring around StraightLineController. Callbacks, the action server and the timer share the core
    under one lock."""

    def __init__(self) -> None:
        try:
            self.core = StraightLineController(load_config(ControllerConfig))
        except ValueError as error:   # limits that contradict each other (each alone was checked on loading)
            fail_startup(str(error))
        self.lock = threading.Lock()
        self.last_word = LastWord()   # the shutdown's zero Twist, after which no tick publishes
        self.last_stop_reason = ""
        self.stop_warning, self.rejected_warning = Throttle(), Throttle()   # the timer's repeated warnings
        self.rejected_warned = 0   # how many rejected inputs the last warning counted
        self.goal = None   # the goal handle being driven, if a goal (not ~enable or ~autostart) asked
        cfg = self.core.control
        self.base_frame = load_config(MountConfig).base_frame.lstrip("/")
        self.outputs = DriveOutputs(load_config(PublishConfig).synchronous_publish, self.base_frame)
        self.last_slip = NOT_OBSERVABLE
        # With ~lockstep, each tick waits for its inputs of that instant and says what it commanded, stamped
        # (dynamic_drive.lockstep): the simulator steps on when it has it.
        self.timing = timing_for(load_config(LockstepConfig))
        self.drawing = LineDrawing()
        rospy.Subscriber("yaw_initial", Float64, self._on_yaw_initial, queue_size=1)
        rospy.Subscriber("euler_angles", EulerAngles, self._on_euler, queue_size=1, tcp_nodelay=True)
        rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=1, tcp_nodelay=True)
        rospy.Subscriber("e_stop", Bool, self._on_e_stop, queue_size=1)
        self.frames = StaticFrames()
        self.fixes: Union[ImmediateFixes, LockstepFixes] = ImmediateFixes()   # none without GNSS
        if cfg.pose_source == "gnss":
            self.fixes = self.timing.fixes(self.lock)
            rospy.Subscriber("fix", NavSatFix, self._on_fix, queue_size=100, tcp_nodelay=True)
            rospy.Subscriber("/tf_static", TFMessage, self._on_tf_static, queue_size=10)
        self.reconfigure = ReconfigureServer(Control2Config, self._on_reconfigure)
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID("control2")
        self.updater.add("drive", self._diagnose)
        rospy.Service("~enable", SetBool, self._on_enable)
        self.action = actionlib.ActionServer("~drive", DriveStraightAction, self._on_goal, self._on_cancel,
                                             auto_start=False)
        self.action.start()
        rospy.on_shutdown(self._on_shutdown)
        # reset=True: when /clock jumps back (bag loop, sim reset) the timers restart instead of dying.
        self.timer = self.timing.start_ticks(cfg.rate, self._on_tick)
        self.diag_timer = rospy.Timer(rospy.Duration(1.0), lambda _event: self.updater.force_update(), reset=True)
        rospy.loginfo("control2: mode %s, speed %.3f m/s, rate %.0f Hz, %s", cfg.mode, cfg.speed, cfg.rate,
                      "driving from the start (autostart), distance {}".format(cfg.distance or "unlimited")
                      if cfg.autostart else "idle until ~drive or ~enable")

    # -- inputs ------------------------------------------------------------------------------------------
    def _on_yaw_initial(self, msg: Float64) -> None:
        with self.lock:
            self.core.set_yaw_initial(msg.data)

    def _on_euler(self, msg: EulerAngles) -> None:
        now = self.timing.arrival(msg.header.stamp)
        with self.lock:
            self.core.on_euler(msg.roll, msg.pitch, msg.yaw, now, msg.yaw_measured)
        self.timing.heard(EULER_ANGLES, now)

    def _on_odom(self, msg: Odometry) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        now = self.timing.arrival(msg.header.stamp)
        yaw = yaw_from_quaternion(q.x, q.y, q.z, q.w) if (q.x, q.y, q.z, q.w) != (0.0, 0.0, 0.0, 0.0) else None
        with self.lock:
            self.core.on_odom(p.x, p.y, now, yaw)
        self.drawing.on_odom(msg.header.frame_id, p.x, p.y, p.z)
        self.timing.heard(ODOM, now)

    def _on_tf_static(self, msg: TFMessage) -> None:
        with self.lock:
            for mount in static_mounts(msg):
                self.frames.add(mount.parent, mount.child, mount.rotation, mount.translation)

    def _on_fix(self, msg: NavSatFix) -> None:
        # A fix arrives now; in lockstep it is taken at the tick whose count includes it (its arrival: that tick).
        covariance = msg.position_covariance
        fix = FixInput(msg.header.stamp.to_sec(), rospy.get_time(), msg.header.frame_id, msg.status.status,
                       msg.latitude, msg.longitude, msg.altitude, covariance[0], covariance[4],
                       msg.position_covariance_type)
        with self.lock:
            refused = [self._take_fix(taken) for taken in self.fixes.received(fix)]
        for reason in refused:
            self._warn_refused(reason)

    def _take_fix(self, fix: FixInput) -> str:
        """Hand a fix to the core with its antenna's mount (under the lock); why it was refused."""
        return self.core.on_fix(fix, self.frames.position(self.base_frame, fix.frame))

    @staticmethod
    def _warn_refused(reason: str) -> None:
        if reason:
            rospy.logwarn_throttle(WARN_PERIOD, "control2: GNSS fix refused (%s)%s", reason,
                                   "; publish navsat_link's mount on /tf_static or set ~base_frame"
                                   if reason == "no_transform" else "")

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
            config[name] = applied.value(name)
        return config

    # -- asked to drive ------------------------------------------------------------------------------------
    def _on_goal(self, goal_handle: actionlib.ServerGoalHandle) -> None:
        goal = goal_handle.get_goal()
        request = DriveRequest(goal.distance, goal.speed, goal.line, goal.heading, (goal.a.x, goal.a.y),
                               (goal.b.x, goal.b.y))
        with self.lock:
            reason = self.core.start(request, self.timing.request_time())
            if reason:
                goal_handle.set_rejected(DriveStraightResult(stop_reason=reason), reason)
                rospy.logwarn("control2: goal rejected: %s", reason)
                return
            previous = self._take_over(goal_handle)
        self._preempt(previous, "preempted by a new goal")
        goal_handle.set_accepted()
        if goal.line == PIVOT:
            rospy.loginfo("control2: turning in place to %.3f rad (goal)", goal.heading)
        else:
            rospy.loginfo("control2: driving %.2f m (goal)", goal.distance)

    def _on_cancel(self, goal_handle: actionlib.ServerGoalHandle) -> None:
        with self.lock:
            if self.goal is None or goal_handle.get_goal_id().id != self.goal.get_goal_id().id:
                return
            self.core.stop(CANCELLED, self.timing.request_time())

    def _on_enable(self, request: SetBoolRequest) -> SetBoolResponse:
        with self.lock:
            cfg = self.core.control
            if request.data:
                reason = self.core.start(DriveRequest(cfg.distance or math.inf), self.timing.request_time(),
                                         unlimited=True)
                if reason:
                    return SetBoolResponse(success=False, message=reason)
                previous = self._take_over(None)
            else:
                previous = None
                self.core.stop(DISABLED, self.timing.request_time())
        self._preempt(previous, "preempted by ~enable")
        return SetBoolResponse(success=True, message="driving" if request.data else "stopped")

    def _take_over(self, goal_handle: Optional[actionlib.ServerGoalHandle]) -> Optional[actionlib.ServerGoalHandle]:
        """A new drive has replaced the running one (under the lock): its goal, if any, is returned to be
        preempted, and the replaced drive's end is not reported as the new one's."""
        previous, self.goal = self.goal, goal_handle
        self.core.take_end()
        return previous

    @staticmethod
    def _preempt(goal_handle: Optional[actionlib.ServerGoalHandle], why: str) -> None:
        if goal_handle is not None:
            goal_handle.set_canceled(DriveStraightResult(stop_reason=PREEMPTED), why)

    # -- each tick -----------------------------------------------------------------------------------------
    def _on_tick(self) -> None:
        now = rospy.get_time()
        self.timing.wait(now, (EULER_ANGLES, ODOM))
        with self.lock:
            refused = [self._take_fix(fix) for fix in self.fixes.due(now)]
            out = self.core.step(now)
            slip = self.last_slip = out.slip
            rejected = self.core.inputs.rejected
            end = self.core.take_end()
            goal, self.goal = self.goal, (None if end is not None else self.goal)
            line = self.core.line()
        if not self.last_word.send(lambda: self._publish_tick(out, slip, now)):
            return
        self.drawing.draw(line)
        if goal is not None:
            if end is None:
                goal.publish_feedback(DriveStraightFeedback(distance=out.distance, lateral_offset=out.lateral_offset,
                                                            yaw_error=out.yaw_error, phase=out.phase))
            else:
                result = DriveStraightResult(distance=end.distance, lateral_offset=end.lateral_offset,
                                             stop_reason=end.stop_reason)
                if end.succeeded:
                    goal.set_succeeded(result)
                elif end.stop_reason == CANCELLED:
                    goal.set_canceled(result)
                else:
                    goal.set_aborted(result, end.stop_reason)
        if out.stop_reason and out.stop_reason != self.last_stop_reason:
            rospy.loginfo("control2: zero Twist (%s)", out.stop_reason)
        elif out.stop_reason and out.publish and self.stop_warning.due(now):
            rospy.logwarn("control2: zero Twist (%s)", out.stop_reason)
        self.last_stop_reason = out.stop_reason
        if rejected > self.rejected_warned and self.rejected_warning.due(now):
            rospy.logwarn("control2: ignored %d inputs with NaN/inf", rejected)
            self.rejected_warned = rejected
        for reason in refused:
            self._warn_refused(reason)

    def _publish_tick(self, out: ControlOutput, slip: SlipEstimate, now: float) -> None:
        if out.publish:
            self.outputs.publish(out, slip)
        self.timing.said(out.linear if out.publish else 0.0, out.angular if out.publish else 0.0, now)

    def _diagnose(self, stat: diagnostic_updater.DiagnosticStatusWrapper) -> diagnostic_updater.DiagnosticStatusWrapper:
        now = rospy.get_time()
        with self.lock:
            goal = "" if self.goal is None else self.goal.get_goal_id().id
            status = diagnose(self.core, now, self.last_stop_reason, goal, self.last_slip)
        stat.summary(status.level, status.message)
        for key, value in status.values:
            stat.add(key, value)
        return stat

    def _on_shutdown(self) -> None:
        self.timer.shutdown()
        with self.lock:
            moving = self.core.state != IDLE or self.core.control.autostart
        # The last word to the motors is "stop"; an idle node says nothing (and no tick after it either).
        self.last_word.say(lambda: self.outputs.cmd.publish(Twist()) if moving else None)


def main() -> None:
    """Entry point of ``rosrun dynamic_drive control2``."""
    rospy.init_node("control2")
    Control2Node()
    rospy.spin()
