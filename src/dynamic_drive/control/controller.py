"""Straight-line control core of the ``control2`` node (thesis Annex B, cleaned up, plus better modes).

ROS-free. REP-103: x forward, y left, z up; yaw counter-clockwise positive; rad, m, s. Time is passed in
(``now``, s, wall or sim clock); nothing here reads a clock.

The intended line starts where control starts and runs along ``yaw_initial``. Its lateral offset is positive
to the left of the line (looking along it; :mod:`.line_progress`). Each tick the controller checks its inputs
(:mod:`.inputs`) and the drive (:mod:`.drive`), asks the mode's law (:mod:`.laws`) for a command, and shapes it
(:mod:`.shaping`): every mode's angular command is rate limited (``max_angular_accel``) and saturated
(``max_angular``). The command is a zero Twist
when data is missing or stale, on e-stop, while tilted past the tip-over guard's limits (:mod:`.tilt`), and
after ``distance``.
"""
import math
from dataclasses import dataclass
from typing import Any, Mapping, Optional, Tuple

from dynamic_drive import params
from dynamic_drive.control.config import ControlConfig, ControllerConfig, reconfigured
from dynamic_drive.control.drive import (
    AB,
    PIVOT,
    DriveEnd,
    DriveLifecycle,
    DriveRequest,
    check_request,
    requested_speed,
)
from dynamic_drive.control.gnss_pose import FixInput, GnssPose
from dynamic_drive.control.inputs import EULER_ANGLES, LatestInputs, TickClock
from dynamic_drive.control.laws import LAWS, LawInputs, carried_share, sign
from dynamic_drive.control.line_progress import LineProgress
from dynamic_drive.control.position import PositionSource
from dynamic_drive.control.shaping import CommandShaper
from dynamic_drive.control.slip import NOT_OBSERVABLE, SlipEstimate
from dynamic_drive.control.speed_policy import TerrainSpeed
from dynamic_drive.control.states import (
    DISTANCE_REACHED,
    DRIVING,
    E_STOP,
    EULER_ANGLES_STALE,
    GNSS_STALE,
    HEADING_REACHED,
    HOLDING,
    IDLE,
    NO_YAW_INITIAL,
    ODOM_STALE,
    PIVOTING,
    SPEED_ZERO,
    STOPPED,
    TILT,
)
from dynamic_drive.control.tilt import TiltGuard
from dynamic_drive.geometry import angle_diff, is_finite

PIVOT_SLOWDOWN = 0.25   # rad: within this of its heading a pivot slows in proportion, so that it stops on it


@dataclass
class ControlOutput:
    """One control cycle: the command and the state behind it (fields of ControllerState.msg)."""

    linear: float          # m/s
    angular: float         # rad/s
    mode: str
    phase: str             # states.PHASES
    stop_reason: str       # "" unless phase == STOPPED (states.STOP_REASONS)
    yaw_error: float       # rad, shortest signed yaw - yaw_initial (0 when unknown)
    lateral_offset: float  # m, left of the line positive
    distance: float        # m along the line
    publish: bool = True   # False while idle: the node publishes nothing
    slip: SlipEstimate = NOT_OBSERVABLE   # the side slip at this tick (control.slip), once per tick


