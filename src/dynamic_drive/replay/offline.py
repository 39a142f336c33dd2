"""A recording run through the nodes' cores, offline: what euler_angles and control2 would have published.
ROS-free (no rospy, no rosbags): the inputs come as :class:`~dynamic_drive.replay.robot_inputs.InputMessage` s in
record-time order, the outputs go out as :class:`~dynamic_drive.replay.events.Event` s.

As ``rosbag play --clock`` would run the nodes: the clock is the bag's record time; euler_angles handles each
IMU message when it is received (its output stamped with the IMU's header stamp, in ``base_frame``) and watches
the recorded command for its stand-still hold; control2 ticks every 1/``rate`` s from the first input on, after
the inputs received before that instant. With ``pose_source=gnss`` it takes the recorded fixes, the antenna's
lever arm from the bag's /tf_static (a bag without transforms: the antenna taken at base_frame's origin, as its
IMU is taken as mounted like base_frame). control2 drives as with ``~autostart``: along yaw_initial from the
first valid IMU message. The loop is open: the recorded robot moved as it did, not as control2 commanded, so
thesis mode's lateral estimate (dead-reckoned from its own commands) says what control2 believed.
"""
import math
from collections import Counter
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Optional, Tuple

from dynamic_drive import params
from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.gnss_pose import FixInput
from dynamic_drive.frames import MountConfig
from dynamic_drive.geometry import is_finite, yaw_from_quaternion
from dynamic_drive.orientation import NON_FINITE, OrientationConfig
from dynamic_drive.pipeline import DrivePipeline
from dynamic_drive.replay.events import Event

MAX_SEGMENTS = 200   # phase segments listed in the summary; the totals count them all
# s of silence between two inputs that control2's timer is replayed through tick by tick; past it (a recording
# paused for hours, or a corrupt receive time years ahead) the ticks resume at the next input, and the gap is
# counted: a robot's control2 would only have published zero Twists (stale input) in between.
MAX_GAP = 10.0


@dataclass(frozen=True)
class ReplayConfig:
    """The nodes' configuration for a replay: control2's (autostart on: nothing would move otherwise),
    euler_angles' and its mount."""

    controller: ControllerConfig = field(
        default_factory=lambda: ControllerConfig(control=ControlConfig(autostart=True)))
    orientation: OrientationConfig = field(default_factory=OrientationConfig)
    mount: MountConfig = field(default_factory=MountConfig)

    @property
    def control(self) -> ControlConfig:
        """control2's drive parameters (its mode, pose source, ...)."""
        return self.controller.control

    def with_params(self, assignments: Iterable[str]) -> "ReplayConfig":
        """This config with ``NAME=VALUE`` texts applied (ParameterError naming a bad one)."""
        controller, orientation, mount = params.assign([self.controller, self.orientation, self.mount],
                                                       list(assignments))
        return ReplayConfig(controller, orientation, mount)  # type: ignore[arg-type]

    def as_dict(self) -> Dict[str, Dict[str, Any]]:
        """{node: {parameter: value}} as the summary reports them."""
        euler = dict(params.flat_values(self.orientation), **params.flat_values(self.mount))
        return {"euler_angles": euler, "control2": params.flat_values(self.controller)}


@dataclass
class Series:
    """What the replay plot shows, over record time (s since the first input)."""

    euler_time: List[float] = field(default_factory=list)
    yaw: List[float] = field(default_factory=list)
    yaw_initial: List[float] = field(default_factory=list)
    tick_time: List[float] = field(default_factory=list)
    angular: List[float] = field(default_factory=list)
    lateral: List[float] = field(default_factory=list)
    phase: List[str] = field(default_factory=list)


