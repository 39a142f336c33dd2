"""``pybullet_sim`` node: the Gazebo + Husky stand-in. Owns ``/clock``; launch everything with use_sim_time.

Publishes (relative names, as the real Husky's): ``imu/data`` (sensor_msgs/Imu), ``odometry/ground_truth``
(for evaluation only: no robot has it), ``husky_velocity_controller/odom`` (wheel odometry) and
``odometry/filtered`` (the Husky's EKF, :mod:`~dynamic_drive.simulation.fused_odometry`) (nav_msgs/Odometry),
``navsat/fix`` (sensor_msgs/NavSatFix, ``~gnss``'s receiver at the antenna: :mod:`~dynamic_drive.simulation.gnss`),
``/tf`` (world -> odom, so that world -> base_link is the true pose, and odom -> base_link from
odometry/filtered), ``/tf_static`` (base_link -> imu_link and navsat_link, latched), ``/clock``; for rviz, ``~terrain``
(visualization_msgs/Marker, latched, frame world: the ground the robot collides with, built when first
subscribed);
``~start_pose`` (geometry_msgs/PoseStamped, latched).
Subscribes ``cmd_vel`` (geometry_msgs/Twist) and, with ``~end_on_stop``, ``drive_state``
(dynamic_drive/ControllerState: the driving node's ``~state``, to end the run when its drive ends). All physics
is in :mod:`dynamic_drive.simulation.world`.
If the robot drives off the edge of a heightfield world, the node logs an error and exits with status 1.

The stepping loop below is the clock source of the whole graph (nothing can wait on /clock here); with
``~real_time_factor`` > 0 it sleeps on the wall clock to pace itself, with 0 it runs flat out.
"""
import math
import struct
import sys
import threading
import time
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Tuple

import rospy
from geometry_msgs.msg import Point, PointStamped, PoseStamped, TransformStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker

from dynamic_drive.control.states import STOP_REASONS, STOPPED
from dynamic_drive.frames import odom_tree
from dynamic_drive.geodesy import LocalEnu
from dynamic_drive.geometry import quat_conjugate, rotate, yaw_from_quaternion
from dynamic_drive.lockstep import COMMAND_TOPIC, FIX_COUNT_TOPIC, LockstepConfig, StampedCommands, TickCounter
from dynamic_drive.markers import terrain_triangles
from dynamic_drive.msg import ControllerState
from dynamic_drive.nodes.common import WARN_PERIOD, fail_startup, load_config, make_publisher
from dynamic_drive.params import param
from dynamic_drive.simulation.fused_odometry import FusedOdometry
from dynamic_drive.simulation.gnss import GNSS_CHOICES, RECEIVERS, WORLD_DATUM, Fix, GnssReceiver
from dynamic_drive.simulation.ode_api import OdeUnavailableError
from dynamic_drive.simulation.pacing import DriveStates, InputPacer, PacingConfig, RunEnd
from dynamic_drive.simulation.schedule import CLOCK, FIX, IMU, ODOM, TICK, StepSchedule, clock_ns
from dynamic_drive.simulation.terrain import available_worlds
from dynamic_drive.simulation.trajectory_file import write_trajectory
from dynamic_drive.simulation.world import SimConfig, Simulation


@dataclass(frozen=True)
class SimOutputConfig:
    """What the pybullet_sim node publishes: rates (per sim second) and frames."""

    imu_rate: float = param(50.0, "imu/data rate, Hz", 0.0, 2000.0, min_exclusive=True)
    odom_rate: float = param(50.0, "odometry and tf rate, Hz", 0.0, 2000.0, min_exclusive=True)
    gnss: str = param("rtk", "navsat/fix's receiver (docs/pose_sources.md): rtk, float or sps (a u-blox F9P's "
                             "solutions), none: no navsat/fix", choices=GNSS_CHOICES)
    odom_frame: str = param("odom", "frame of the odometry and tf parent")
    base_frame: str = param("base_link", "robot frame")
    imu_frame: str = param("imu_link", "frame_id of imu/data")
    trajectory_file: str = param("", "write the start pose and the ground truth (t, x, y, yaw at odom_rate) to "
                                     "this CSV when the run ends (the campaign reads it); empty = none")


CONFIGS = (SimConfig, PacingConfig, LockstepConfig, SimOutputConfig)   # every ~parameter, in table order


