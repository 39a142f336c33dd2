"""``euler_angles`` node: IMU quaternion -> roll, pitch, yaw (thesis Annex A, cleaned up).

Subscribes ``imu/data`` (sensor_msgs/Imu) and ``cmd_vel_watch`` (geometry_msgs/Twist: the command the base
actually receives, e.g. twist_mux's output; ``cmd_vel`` unless remapped; with ``~lockstep``, the stamped
commands a lockstep simulator executes, ``cmd_vel_stamped``); publishes ``euler_angles``
(dynamic_drive/EulerAngles, one per valid IMU message, same stamp and frame_id) and ``yaw_initial``
(std_msgs/Float64, latched). Service ``~reset`` (std_srvs/Trigger) re-captures yaw_initial. Health on
/diagnostics. All the logic is in :mod:`dynamic_drive.orientation`.
"""
import threading
from dataclasses import dataclass

import diagnostic_msgs.msg
import diagnostic_updater
import rospy
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64
from std_srvs.srv import Trigger, TriggerResponse
from tf2_msgs.msg import TFMessage

from dynamic_drive.frames import MountConfig
from dynamic_drive.lockstep import LockstepConfig
from dynamic_drive.msg import EulerAngles
from dynamic_drive.nodes.common import (
    WARN_PERIOD,
    PublishConfig,
    Throttle,
    load_config,
    make_publisher,
    static_mounts,
    timing_for,
)
from dynamic_drive.orientation import NO_TRANSFORM, OrientationConfig
from dynamic_drive.params import param
from dynamic_drive.pipeline import DrivePipeline


@dataclass(frozen=True)
class ImuInputConfig:
    """How euler_angles subscribes to the IMU."""

    queue_size: int = param(100, "imu/data subscriber queue; 100 = 0.1 s at 1 kHz", 1, 100000)
    expected_rate: float = param(50.0, "the IMU's rate, Hz: /diagnostics warns outside expected_rate x (1 +- "
                                       "rate_tolerance)", 0.0, 10000.0, min_exclusive=True)
    rate_tolerance: float = param(0.5, "accepted relative deviation of the IMU's rate", 0.0, 1.0, min_exclusive=True)


# every ~parameter of the node, in table order
CONFIGS = (OrientationConfig, MountConfig, ImuInputConfig, PublishConfig, LockstepConfig)


def watched_command_topic() -> str:
    """``cmd_vel_watch`` where it is remapped (to what the base receives), else ``cmd_vel``."""
    remapped = rospy.names.get_resolved_mappings()
    return "cmd_vel_watch" if rospy.names.resolve_name("cmd_vel_watch") in remapped else "cmd_vel"