class BagReplay:
    """Feed it the inputs in order (:meth:`feed`), then :meth:`finish`; every output goes to ``emit``."""

    def __init__(self, config: ReplayConfig, emit: Callable[[Event], None],
                 static_frames: Iterable[Tuple[str, str, Tuple[float, float, float, float],
                                               Tuple[float, float, float]]] = ()) -> None:
        self.config = config
        self.emit = emit
        self.pipeline = DrivePipeline(config.orientation, config.controller, config.mount)
        self.mount = self.pipeline.mount
        frames = list(static_frames)
        for parent, child, rotation, translation in frames:
            self.pipeline.add_mount(parent, child, rotation, translation)
        # A bag with no static transform at all: its IMU taken as mounted like base_frame, and that reported.
        self.pipeline.assume_unmounted_like_base = not frames
        self.assumed_frames = self.pipeline.assumed_frames
        self.unmounted_frames = self.pipeline.unmounted_frames
        self.read: Counter = Counter()
        self.dropped: Dict[str, Counter] = {}
        self.outputs: Dict[str, int] = {}
        self.series = Series()
        self.stamps_back = 0
        self.gaps_skipped = 0   # silences longer than MAX_GAP not ticked through
        self.yaw_wraps = 0
        self.first_ns: Optional[int] = None
        self.last_ns: Optional[int] = None
        self._ticks = 0
        self._next_tick_ns: Optional[int] = None
        self._last_imu_stamp: Optional[int] = None
        self._last_yaw: Optional[float] = None
        self._segments: List[Dict[str, Any]] = []
        self._segment_count = 0
        self._phase_ticks: Counter = Counter()
        self._max_angular = 0.0
        self._max_lateral = 0.0
        self._slip_valid = 0     # ticks with a valid side-slip estimate (pose_source gnss)
        self._max_slip = 0.0     # m/s, the largest |lateral_velocity| among them
        self._last_state: Optional[Tuple[float, float]] = None   # (lateral m, distance m)
        controller = self.pipeline.controller
        self._publishes_slip = controller is not None and controller.gnss is not None   # only GNSS sees slip
        self._handlers = {"imu": self._on_imu, "cmd": self._on_cmd, "odom": self._on_odom, "e_stop": self._on_e_stop,
                          "gnss": self._on_gnss}

    # -- inputs ------------------------------------------------------------------------------------------
    def feed(self, message: Any) -> None:
        """One input (an InputMessage): the control ticks due before it, then the message itself."""
        if self.first_ns is None:
            self.first_ns = message.time_ns
        self._tick_until(message.time_ns, inclusive=False)
        self.last_ns = message.time_ns
        self.read[message.kind] += 1
        self._handlers[message.kind](message)

    def count_dropped(self, kind: str, reason: str, count: int = 1, fed: bool = True) -> None:
        """Messages of ``kind`` dropped for ``reason``; ``fed`` False: dropped by the reader before
        :meth:`feed` (undecodable), and read all the same."""
        if count:
            self.dropped.setdefault(kind, Counter())[reason] += count
            if not fed:
                self.read[kind] += count

    def _on_imu(self, message: Any) -> None:
        values = message.values
        now = message.time
        stamp = message.stamp_ns if message.stamp_ns is not None else message.time_ns
        if self._last_imu_stamp is not None and stamp < self._last_imu_stamp:
            self.stamps_back += 1
        self._last_imu_stamp = stamp
        result = self.pipeline.on_imu_message(message.frame, values[0], values[1], values[2], values[3], values[4],
                                              now)
        if result is None:
            self.count_dropped("imu", self.pipeline.orientation.last_rejected)
            return
        if result.yaw_initial_captured:
            self._publish(Event(now, "yaw_initial", (result.yaw_initial,), time_ns=message.time_ns))
        yaw = result.yaw
        self._publish(Event(now, "euler", (result.roll, result.pitch, yaw, result.yaw_measured),
                            frame=self.mount.base_frame, time_ns=message.time_ns, stamp_ns=stamp))
        if self._last_yaw is not None and abs(yaw - self._last_yaw) > math.pi:
            self.yaw_wraps += 1
        self._last_yaw = yaw
        s = self.series
        s.euler_time.append((message.time_ns - self.first_ns) / 1e9)
        s.yaw.append(yaw)
        s.yaw_initial.append(result.yaw_initial)

    def _on_cmd(self, message: Any) -> None:
        if not self.pipeline.on_cmd_vel(message.values[0], message.values[1], message.time):
            self.count_dropped("cmd", NON_FINITE)

    def _on_odom(self, message: Any) -> None:
        x, y, qx, qy, qz, qw = message.values
        if not is_finite(*message.values):
            self.count_dropped("odom", NON_FINITE)
            return
        yaw = yaw_from_quaternion(qx, qy, qz, qw) if (qx, qy, qz, qw) != (0.0, 0.0, 0.0, 0.0) else None
        self.pipeline.on_odom(x, y, message.time, yaw)

    def _on_e_stop(self, message: Any) -> None:
        self.pipeline.on_e_stop(bool(message.values[0]))

    def _on_gnss(self, message: Any) -> None:
        controller = self.pipeline.controller
        if controller is None or controller.gnss is None:
            self.count_dropped("gnss", "pose_source_is_not_gnss")
            return
        latitude, longitude, altitude, status, east, north, kind = message.values
        stamp = message.stamp if message.stamp is not None else message.time
        fix = FixInput(stamp, message.time, message.frame, int(status), latitude, longitude, altitude, east, north,
                       int(kind))
        frame = message.frame.lstrip("/")
        lever = self.mount.frames.position(self.mount.base_frame, frame)
        if lever is None and frame and self.pipeline.assume_unmounted_like_base:
            lever = (0.0, 0.0, 0.0)
            self.assumed_frames[frame] += 1
        reason = controller.on_fix(fix, lever)
        if reason:
            self.count_dropped("gnss", reason)

    # -- control2's timer --------------------------------------------------------------------------------
    def _tick_time_ns(self, index: int) -> int:
        assert self.first_ns is not None
        return self.first_ns + int(round(index * 1e9 / self.config.control.rate))

    def _tick_until(self, time_ns: int, inclusive: bool) -> None:
        while True:
            tick_ns = self._next_tick_ns
            if tick_ns is None:
                tick_ns = self._next_tick_ns = self._tick_time_ns(self._ticks)
            if tick_ns > time_ns or (tick_ns == time_ns and not inclusive):
                return
            if self.last_ns is not None and tick_ns - self.last_ns > MAX_GAP * 1e9:
                assert self.first_ns is not None
                period_ns = 1e9 / self.config.control.rate
                self._ticks = max(self._ticks + 1, int(math.ceil((time_ns - self.first_ns) / period_ns)))
                self._next_tick_ns = None
                self.gaps_skipped += 1
                continue
            self._ticks += 1
            self._next_tick_ns = None
            self._tick(tick_ns)

    def _tick(self, tick_ns: int) -> None:
        now = tick_ns / 1e9
        out = self.pipeline.tick(now)
        if not out.publish:
            return
        self._publish(Event(now, "state", (out.linear, out.angular, out.yaw_error, out.lateral_offset, out.distance),
                            out.phase, reason=out.stop_reason, time_ns=tick_ns))
        self._publish(Event(now, "cmd_vel", (out.linear, out.angular), time_ns=tick_ns))
        if self._publishes_slip:
            slip = out.slip
            self._publish(Event(now, "slip", (slip.lateral_velocity, slip.slip_angle, slip.longitudinal_slip,
                                              1.0 if slip.valid else 0.0), slip.source, time_ns=tick_ns,
                                stamp=slip.stamp if slip.valid else None,
                                frame=self.config.mount.base_frame))
            if slip.valid:
                self._slip_valid += 1
                self._max_slip = max(self._max_slip, abs(slip.lateral_velocity))
        phase = out.phase if not out.stop_reason else out.phase + " (" + out.stop_reason + ")"
        since = (tick_ns - self.first_ns) / 1e9   # type: ignore[operator]   # set by the first feed
        self._phase_ticks[phase] += 1
        if self._segments and self._segments[-1]["phase"] == phase:
            self._segments[-1]["ticks"] += 1
        else:
            self._segment_count += 1
            if len(self._segments) < MAX_SEGMENTS:
                self._segments.append({"phase": phase, "start": since, "ticks": 1})
        if abs(out.angular) > self._max_angular:
            self._max_angular = abs(out.angular)
        if abs(out.lateral_offset) > self._max_lateral:
            self._max_lateral = abs(out.lateral_offset)
        self._last_state = (out.lateral_offset, out.distance)
        s = self.series
        s.tick_time.append(since)
        s.angular.append(out.angular)
        s.lateral.append(out.lateral_offset)
        s.phase.append(out.phase)

    def _publish(self, event: Event) -> None:
        outputs = self.outputs
        outputs[event.kind] = outputs.get(event.kind, 0) + 1
        self.emit(event)

    # -- the end -----------------------------------------------------------------------------------------
    def finish(self) -> None:
        """The ticks up to the last input's instant."""
        if self.last_ns is not None:
            self._tick_until(self.last_ns, inclusive=True)

    def summary(self) -> Dict[str, Any]:
        """What the replay did, as summary.json holds it (times in s, angles in rad, distances in m)."""
        period = 1.0 / self.config.control.rate
        messages = {}
        for kind in sorted(set(self.read) | set(self.dropped)):
            dropped = self.dropped.get(kind, Counter())
            messages[kind] = {"read": self.read[kind], "used": self.read[kind] - sum(dropped.values()),
                              "dropped": dict(sorted(dropped.items()))}
        yaw = self.series.yaw
        lateral, distance = self._last_state if self._last_state is not None else (0.0, 0.0)
        duration = 0.0 if self.first_ns is None or self.last_ns is None else (self.last_ns - self.first_ns) / 1e9
        return {
            "duration": duration,
            "messages": messages,
            "imu_stamps_back": self.stamps_back,
            "gaps_skipped": self.gaps_skipped,
            "yaw": {"min": min(yaw) if yaw else None, "max": max(yaw) if yaw else None, "wraps": self.yaw_wraps,
                    "initial": self.series.yaw_initial[0] if yaw else None},
            "phases": {phase: round(ticks * period, 9) for phase, ticks in sorted(self._phase_ticks.items())},
            "phase_segments": [{"phase": s["phase"], "start": s["start"], "duration": round(s["ticks"] * period, 9)}
                               for s in self._segments],
            "phase_segments_total": self._segment_count,
            "max_abs_angular": self._max_angular,
            "lateral_offset": {"final": lateral, "max_abs": self._max_lateral},
            "slip": {"source": "gnss" if self.config.control.pose_source == "gnss" else "odometry",
                     "valid_ticks": self._slip_valid, "max_abs_lateral_velocity": self._max_slip},
            "distance": distance,
            "outputs": dict(sorted(self.outputs.items())),
            "parameters": self.config.as_dict(),
            "imu_mount": {"assumed_like_base_frame": sorted(self.assumed_frames),
                          "without_transform": sorted(self.unmounted_frames),
                          "base_frame": self.mount.base_frame},
        }

    def mount_notes(self) -> List[str]:
        """What a user must know of the IMU's mount: an assumption made, or frames that had no transform."""
        notes = []
        base = self.mount.base_frame
        for frame in sorted(self.assumed_frames):
            notes.append("the bag has no transforms: the IMU's frame {!r} is taken as mounted like {!r} (level and "
                         "facing forward); give its real mount with --param base_frame={} if the robot's attitude "
                         "is the IMU's own, or with a bag that has /tf_static".format(frame, base, frame))
        for frame in sorted(self.unmounted_frames):
            notes.append("the bag's /tf_static has no transform {} -> {}: its {} IMU messages were dropped; add "
                         "that transform to the bag or set --param base_frame={}".format(
                             base, frame, self.unmounted_frames[frame], frame))
        return notes