# Every topic the simulator publishes at its sensors' rates, and its type (~wait_for_subscribers names these).
TERRAIN_COLOUR = (0.45, 0.55, 0.35, 1.0)   # ~terrain's RGBA: grass


class _OnSubscribe(rospy.SubscribeListener):
    """Calls ``action`` when a subscriber connects (each time; the action decides whether to act)."""

    def __init__(self, action: Callable[[], None]) -> None:
        super().__init__()
        self.action = action

    def peer_subscribe(self, topic_name: str, topic_publish: Callable, peer_publish: Callable) -> None:
        self.action()


PUBLISHED_TOPICS = {"/clock": Clock, "imu/data": Imu, "odometry/ground_truth": Odometry,
                    "husky_velocity_controller/odom": Odometry, "odometry/filtered": Odometry,
                    "navsat/fix": NavSatFix, "/tf": TFMessage}


def _parse_wanted_subscribers(text: str) -> Dict[str, int]:
    """``~wait_for_subscribers`` ("imu/data:2,odometry/ground_truth:1") as {topic: count}; exits if invalid."""
    wanted = {}
    for item in filter(None, (i.strip() for i in text.split(","))):
        topic, _, count = item.rpartition(":")
        if topic not in PUBLISHED_TOPICS or not count.isdigit() or int(count) < 1:
            fail_startup("parameter ~wait_for_subscribers = {!r}: {!r} is not topic:count; allowed: comma-separated "
                         "topic:count, count >= 1, topic one of {}".format(text, item, ", ".join(PUBLISHED_TOPICS)))
        wanted[topic] = int(count)
    return wanted


def _ros_time(seconds: float) -> rospy.Time:
    return rospy.Time.from_sec(seconds)