class StraightLineController:
    """Non-blocking straight-line controller: feed it data, call :meth:`step` once per timer tick."""

    def __init__(self, config: Optional[ControllerConfig] = None) -> None:
        """``config``: every group of the core's parameters (ParameterError when its speed and its speed policy
        contradict each other)."""
        if config is not None and not isinstance(config, ControllerConfig):
            raise TypeError("StraightLineController takes a control.config.ControllerConfig (every group of its "
                            "parameters), not a {}: ControllerConfig(control=...) or ControllerConfig.from_values"
                            "(...)".format(type(config).__name__))
        self.config = config if config is not None else ControllerConfig()
        self.tilt = TiltGuard(self.config.tilt)
        # rad: the IMU's own yaw, which a goal starts from and a pivot turns by; euler_angles' published yaw is
        # held at yaw_initial while the robot stands, as it does between two goals (the laws steer by that one
        # while driving, when it is not held)
        self.measured_yaw: Optional[float] = None
        self.e_stop = False
        self.clock = TickClock()
        self.inputs = LatestInputs()
        self.drive = DriveLifecycle(self.control.autostart)
        self.law = LAWS[self.control.mode]()
        self.pose = PositionSource(self.inputs, self.control.pose_source, self.config.gnss, self.config.slip)
        self.terrain_speed = TerrainSpeed(self.config.speed_policy)
        refusal = self.terrain_speed.check(self.control.speed)
        if refusal:
            raise params.ParameterError(refusal)
        self.progress = LineProgress(self.pose)
        self.shaper = CommandShaper()
        self._restart()

    @property
    def control(self) -> ControlConfig:
        """The drive's parameters (the config's control group)."""
        return self.config.control

    @property
    def state(self) -> str:
        """The drive's state (states.DRIVE_STATES)."""
        return self.drive.state

    @property
    def phase(self) -> str:
        """The law's phase at its last tick."""
        return self.law.phase

    @property
    def gnss(self) -> Optional[GnssPose]:
        """The GNSS pose source (``~pose_source gnss``), else None."""
        return self.pose.gnss

    # -- inputs ------------------------------------------------------------------------------------------
    def set_yaw_initial(self, yaw_initial: float) -> None:
        """euler_angles' yaw_initial (rad). With ``autostart`` it is the heading of the line, and a new value
        starts a new line from the current pose; without, a drive's line comes from its request."""
        if not is_finite(yaw_initial):
            self.inputs.rejected += 1
            return
        if not self.control.autostart:
            return
        if self.progress.heading is None or yaw_initial != self.progress.heading:
            self.progress.heading = yaw_initial
            self._restart()

    def on_euler(self, roll: float, pitch: float, yaw: float, now: float,
                 yaw_measured: Optional[float] = None) -> None:
        """Orientation (rad) from euler_angles, received at ``now`` (s): ``yaw`` the thesis's (snapped, held at
        yaw_initial while standing), which the laws steer by; ``yaw_measured`` the orientation's own, which the
        GNSS lever arm and the slip's axes are turned by (``yaw`` when None or not finite)."""
        self.inputs.on_euler(roll, pitch, yaw, now)
        if is_finite(roll, pitch, yaw):
            self.tilt.update(roll, pitch)
            self.terrain_speed.on_attitude(roll, pitch, now)
            heading = yaw_measured if yaw_measured is not None and math.isfinite(yaw_measured) else yaw
            self.pose.on_attitude(roll, pitch, heading, now)
            self.measured_yaw = heading

    def on_odom(self, x: float, y: float, now: float, yaw: Optional[float] = None) -> None:
        """Position (m) and, if known, heading (rad) in the odom frame. A drive's line is kept in the odom frame
        from the odom heading at its start; without a heading, odom is taken to share the IMU's yaw reference
        (ground truth, or an EKF fusing that IMU's absolute yaw)."""
        self.inputs.on_odom(x, y, now, yaw)
        self.pose.on_odom(x, y, now, yaw)

    def on_fix(self, fix: FixInput, lever: Optional[Tuple[float, float, float]]) -> str:
        """A GNSS fix (``~pose_source:=gnss``), with the antenna's mount in the base (m; None: no transform).
        Returns why it was refused ("" when accepted; always refused without gnss)."""
        return self.pose.on_fix(fix, lever)

    def slip_estimate(self, now: float) -> SlipEstimate:
        """The side slip at ``now`` (control.slip): from the GNSS fixes, or not observable without them."""
        return self.pose.slip_estimate(now, self.control.sensor_timeout)

    def _position_fresh(self, now: float) -> bool:
        return self.pose.fresh(now, self.control.sensor_timeout)

    def stale_inputs(self, now: float) -> Tuple[str, ...]:
        """The inputs a drive needs (orientation, and in line mode the position: odometry or fixes) that are not
        fresh at ``now`` (missing, older than ~sensor_timeout; fixes: also covered by ~gnss_fallback's odometry)."""
        needed = (EULER_ANGLES, self.pose.input_name) if self.control.mode == "line" else (EULER_ANGLES,)
        return tuple(name for name in needed
                     if not (self._position_fresh(now) if name == self.pose.input_name else self._fresh(name, now)))

    def _fresh(self, name: str, now: float) -> bool:
        return self.inputs.fresh(name, now, self.control.sensor_timeout)

    # -- drives (without autostart) ----------------------------------------------------------------------
    def start(self, request: DriveRequest, now: float, unlimited: bool = False) -> str:
        """Begin driving ``request`` (a running drive is replaced); returns why not ("" when started).
        ``unlimited`` allows an infinite distance (check_request)."""
        inputs = self.inputs
        reason = check_request(request, self.control, unlimited)
        if not reason and self.control.autostart:
            reason = "~autostart is on (it drives along yaw_initial); goals and ~enable need it off"
        if not reason and self.e_stop:
            reason = "e_stop is on"
        if not reason:
            reason = self.terrain_speed.check(requested_speed(request, self.control))
        if not reason and self.tilt.tilted:
            reason = "tilted beyond ~max_roll or ~max_pitch: " + self.tilt.describe()
        if not reason and (inputs.euler is None or not self._fresh(EULER_ANGLES, now)):
            reason = "no fresh orientation from euler_angles"
        if request.line == PIVOT:
            if not reason:
                self._restart()
                self.drive.begin(request)
            return reason
        position = self.pose.position()
        odom_fresh = position is not None and self._position_fresh(now)
        if not reason and request.line == AB and not odom_fresh:
            reason = "an AB line needs a fresh position ({})".format(
                "odometry" if self.gnss is None else "a GNSS fix")
        if reason:
            return reason
        assert inputs.euler is not None
        # The IMU's and odom's headings may have different references; GNSS's frame is ENU, as the IMU's heading
        # is taken to be.
        odom_yaw = inputs.odom_yaw if (odom_fresh and self.gnss is None) else None
        self._restart()
        imu_yaw = self.measured_yaw if self.measured_yaw is not None else inputs.euler[2]
        self.progress.begin(request, imu_yaw, odom_yaw, position if odom_fresh else None)
        self.drive.begin(request)
        return ""

    def stop(self, reason: str, now: float) -> None:
        """End the running drive (cancel, disable): zero Twists for ``stop_hold``, then silence."""
        if self.drive.state == DRIVING and not self.control.autostart:
            _, distance, lateral = self._progress(now)
            self._end(reason, distance, lateral, now)

    def line(self) -> Optional[Tuple[Tuple[float, float], float, float]]:
        """The line being driven, for drawing: (its start (m, odom frame), its direction (rad, odom frame), the
        distance to drive along it (m; negative in reverse; 0 unlimited)), or None when not driving or before
        odometry gave its start (and once its distance is reached)."""
        origin, direction = self.progress.origin, self.progress.line_direction()
        if self.drive.state != DRIVING or self.finished or origin is None or direction is None:
            return None
        target = self.drive.target_distance(self.control)
        return origin, direction, (target if math.isfinite(target) else 0.0) * sign(self.drive.speed(self.control))

    def take_end(self) -> Optional[DriveEnd]:
        """The end of the last drive, once (the node reports it as the goal's result)."""
        return self.drive.take_end()

    def _end(self, reason: str, distance: float, lateral: float, now: float) -> None:
        self.drive.end(reason, distance, lateral, now, self.control.stop_hold)
        self.shaper.halt()

    def _progress(self, now: float) -> Tuple[Optional[Tuple[float, float]], float, float]:
        """(the odom line frame, or None without a fresh position; distance along, m; lateral offset, m) of the
        drive now (the measured lateral offset only in line mode: :meth:`.LineProgress.progress`)."""
        return self.progress.progress(self._position_fresh(now), self.control.mode == "line")

    def set_e_stop(self, stop: bool) -> None:
        """Latched: True stops the robot until False is received."""
        self.e_stop = bool(stop)

    def reconfigure(self, changes: Mapping[str, Any]) -> ControllerConfig:
        """Apply live changes (only LIVE_PARAMS). Raises ParameterError and keeps the old config on a bad value."""
        self.config = reconfigured(self.config, changes)
        return self.config

    # -- state ---------------------------------------------------------------------------------------------
    def _restart(self) -> None:
        """A new line: forget its start, offset and distance, the law's state and the command."""
        self.finished = False
        self.progress.restart()
        self.shaper.halt()
        self.clock.reset()
        self.law.reset()
        self.terrain_speed.reset()

    def _stopped(self, reason: str, yaw_error: float, lateral: float, distance: float,
                 now: float) -> ControlOutput:
        self.shaper.halt()
        self.law.halt()
        return ControlOutput(0.0, 0.0, self.control.mode, STOPPED, reason, yaw_error, lateral, distance,
                             slip=self.slip_estimate(now))

    # -- one tick ------------------------------------------------------------------------------------------
    def step(self, now: float) -> ControlOutput:
        """Compute the command for the tick at ``now`` (s). Never NaN; |angular| <= max_angular. Without
        ``autostart``: nothing to publish while idle, zero Twists for ``stop_hold`` after a drive's stop."""
        if self.control.autostart:
            return self._drive(now)
        self.drive.tick(now)
        state = self.drive.state
        if state != DRIVING:
            end = self.drive.last_end
            return ControlOutput(0.0, 0.0, self.control.mode, STOPPED if state == HOLDING else IDLE,
                                 end.stop_reason if end is not None else "", 0.0, 0.0, 0.0, publish=state == HOLDING,
                                 slip=self.slip_estimate(now))
        request = self.drive.request
        out = self._pivot(now) if request is not None and request.line == PIVOT else self._drive(now)
        if out.phase == STOPPED:
            self._end(out.stop_reason, out.distance, out.lateral_offset, now)
        return out

    def _drive(self, now: float) -> ControlOutput:
        """One tick of a drive: the command, or a zero Twist with the reason to stop."""
        cfg, euler = self.control, self.inputs.euler
        dt, went_back = self.clock.tick(now)
        if went_back:
            self.inputs.forget_arrivals()
            if self.pose.clock_went_back():   # a new GNSS frame from the next fix
                self.progress.origin = None

        # Integrate what the robot was told over the last period (before deciding the next command).
        heading = self.progress.heading
        yaw_error = 0.0
        if heading is not None and euler is not None:
            yaw_error = angle_diff(euler[2], heading)
        self.progress.dead_reckon(self.shaper.linear, yaw_error, dt)
        self.progress.anchor()
        frame, distance, lateral = self._progress(now)

        reason = self._stop_reason(frame, distance, now)
        if reason:
            return self._stopped(reason, yaw_error, lateral, distance, now)
        assert euler is not None and heading is not None   # _stop_reason checked both
        slip = self.slip_estimate(now)
        speed = self.terrain_speed.speed(self.drive.speed(self.control), euler[0], euler[1],
                                         slip.lateral_velocity if slip.valid else 0.0, dt)
        tick = LawInputs(now, dt, speed, euler[0], euler[2], heading, yaw_error, lateral, carried_share(slip, speed),
                         self.pose.steering_slip_angle(slip, self.config.line.slip_max_sigma))
        linear, angular = self.shaper.shape(*self.law.command(tick, self.config), dt, cfg)
        return ControlOutput(linear, angular, cfg.mode, self.law.phase, "", yaw_error, lateral, distance,
                             slip=slip)

    def _pivot(self, now: float) -> ControlOutput:
        """One tick of a turn in place to the request's heading: at ~pivot_rate, slowed within PIVOT_SLOWDOWN of
        it, until within ~pivot_tolerance (heading_reached); the same stops as a drive's but those of a line."""
        cfg, euler, pivot = self.control, self.inputs.euler, self.config.pivot
        dt, went_back = self.clock.tick(now)
        if went_back:
            self.inputs.forget_arrivals()
        request = self.drive.request
        assert request is not None
        yaw = self.measured_yaw if self.measured_yaw is not None else (euler[2] if euler is not None else None)
        yaw_error = angle_diff(yaw, request.heading) if yaw is not None else 0.0
        if self.e_stop:
            reason = E_STOP
        elif self.tilt.tilted:
            reason = TILT
        elif euler is None or not self._fresh(EULER_ANGLES, now):
            reason = EULER_ANGLES_STALE
        elif abs(yaw_error) <= pivot.pivot_tolerance:
            reason = HEADING_REACHED
        else:
            reason = ""
        if reason:
            return self._stopped(reason, yaw_error, 0.0, 0.0, now)
        rate = pivot.pivot_rate * min(1.0, abs(yaw_error) / PIVOT_SLOWDOWN)
        linear, angular = self.shaper.shape(0.0, -sign(yaw_error) * rate, dt, cfg)
        return ControlOutput(linear, angular, cfg.mode, PIVOTING, "", yaw_error, 0.0, 0.0,
                             slip=self.slip_estimate(now))

    def _stop_reason(self, frame: Optional[Tuple[float, float]], distance: float, now: float) -> str:
        """Why this tick is a zero Twist ("" if it is not), in order of precedence."""
        if self.e_stop:
            return E_STOP
        if self.tilt.tilted:
            return TILT
        target = self.drive.target_distance(self.control)
        if self.finished or (target > 0.0 and distance >= target):
            self.finished = True
            return DISTANCE_REACHED
        if self.progress.heading is None:
            return NO_YAW_INITIAL
        if not self._fresh(EULER_ANGLES, now):
            return EULER_ANGLES_STALE
        if self.control.mode == "line" and frame is None:
            return ODOM_STALE if self.gnss is None else GNSS_STALE
        if self.drive.speed(self.control) == 0.0:
            return SPEED_ZERO
        return ""
