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
Subscribes ``cmd_vel`` (geometry_msgs/Twist; in lockstep ``cmd_vel_stamped``) and, with ``~end_on_stop``,
``drive_state`` (dynamic_drive/ControllerState: the driving node's ``~state``, to end the run when its drive
ends). All physics is in :mod:`dynamic_drive.simulation.world`; each output and input is a class of
:mod:`dynamic_drive.nodes.sim`, and this module keeps the parameter checks and the stepping loop.
If the robot drives off the edge of a heightfield world, the node logs an error and exits with status 1;
``~trajectory_file`` says how every run ended.

The stepping loop below is the clock source of the whole graph (nothing can wait on /clock here); with
``~real_time_factor`` > 0 it sleeps on the wall clock to pace itself, with 0 it runs flat out.
"""
import sys
import threading
import time
from dataclasses import dataclass
from typing import Dict, Optional, Union

import rospy
from rosgraph_msgs.msg import Clock

from dynamic_drive.control.states import STOP_REASONS, STOPPED
from dynamic_drive.lockstep import LockstepConfig
from dynamic_drive.msg import ControllerState
from dynamic_drive.nodes.common import fail_startup, load_config
from dynamic_drive.nodes.sim.gnss_output import GnssOutput
from dynamic_drive.nodes.sim.imu_output import ImuOutput
from dynamic_drive.nodes.sim.odometry_outputs import OdometryOutputs
from dynamic_drive.nodes.sim.static_outputs import StaticOutputs
from dynamic_drive.nodes.sim.stepping import FreeRunning, Lockstep
from dynamic_drive.nodes.sim.sync_inputs import SyncInputs
from dynamic_drive.nodes.sim.topics import PUBLISHED_TOPICS, ros_time, sensor_publishers
from dynamic_drive.nodes.sim.trajectory_log import TrajectoryLog
from dynamic_drive.params import param
from dynamic_drive.simulation.gnss import GNSS_CHOICES
from dynamic_drive.simulation.ode_api import OdeUnavailableError
from dynamic_drive.simulation.pacing import DriveStates, InputPacer, PacingConfig, RunEnd
from dynamic_drive.simulation.schedule import CLOCK, FIX, IMU, ODOMETRY, TICK, StepSchedule, clock_ns
from dynamic_drive.simulation.terrain import available_worlds
from dynamic_drive.simulation.trajectory_file import LEFT_TERRAIN, SHUT_DOWN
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
    trajectory_file: str = param("", "write the start pose, the ground truth (t, x, y, yaw at odom_rate) and how "
                                     "the run ended to this CSV when the run ends (the campaign reads it); "
                                     "empty = none")


CONFIGS = (SimConfig, PacingConfig, LockstepConfig, SimOutputConfig)   # every ~parameter, in table order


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


class PybulletSimNode:
    """Checks its parameters, wires the outputs and inputs (nodes.sim), and steps the Simulation on sim time."""

    def __init__(self) -> None:
        config = load_config(SimConfig)
        pacing = load_config(PacingConfig)
        self.outputs = load_config(SimOutputConfig)
        lockstep = load_config(LockstepConfig)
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
        out = self.outputs
        self.publishers = sensor_publishers()
        self.clock_pub = self.publishers["/clock"]
        self.static = StaticOutputs(self.sim, out.base_frame, out.imu_frame)
        self.trajectory = TrajectoryLog(out.trajectory_file, self.static.start_pose) if out.trajectory_file else None
        self.imu = ImuOutput(self.sim, self.publishers["imu/data"], out.imu_frame)
        self.odometry = OdometryOutputs(self.sim, self.publishers, self.imu, out.odom_frame, out.base_frame,
                                        self.static.start_pose_z, self.trajectory)
        self.gnss = (None if out.gnss == "none" else
                     GnssOutput(self.sim, self.publishers["navsat/fix"], out.gnss, lockstep.lockstep))
        # Callbacks note what they heard under `arrived`; the stepping loop waits on it (see simulation.pacing).
        arrived = threading.Condition(threading.Lock())
        pacer = InputPacer(pacing.max_lag)
        sync = SyncInputs([t.strip() for t in pacing.sync_topics.split(",") if t.strip()], arrived, pacer)
        self.stepping: Union[FreeRunning, Lockstep] = (
            Lockstep(self.sim, self.clock_pub, sync, arrived, pacing, lockstep, self.gnss) if lockstep.lockstep
            else FreeRunning(self.sim, self.clock_pub, sync, arrived, pacer, pacing))
        self.ending: Optional[str] = None   # how the run ended (trajectory_file's endings)
        if self.run_end.stop_reasons:
            rospy.Subscriber("drive_state", ControllerState, self._on_drive_state, queue_size=10)
        rospy.on_shutdown(self._on_shutdown)
        loc = self.sim.location
        rospy.loginfo("pybullet_sim: %s on %s at %s (%.2f, %.2f, yaw %.4f), real_time_factor %g", config.robot,
                      config.world, loc.name, loc.x, loc.y, loc.yaw, pacing.real_time_factor)

    @property
    def left_terrain(self) -> bool:
        """Whether the run ended with the robot off the world's map."""
        return self.ending == LEFT_TERRAIN

    def _hold_until_connected(self) -> None:
        """Keep sim time at 0 until the graph is connected (``~wait_for_subscribers``, ``~sync_topics``, the
        lockstep hello).

        Flat out, the stepping loop starves the threads that accept subscriber connections: without the
        hold, euler_angles and rosbag record connected seconds of sim time late, while the robot crept on the
        slope with the brakes on and yaw_initial was taken from a pose that was no longer the start pose.
        Meanwhile the t = 0 IMU reading and ground truth are republished (the same messages: the noise
        sequence does not depend on how long the hold lasts), so the nodes start from the start pose.
        """
        timeout = self.pacing.start_timeout
        if timeout <= 0.0 or not (self.wanted_subscribers or self.stepping.waits_at_start()):
            return
        imu = self.imu.message(0.0)
        deadline = time.monotonic() + timeout
        while not self.stepping.stopping and not rospy.core.is_shutdown():
            missing = self.stepping.missing()
            for topic, count in self.wanted_subscribers.items():
                connected = self.publishers[topic].get_num_connections()
                if connected < count:
                    missing.append("{} ({}/{} subscribers)".format(topic, connected, count))
            # Published after the check as well: a subscriber that has just connected gets the t = 0 messages.
            self.clock_pub.publish(Clock(clock=ros_time(0.0)))
            self.publishers["imu/data"].publish(imu)
            self.odometry.publish(0.0)
            if not missing:
                return
            if time.monotonic() > deadline:
                rospy.logwarn("pybullet_sim: starting after %.1f s without %s", timeout, ", ".join(missing))
                return
            time.sleep(0.05)

    def _on_drive_state(self, msg: ControllerState) -> None:
        self.run_end.drive_state(msg.header.stamp.to_sec(), msg.phase, msg.stop_reason)

    def _on_shutdown(self) -> None:
        self.stepping.stopping = True

    def run(self) -> None:
        """Step until shutdown (or the run's end), publishing at each sensor's rate on the sim clock."""
        pacing, out, sim, stepping = self.pacing, self.outputs, self.sim, self.stepping
        schedule = StepSchedule({CLOCK: pacing.clock_rate, IMU: out.imu_rate, ODOMETRY: out.odom_rate,
                                 FIX: self.gnss.rate if self.gnss is not None else 0.0, TICK: stepping.tick_rate})
        rtf = pacing.real_time_factor
        self.clock_pub.publish(Clock(clock=ros_time(0.0)))
        self._hold_until_connected()
        wall_start = time.monotonic()
        while not stepping.stopping and not rospy.core.is_shutdown():
            stepping.before_step()
            sim.step()
            now = sim.time
            due = schedule.due(clock_ns(now))
            stepping.before_sensors(now, due)
            if IMU in due:
                self.imu.publish(now)
            if ODOMETRY in due:
                self.odometry.publish(now)
            if self.gnss is not None:
                if FIX in due:
                    self.gnss.measure(now)
                self.gnss.publish_arrived(now)
            stepping.after_sensors(now, due)
            position = None
            if sim.steps % 24 == 0:   # the position is a physics-engine query: looked at every 24 steps
                here = sim.position()
                x, y, _ = here
                if not sim.on_terrain(here):
                    rospy.logerr("pybullet_sim: the robot left the %s map at (%.1f, %.1f), t = %.1f s; stopping "
                                 "(the world's map ends there)", sim.config.world, x, y, now)
                    self.ending = LEFT_TERRAIN
                    break
                position = (x, y)
            ending = self.run_end.update(now, position)
            if ending:
                rospy.loginfo("pybullet_sim: %s", ending)
            if self.run_end.over(now):
                self.ending = self.run_end.ending
                break
            if rtf > 0.0:
                lag = wall_start + now / rtf - time.monotonic()
                if lag > 0.0:
                    time.sleep(lag)
        wall = time.monotonic() - wall_start
        if self.trajectory is not None:
            self.trajectory.write(self.ending or SHUT_DOWN)
        rospy.loginfo("pybullet_sim: simulated %.2f s in %.2f s wall (real-time factor %.2f)%s", sim.time, wall,
                      sim.time / wall if wall > 0 else float("inf"), stepping.summary())
        sim.close()


def main() -> None:
    """Entry point of ``rosrun dynamic_drive pybullet_sim``."""
    # The simulator is the clock: with /use_sim_time set, rospy would also subscribe this node to its own
    # /clock (a GIL-contending callback per message, taken from the stepping loop). Its stamps come from
    # Simulation.time, and its logs and pacing use wall time, so it opts out, as Gazebo's server does.
    import rospy.impl.simtime
    # (test/nodes/test_rospy_internals.py fails if rospy stops asking this function.)
    rospy.impl.simtime._is_use_simtime = lambda: False
    rospy.init_node("pybullet_sim")
    node = PybulletSimNode()
    node.run()
    if node.left_terrain:
        sys.exit(1)   # the run did not end as asked: roslaunch reports the exit code