class SimSensors:
    """What the simulator's robot tells the graph: its sensors at their instants (IMU, odometries, fixes, /tf), its
    mounts on /tf_static, its start pose, the terrain for rviz, and the ground truth kept for ~trajectory_file."""

    def __init__(self, sim: Simulation, outputs: SimOutputConfig, lockstep: bool) -> None:
        self.sim, self.outputs = sim, outputs
        # Synchronous publishers (queue_size=None): rospy's queued publish ends in time.sleep(0), a thread switch
        # per message that took much of the stepping loop's time (docs/simulator.md). Writing
        # directly also keeps the order of /clock and sensor messages, and a subscriber that falls far
        # behind slows the simulation down instead of losing messages.
        self.publishers = {topic: make_publisher(topic, msg_class, None, synchronous=True)
                           for topic, msg_class in PUBLISHED_TOPICS.items()}
        self.imu_pub = self.publishers["imu/data"]
        self.truth_pub = self.publishers["odometry/ground_truth"]
        self.wheel_odom_pub = self.publishers["husky_velocity_controller/odom"]
        self.filtered_pub = self.publishers["odometry/filtered"]
        self.navsat_pub, self.tf_pub = self.publishers["navsat/fix"], self.publishers["/tf"]
        self.start_pub = rospy.Publisher("~start_pose", PoseStamped, queue_size=1, latch=True)
        self.tf_static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        self._publish_mounts()
        self.lock = threading.Lock()
        self.terrain_published = False
        self.terrain_pub = rospy.Publisher("~terrain", Marker, queue_size=1, latch=True,
                                           subscriber_listener=_OnSubscribe(self._publish_terrain))
        self.trajectory: List[Tuple[float, float, float, float]] = []   # ground truth for ~trajectory_file
        self.gnss = (None if outputs.gnss == "none" else
                     GnssReceiver(RECEIVERS[outputs.gnss], LocalEnu(*WORLD_DATUM), seed=sim.config.seed + 2))
        self.fix_rate = self.gnss.receiver.rate if self.gnss is not None else 0.0   # Hz; 0: no fixes
        self.fixes: List[Fix] = []   # measured, not yet arrived (the receiver's latency)
        self.fixes_published = 0
        # Lockstep: at each tick, how many fixes have gone out (x), stamped with the tick, so that control2 takes
        # the same fixes at the same tick in every run (a fix's own topic races the tick's inputs).
        self.fix_count_pub = (rospy.Publisher(FIX_COUNT_TOPIC, PointStamped, queue_size=100, tcp_nodelay=True)
                              if self.gnss is not None and lockstep else None)
        self.fused = FusedOdometry()
        self.imu_heading = (0.0, 0.0)   # the last published IMU message's yaw (rad) and yaw rate (rad/s)
        self._publish_start_pose()

    def publish_fix_count(self, now: float) -> None:
        """Lockstep, at a tick: how many fixes have gone out by ``now`` (none without a receiver)."""
        if self.fix_count_pub is not None:
            count = PointStamped()
            count.header.stamp, count.point.x = _ros_time(now), float(self.fixes_published)
            self.fix_count_pub.publish(count)

    def _publish_mounts(self) -> None:
        """/tf_static (latched): the IMU's mount on the robot, fixed and unrotated (what euler_angles needs to
        turn an imu_link orientation into base_link's), and the GNSS antenna's (its lever arm, for control2)."""
        mounts = []
        robot = self.sim.robot
        for child, xyz in ((self.outputs.imu_frame, robot.imu_xyz), ("navsat_link", robot.antenna_xyz)):
            mount = TransformStamped()
            mount.header.stamp = rospy.Time(0)
            mount.header.frame_id, mount.child_frame_id = self.outputs.base_frame, child
            t = mount.transform.translation
            t.x, t.y, t.z = xyz
            mount.transform.rotation.w = 1.0
            mounts.append(mount)
        self.tf_static_pub.publish(TFMessage(mounts))

    def _publish_terrain(self) -> None:
        """~terrain, once (latched), when rviz first subscribes: a few hundred thousand points take a while."""
        with self.lock:
            if self.terrain_published:
                return
            self.terrain_published = True
        terrain = self.sim.terrain
        triangles = terrain_triangles(terrain.xs, terrain.ys, terrain.heights,
                                      None if terrain.mesh is None else terrain.mesh.triangles)
        marker = Marker()
        marker.header.frame_id = "world"
        marker.ns, marker.id, marker.type, marker.action = "terrain", 0, Marker.TRIANGLE_LIST, Marker.ADD
        marker.pose.orientation.w = 1.0
        marker.scale.x = marker.scale.y = marker.scale.z = 1.0
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = TERRAIN_COLOUR
        marker.points = [Point(float(x), float(y), float(z)) for x, y, z in triangles.reshape(-1, 3)]
        self.terrain_pub.publish(marker)
        rospy.loginfo("pybullet_sim: ~terrain published (%d triangles)", len(triangles))

    def _publish_start_pose(self) -> None:
        pose = PoseStamped()
        pose.header.frame_id = "world"
        (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z), q = self.sim.pose()
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        self.start_pub.publish(pose)
        self.start_pose = (pose.pose.position.x, pose.pose.position.y, yaw_from_quaternion(*q))
        self.start_pose_z = pose.pose.position.z   # m: odom's height in the world

    def publish_imu(self, now: float) -> None:
        msg = self.imu_message(now)
        o = msg.orientation
        self.imu_heading = (yaw_from_quaternion(o.x, o.y, o.z, o.w), msg.angular_velocity.z)
        self.imu_pub.publish(msg)

    def imu_message(self, now: float) -> Imu:
        reading = self.sim.imu()
        msg = Imu()
        msg.header.stamp, msg.header.frame_id = _ros_time(now), self.outputs.imu_frame
        o = msg.orientation
        o.x, o.y, o.z, o.w = reading.orientation
        msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = reading.angular_velocity
        a = msg.linear_acceleration
        a.x, a.y, a.z = reading.linear_acceleration
        msg.orientation_covariance = reading.orientation_covariance
        msg.angular_velocity_covariance = reading.angular_velocity_covariance
        msg.linear_acceleration_covariance = reading.linear_acceleration_covariance
        return msg

    def _odometry(self, now: float, child: str) -> Odometry:
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id, msg.child_frame_id = _ros_time(now), self.outputs.odom_frame, child
        return msg

    def publish_odometry(self, now: float) -> None:
        sim = self.sim
        base = self.outputs.base_frame
        truth = self._odometry(now, base)
        truth.header.frame_id = "world"
        (x, y, z), q = sim.pose()
        if self.outputs.trajectory_file and (not self.trajectory or now > self.trajectory[-1][0]):
            self.trajectory.append((now, x, y, yaw_from_quaternion(*q)))
        pose = truth.pose.pose
        pose.position.x, pose.position.y, pose.position.z = x, y, z
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = q
        (vx, vy, vz), (wx, wy, wz) = sim.velocity()
        # Odometry twist is in child_frame_id: rotate the world velocity into base_link.
        inverse = quat_conjugate(q)
        t = truth.twist.twist
        t.linear.x, t.linear.y, t.linear.z = rotate(inverse, (vx, vy, vz))
        t.angular.x, t.angular.y, t.angular.z = rotate(inverse, (wx, wy, wz))
        self.truth_pub.publish(truth)
        if not (self.wheel_odom_pub.get_num_connections() or self.tf_pub.get_num_connections()
                or self.filtered_pub.get_num_connections()):
            return   # nobody listens (the campaign's graph without them): building the messages costs the loop

        odom = sim.odometry
        wheel = self._odometry(now, base)
        wp = wheel.pose.pose
        wp.position.x, wp.position.y = odom.x, odom.y
        wp.orientation.z, wp.orientation.w = math.sin(odom.yaw / 2.0), math.cos(odom.yaw / 2.0)
        wheel.twist.twist.linear.x, wheel.twist.twist.angular.z = odom.linear, odom.angular
        wheel.pose.covariance[0] = wheel.pose.covariance[7] = 1e-3
        wheel.pose.covariance[35] = 1e-2
        self.wheel_odom_pub.publish(wheel)

        fused = self.fused.update(now, (odom.x, odom.y, odom.yaw), self.imu_heading[0], odom.linear,
                                  self.imu_heading[1])
        filtered = self._odometry(now, base)
        fp = filtered.pose.pose
        fp.position.x, fp.position.y = fused.x, fused.y
        fp.orientation.z, fp.orientation.w = math.sin(fused.yaw / 2.0), math.cos(fused.yaw / 2.0)
        filtered.twist.twist.linear.x, filtered.twist.twist.angular.z = fused.linear, fused.angular
        filtered.pose.covariance[0], filtered.pose.covariance[7], filtered.pose.covariance[35] = fused.variances
        self.filtered_pub.publish(filtered)

        # odom -> base_link at odometry/filtered's x, y, yaw (robot_localization publishes it on a Husky), with the
        # true height, roll and pitch; world -> odom: the localisation the robot does not have, from ground truth
        # (REP-105), odom level at the start's height (frames.odom_tree).
        localisation, transform = TransformStamped(), TransformStamped()
        localisation.header.stamp, localisation.header.frame_id = filtered.header.stamp, "world"
        localisation.child_frame_id = self.outputs.odom_frame
        transform.header, transform.child_frame_id = filtered.header, base
        for message, (xyz, rotation) in zip((localisation, transform),
                                            odom_tree((x, y, z), q, fused.x, fused.y, fused.yaw, self.start_pose_z)):
            t, r = message.transform.translation, message.transform.rotation
            t.x, t.y, t.z = xyz
            r.x, r.y, r.z, r.w = rotation
        self.tf_pub.publish(TFMessage([localisation, transform]))

    def measure_fix(self, now: float) -> None:
        """The receiver's fix of this instant, from the antenna's true position (it moves with roll and pitch),
        kept until its latency has passed."""
        (x, y, z), q = self.sim.pose()
        arm = rotate(q, self.sim.robot.antenna_xyz)
        assert self.gnss is not None
        self.fixes.append(self.gnss.measure(now, x + arm[0], y + arm[1], z + arm[2]))

    def publish_fixes(self, now: float) -> None:
        """navsat/fix: each fix whose latency has passed, stamped with the instant it measured, as a receiver's
        driver stamps it."""
        while self.fixes and self.fixes[0].arrival <= now + TickCounter.SLACK:
            fix = self.fixes.pop(0)
            msg = NavSatFix()
            msg.header.stamp, msg.header.frame_id = _ros_time(fix.stamp), "navsat_link"
            msg.status.status, msg.status.service = fix.status, NavSatStatus.SERVICE_GPS
            msg.latitude, msg.longitude, msg.altitude = fix.latitude, fix.longitude, fix.altitude
            east, north, up = fix.variances
            msg.position_covariance = [east, 0.0, 0.0, 0.0, north, 0.0, 0.0, 0.0, up]
            msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
            self.navsat_pub.publish(msg)
            self.fixes_published += 1