class EulerAnglesNode:
    """rospy wiring around OrientationFilter."""

    def __init__(self) -> None:
        config = load_config(OrientationConfig)
        imu_input = load_config(ImuInputConfig)
        self.pipeline = DrivePipeline(config, mount=load_config(MountConfig))   # the orientation core alone
        self.core = self.pipeline.orientation
        self.base_frame = self.pipeline.mount.base_frame
        self.frames_lock = threading.Lock()
        self.warned_empty_frame = False
        self.transform_warning, self.drop_warning = Throttle(), Throttle()   # per IMU message: kept cheap
        self.last_yaw = float("nan")
        synchronous = load_config(PublishConfig).synchronous_publish
        self.euler_pub = make_publisher("euler_angles", EulerAngles, 100, synchronous)
        self.yaw_initial_pub = rospy.Publisher("yaw_initial", Float64, queue_size=1, latch=True)
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID("imu")
        low = imu_input.expected_rate * (1.0 - imu_input.rate_tolerance)
        high = imu_input.expected_rate * (1.0 + imu_input.rate_tolerance)
        self.rate_diag = diagnostic_updater.FrequencyStatus(
            diagnostic_updater.FrequencyStatusParam({"min": low, "max": high}, 0.0, 10))
        self.updater.add(self.rate_diag)
        self.updater.add("orientation", self._diagnose)
        rospy.Service("~reset", Trigger, self._on_reset)
        # In lockstep the stand-still hold must see, for the IMU message of each tick, the command of the tick
        # before, whatever order the two connections' threads run in: the commands come stamped, times are the
        # stamps, and each IMU message waits for the previous tick's command (dynamic_drive.lockstep).
        self.timing = timing_for(load_config(LockstepConfig))
        self.timing.watch_commands(watched_command_topic(), self._on_command)
        # Static transforms only (a sensor's mount): /tf's stream is not needed, and not worth its traffic.
        rospy.Subscriber("/tf_static", TFMessage, self._on_tf_static, queue_size=10)
        rospy.Subscriber("imu/data", Imu, self._on_imu, queue_size=imu_input.queue_size, tcp_nodelay=True)
        # reset=True: a rospy.Timer dies when /clock jumps back (bag loop) unless it may restart. force_update:
        # Updater.update() compares with its last publish time and stays silent after the clock jumps back.
        self.diag_timer = rospy.Timer(rospy.Duration(1.0), lambda _event: self.updater.force_update(), reset=True)
        rospy.loginfo("euler_angles: deadband %.3g rad, hold_when_stopped %s", config.deadband,
                      config.hold_when_stopped)

    def _on_reset(self, _request: Trigger) -> TriggerResponse:
        self.core.request_reset()
        rospy.loginfo("euler_angles: yaw_initial will be re-captured from the next valid IMU message")
        return TriggerResponse(success=True, message="yaw_initial re-captured from the next valid IMU message")

    def _on_command(self, linear: float, angular: float, when: float) -> None:
        if not self.core.on_cmd_vel(linear, angular, when):
            rospy.logwarn_throttle(WARN_PERIOD, "euler_angles: ignored cmd_vel with NaN/inf (%d so far)",
                                   self.core.cmd_rejected)

    def _on_tf_static(self, msg: TFMessage) -> None:
        with self.frames_lock:
            for mount in static_mounts(msg):
                self.pipeline.add_mount(mount.parent, mount.child, mount.rotation)

    def _on_imu(self, msg: Imu) -> None:
        q = msg.orientation
        frame = msg.header.frame_id
        if not frame and not self.warned_empty_frame:
            rospy.logwarn("euler_angles: IMU messages without a frame_id: taken to be in %s", self.base_frame)
            self.warned_empty_frame = True
        now = self.timing.after_previous_command(msg.header.stamp)
        with self.frames_lock:
            result = self.pipeline.on_imu_message(frame, q.x, q.y, q.z, q.w, msg.orientation_covariance[0], now)
        if result is None:
            if self.core.last_rejected == NO_TRANSFORM:
                if self.transform_warning.due(now):
                    rospy.logwarn("euler_angles: no static transform %s -> %s on /tf_static: IMU messages dropped (%d "
                                  "so far). Publish the IMU's mount on /tf_static (the robot's robot_state_publisher, "
                                  "or a static transform), or set ~base_frame:=%s if the robot's attitude is the IMU "
                                  "frame's own", self.base_frame, frame, self.core.rejected[NO_TRANSFORM], frame)
            elif self.drop_warning.due(now):
                rospy.logwarn("euler_angles: dropped IMU messages %s", dict(self.core.rejected))
            return
        self.rate_diag.tick()
        if result.yaw_initial_captured:
            self.yaw_initial_pub.publish(Float64(result.yaw_initial))
            rospy.loginfo("euler_angles: yaw_initial = %.6f rad", result.yaw_initial)
        out = EulerAngles()
        out.header.stamp, out.header.frame_id = msg.header.stamp, self.base_frame
        out.roll, out.pitch, out.yaw, out.yaw_measured = result.roll, result.pitch, result.yaw, result.yaw_measured
        self.euler_pub.publish(out)
        self.last_yaw = result.yaw

    def _diagnose(self, stat: diagnostic_updater.DiagnosticStatusWrapper) -> diagnostic_updater.DiagnosticStatusWrapper:
        core = self.core
        if core.yaw_initial is None:
            stat.summary(diagnostic_msgs.msg.DiagnosticStatus.WARN, "no valid orientation yet")
        elif core.dropped:
            stat.summary(diagnostic_msgs.msg.DiagnosticStatus.WARN, "dropping invalid IMU messages")
        else:
            stat.summary(diagnostic_msgs.msg.DiagnosticStatus.OK, "ok")
        stat.add("accepted", str(core.accepted))
        stat.add("dropped", str(core.dropped))
        for reason, count in sorted(core.rejected.items()):
            stat.add("dropped " + reason, str(count))
        stat.add("time jumps back", str(core.time_jumps_back))
        stat.add("last yaw (rad)", f"{self.last_yaw:.6f}")
        stat.add("yaw_initial (rad)", "none" if core.yaw_initial is None else f"{core.yaw_initial:.6f}")
        return stat


def main() -> None:
    """Entry point of ``rosrun dynamic_drive euler_angles``."""
    rospy.init_node("euler_angles")
    EulerAnglesNode()
    rospy.spin()