class PybulletSimNode:
    """Steps the Simulation and publishes its sensors on sim time."""

    def __init__(self) -> None:
        config = load_config(SimConfig)
        pacing = load_config(PacingConfig)
        self.outputs = load_config(SimOutputConfig)
        self.lockstep = load_config(LockstepConfig)
        if config.world not in available_worlds():
            fail_startup("parameter ~world = {!r}: unknown world; allowed: one of {}".format(
                config.world, ", ".join(available_worlds())))
        self.pacing = pacing
        if pacing.max_lag > 0.0 and 1.0 / pacing.clock_rate >= pacing.max_lag:
            # The nodes only act on /clock: they would always look max_lag behind, and every step would wait.
            fail_startup("parameter ~max_lag = {} with ~clock_rate = {} Hz: the /clock period must be shorter than "
                         "~max_lag; allowed: clock_rate > 1 / max_lag, or max_lag = 0".format(pacing.max_lag,
                                                                                          pacing.clock_rate))
        self.wanted_subscribers = _parse_wanted_subscribers(pacing.wait_for_subscribers)
        try:
            self.sim = Simulation(config)
            start = self.sim.location
            self.run_end = RunEnd(pacing, (start.x, start.y, start.yaw), DriveStates(STOPPED, STOP_REASONS))
        except (ValueError, OdeUnavailableError) as error:   # e.g. an unknown location, no libode for ODE, ~end_on_stop
            fail_startup(str(error))
        self.lock = threading.Lock()
        self.pending_cmd: Optional[Tuple[float, float]] = None
        # Callbacks note what they heard under input_arrived; the stepping loop waits on it (see pacing).
        self.input_arrived = threading.Condition(self.lock)
        self.pacer = InputPacer(pacing.max_lag)
        self.rejected_cmds = 0
        self.stopping = False
        self.left_terrain = False
        self.header_checked: Dict[str, bool] = {}
        self.sensors = SimSensors(self.sim, self.outputs, self.lockstep.lockstep)
        self.clock_pub = self.sensors.publishers["/clock"]
        self.stamped_cmds = StampedCommands()   # lockstep: the commands heard, by their tick
        self.lockstep_misses = 0
        self.stamped_sub = None
        if self.lockstep.lockstep:
            self.stamped_sub = rospy.Subscriber(COMMAND_TOPIC, TwistStamped, self._on_stamped_cmd, queue_size=100,
                                                tcp_nodelay=True)
        else:
            rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=1, tcp_nodelay=True)
        if self.run_end.stop_reasons:
            rospy.Subscriber("drive_state", ControllerState, self._on_drive_state, queue_size=10)
        self.sync_topics = [t.strip() for t in pacing.sync_topics.split(",") if t.strip()]
        for topic in self.sync_topics:
            # AnyMsg: the stamp is read straight from the serialized header, whatever the message type.
            rospy.Subscriber(topic, rospy.AnyMsg, self._on_sync_message, callback_args=topic, queue_size=1,
                             tcp_nodelay=True)
        rospy.on_shutdown(self._on_shutdown)
        loc = self.sim.location
        rospy.loginfo("pybullet_sim: %s on %s at %s (%.2f, %.2f, yaw %.4f), real_time_factor %g", config.robot,
                      config.world, loc.name, loc.x, loc.y, loc.yaw, pacing.real_time_factor)

    def _hold_until_connected(self) -> None:
        """Keep sim time at 0 until the graph is connected (``~wait_for_subscribers``, ``~sync_topics``).

        Flat out, the stepping loop starves the threads that accept subscriber connections: without the
        hold, euler_angles and rosbag record connected seconds of sim time late, while the robot crept on the
        slope with the brakes on and yaw_initial was taken from a pose that was no longer the start pose.
        Meanwhile the t = 0 IMU reading and ground truth are republished (the same messages: the noise
        sequence does not depend on how long the hold lasts), so the nodes start from the start pose.
        """
        timeout = self.pacing.start_timeout
        if timeout <= 0.0 or not (self.wanted_subscribers or self.sync_topics or self.stamped_sub):
            return
        imu = self.sensors.imu_message(0.0)
        deadline = time.monotonic() + timeout
        while not self.stopping and not rospy.core.is_shutdown():
            with self.lock:
                missing = ["{} (not heard)".format(t) for t in self.pacer.unheard(self.sync_topics)]
            for topic, count in self.wanted_subscribers.items():
                connected = self.sensors.publishers[topic].get_num_connections()
                if connected < count:
                    missing.append("{} ({}/{} subscribers)".format(topic, connected, count))
            if self.stamped_sub is not None:
                with self.lock:
                    hello = self.stamped_cmds.any_heard()
                if not hello:
                    missing.append("cmd_vel_stamped (the driving node's first word: lockstep)")
            # Published after the check as well: a subscriber that has just connected gets the t = 0 messages.
            self.clock_pub.publish(Clock(clock=_ros_time(0.0)))
            self.sensors.publishers["imu/data"].publish(imu)
            self.sensors.publish_odometry(0.0)
            if not missing:
                return
            if time.monotonic() > deadline:
                rospy.logwarn("pybullet_sim: starting after %.1f s without %s", timeout, ", ".join(missing))
                return
            time.sleep(0.05)

    def _on_cmd_vel(self, msg: Twist) -> None:
        with self.input_arrived:
            self.pending_cmd = (msg.linear.x, msg.angular.z)
            self.pacer.heard("cmd_vel", self.sim.time)
            self.input_arrived.notify()

    def _on_stamped_cmd(self, msg: TwistStamped) -> None:
        with self.input_arrived:
            self.stamped_cmds.heard(msg.header.stamp.to_nsec(), (msg.twist.linear.x, msg.twist.angular.z))
            self.input_arrived.notify()

    def _lockstep_tick(self, now: float, published_imu: bool) -> None:
        """At a control tick (lockstep): the IMU's euler_angles back first, then /clock, then the tick's
        command before the next step (dynamic_drive.lockstep)."""
        deadline = time.monotonic() + self.lockstep.lockstep_timeout
        with self.input_arrived:
            while published_imu and self.sync_topics and not self.stopping:
                behind = [t for t in self.sync_topics if (self.pacer.latest(t) or -1.0) < now - TickCounter.SLACK]
                remaining = deadline - time.monotonic()
                if not behind or remaining <= 0.0:
                    break
                self.input_arrived.wait(remaining)
        self.sensors.publish_fix_count(now)
        self.clock_pub.publish(Clock(clock=_ros_time(now)))
        tick_ns = _ros_time(now).to_nsec()
        with self.input_arrived:
            while True:
                command = self.stamped_cmds.take(tick_ns)
                remaining = deadline - time.monotonic()
                if command is not None or remaining <= 0.0 or self.stopping or rospy.core.is_shutdown():
                    break
                self.input_arrived.wait(min(remaining, 0.5))
        if command is None:
            self.lockstep_misses += 1
            rospy.logwarn_throttle(WARN_PERIOD, "pybullet_sim: lockstep: no command stamped %.3f s after %.1f s "
                                   "wall (%d times); going on without", now, self.lockstep.lockstep_timeout,
                                   self.lockstep_misses)
        elif not self.sim.set_cmd_vel(*command):
            self.rejected_cmds += 1

    def _on_drive_state(self, msg: ControllerState) -> None:
        self.run_end.drive_state(msg.header.stamp.to_sec(), msg.phase, msg.stop_reason)

    def _on_sync_message(self, msg: rospy.AnyMsg, topic: str) -> None:
        # A std_msgs/Header first: uint32 seq, then the stamp as uint32 secs, uint32 nsecs (little endian).
        if not self._has_header(msg, topic) or len(msg._buff) < 12:
            return
        secs, nsecs = struct.unpack_from("<II", msg._buff, 4)
        with self.input_arrived:
            self.pacer.heard(topic, secs + nsecs * 1e-9)
            self.input_arrived.notify()

    def _has_header(self, msg: rospy.AnyMsg, topic: str) -> bool:
        """Whether ``topic``'s type starts with a Header (checked once per topic; logged if not)."""
        known = self.header_checked.get(topic)
        if known is None:
            import roslib.message
            type_name = getattr(msg, "_connection_header", {}).get("type", "")
            cls = roslib.message.get_message_class(type_name) if type_name else None
            known = bool(cls is not None and getattr(cls, "_has_header", False))
            self.header_checked[topic] = known
            if not known:
                rospy.logerr("pybullet_sim: ~sync_topics: %s (%s) has no header stamp; not followed", topic,
                             type_name or "unknown type")
        return known

    def _wait_for_inputs(self) -> None:
        """Block (wall clock, at most ~max_wait) while an input lags more than ~max_lag behind sim time."""
        now = self.sim.time
        deadline = None
        with self.input_arrived:
            while True:
                behind = self.pacer.lagging(now)
                if not behind:
                    return
                if deadline is None:
                    deadline = time.monotonic() + self.pacing.max_wait
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    self.pacer.give_up(behind)
                    rospy.loginfo("pybullet_sim: no %s for %.1f s wall at t = %.2f; not waiting for it until it "
                                  "publishes again", " or ".join(behind), self.pacing.max_wait, now)
                    return
                self.input_arrived.wait(remaining)

    def _on_shutdown(self) -> None:
        self.stopping = True

    def run(self) -> None:
        """Step until shutdown (or ~duration), publishing at each sensor's rate on the sim clock."""
        pacing, out, sim = self.pacing, self.outputs, self.sim
        lockstep = self.lockstep.lockstep
        schedule = StepSchedule({CLOCK: pacing.clock_rate, IMU: out.imu_rate, ODOM: out.odom_rate,
                                 FIX: self.sensors.fix_rate,
                                 TICK: pacing.lockstep_rate if lockstep else 0.0})
        rtf = pacing.real_time_factor
        self.clock_pub.publish(Clock(clock=_ros_time(0.0)))
        self._hold_until_connected()
        wall_start = time.monotonic()
        while not self.stopping and not rospy.core.is_shutdown():
            if not lockstep:
                self._wait_for_inputs()   # flat out, do not outrun the nodes in the loop (see simulation.pacing)
            cmd = None
            if self.pending_cmd is not None:   # peeked without the lock: most steps have no new command
                with self.lock:
                    cmd, self.pending_cmd = self.pending_cmd, None
            if cmd is not None and not sim.set_cmd_vel(*cmd):
                self.rejected_cmds += 1
                rospy.logwarn_throttle(WARN_PERIOD, "pybullet_sim: ignored %d cmd_vel with NaN/inf", self.rejected_cmds)
            sim.step()
            now = sim.time
            due = schedule.due(clock_ns(now))
            # In lockstep the sensors of an instant go out before its /clock (the node ticking on that clock
            # must find them); free running, /clock first, so that a message is never stamped ahead of it.
            if CLOCK in due and not lockstep:
                self.clock_pub.publish(Clock(clock=_ros_time(now)))
            if IMU in due:
                self.sensors.publish_imu(now)
            if ODOM in due:
                self.sensors.publish_odometry(now)
            if FIX in due:
                self.sensors.measure_fix(now)
            if self.sensors.fixes:
                self.sensors.publish_fixes(now)
            if TICK in due:
                self._lockstep_tick(now, IMU in due)
            elif CLOCK in due and lockstep:
                self.clock_pub.publish(Clock(clock=_ros_time(now)))
            position = None
            if sim.steps % 24 == 0:   # the position is a physics-engine query: looked at every 24 steps
                here = sim.position()
                x, y, _ = here
                if not sim.on_terrain(here):
                    rospy.logerr("pybullet_sim: the robot left the %s map at (%.1f, %.1f), t = %.1f s; stopping "
                                 "(the world's map ends there)", sim.config.world, x, y, now)
                    self.left_terrain = True
                    break
                position = (x, y)
            ending = self.run_end.update(now, position)
            if ending:
                rospy.loginfo("pybullet_sim: %s", ending)
            if self.run_end.over(now):
                break
            if rtf > 0.0:
                lag = wall_start + now / rtf - time.monotonic()
                if lag > 0.0:
                    time.sleep(lag)
        wall = time.monotonic() - wall_start
        if self.outputs.trajectory_file:
            write_trajectory(self.outputs.trajectory_file, self.sensors.start_pose, self.sensors.trajectory)
        rospy.loginfo("pybullet_sim: simulated %.2f s in %.2f s wall (real-time factor %.2f)%s", sim.time, wall,
                      sim.time / wall if wall > 0 else float("inf"),
                      ", lockstep, {} ticks without their command".format(self.lockstep_misses) if lockstep else "")
        sim.close()


def main() -> None:
    """Entry point of ``rosrun dynamic_drive pybullet_sim``."""
    # The simulator is the clock: with /use_sim_time set, rospy would also subscribe this node to its own
    # /clock (a GIL-contending callback per message, taken from the stepping loop). Its stamps come from
    # Simulation.time, and its logs and pacing use wall time, so it opts out, as Gazebo's server does.
    import rospy.impl.simtime
    rospy.impl.simtime._is_use_simtime = lambda: False
    rospy.init_node("pybullet_sim")
    node = PybulletSimNode()
    node.run()
    if node.left_terrain:
        sys.exit(1)   # the run did not end as asked: roslaunch reports the exit code
