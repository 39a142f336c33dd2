"""Straight-line control core of the ``control2`` node (thesis Annex B, cleaned up, plus better modes).

ROS-free. REP-103: x forward, y left, z up; yaw counter-clockwise positive; rad, m, s. Time is passed in
(``now``, s, wall or sim clock); nothing here reads a clock.

The intended line starts where control starts and runs along ``yaw_initial``. Its lateral offset is positive
to the left of the line (looking along it). Modes:

* ``thesis`` -- the state machine of thesis section 4.2 with its intent made right. The lateral offset is
  dead-reckoned from the yaw error and the commanded speed (the listing's ``cos(yaw in degrees) * v * epoch``
  was meant to be ``v * sin(yaw error) * elapsed``). A heading deviation is turned back at the thesis's rate,
  ``|angular| = gain * |linear|``. When the offset exceeds ``tolerance`` the robot RECOVERS: it turns the
  opposite way (same rate) and holds a heading towards the line, ``sqrt(2 * gain * |offset|)`` capped at
  ``max_recovery_heading``; once within ``tolerance`` it REALIGNS to ``yaw_initial`` at the same rate. That
  heading is exactly the one from which the re-alignment turn (at gain * |v|) lands on the line, so the
  remaining offset is consumed by the turn back.
* ``pid`` -- PI(D) on the shortest yaw error with conditional-integration anti-windup: holds ``yaw_initial``
  with zero steady-state error under a constant yaw disturbance (one track slipping).
* ``line`` -- holds the line itself from ``odom`` position: a Stanley-type law (heading towards the line by
  ``atan(k_cross * e / (k_soft + |v|))``) plus an integral of the offset and a roll feed-forward that points
  uphill on a cross slope, so sideways sliding, which no heading controller sees, is corrected too.
* ``listing`` -- what Annex B does when it runs, one pass of its loops per tick (:meth:`_listing`; docs/thesis.md
  lists each quirk kept): straight only while yaw equals yaw_initial exactly, a bang-bang turn at gain x speed
  towards yaw_initial, and the listing's deviation and recovery "distances" deciding when the turn ends.

Every mode's angular command is rate limited (``max_angular_accel``) and saturated (``max_angular``). The
command is a zero Twist when data is missing or stale, on e-stop, and after ``distance``.
"""
import math
from dataclasses import dataclass
from typing import Any, Mapping, Optional, Tuple

from dynamic_drive import params
from dynamic_drive.geometry import along_line, angle_diff, is_finite, lateral_offset
from dynamic_drive.params import param

CONTROL_MODES = ("thesis", "pid", "line", "listing")

# thesis mode: time constant (s) of the heading turn-back below the rate limit. The listing turns at a fixed
# rate (bang-bang), which chatters around the target at every tick; inside gain*|v|*tau of the target the
# turn rate tapers linearly instead.
THESIS_HEADING_TIME_CONSTANT = 0.5
# A yaw error at or below this (rad) counts as "on heading": euler_angles snaps yaw inside its deadband to
# exactly yaw_initial, so in practice the error is 0.0 there.
ON_HEADING = 1e-12
# Longest gap (s) between ticks that is integrated; a longer one (paused sim, suspended laptop) is skipped.
MAX_STEP = 1.0


@dataclass(frozen=True)
class ControlConfig:
    """Parameters of the control core (the control2 node's ``~speed`` ...)."""

    speed: float = param(0.5, "forward speed, m/s (replaces the listing's input()); negative drives in reverse",
                         -5.0, 5.0)
    mode: str = param("thesis", "control law", choices=CONTROL_MODES)
    gain: float = param(0.2, "thesis mode: recovery |angular| = gain x |linear| (rad/m; 0.2 chosen in thesis "
                             "5.2.1)", 0.0, 5.0, min_exclusive=True)
    tolerance: float = param(0.1, "thesis mode: lateral offset (m) that starts a recovery", 0.0, 10.0,
                             min_exclusive=True)
    max_recovery_heading: float = param(0.35, "thesis mode: largest heading off the line while recovering, rad",
                                        0.0, 1.5, min_exclusive=True)
    max_angular: float = param(1.0, "limit of |angular.z|, rad/s", 0.0, 10.0, min_exclusive=True)
    max_angular_accel: float = param(4.0, "rate limit of angular.z, rad/s^2", 0.0, 1000.0, min_exclusive=True)
    distance: float = param(0.0, "stop with a zero Twist after travelling this far along the line, m; "
                                 "0 = unlimited", 0.0)
    rate: float = param(50.0, "control rate, Hz (rospy.Timer)", 0.0, 1000.0, min_exclusive=True)
    sensor_timeout: float = param(0.2, "zero Twist when euler_angles (or odom in line mode) is older than this, s",
                                  0.0, 60.0, min_exclusive=True)
    kp: float = param(1.5, "pid mode: proportional gain, (rad/s)/rad", 0.0, 100.0)
    ki: float = param(0.3, "pid mode: integral gain, (rad/s)/(rad s)", 0.0, 100.0)
    kd: float = param(0.05, "pid mode: derivative gain, (rad/s)/(rad/s)", 0.0, 100.0)
    integral_limit: float = param(0.5, "pid and line modes: anti-windup bound of the integral term's output, "
                                       "rad/s", 0.0, 10.0)
    k_cross: float = param(1.0, "line mode: Stanley cross-track gain, 1/s", 0.0, 100.0)
    k_soft: float = param(0.3, "line mode: Stanley softening speed, m/s", 0.0, 10.0, min_exclusive=True)
    k_heading: float = param(2.0, "line mode: heading gain, (rad/s)/rad", 0.0, 100.0, min_exclusive=True)
    ki_cross: float = param(0.1, "line mode: integral of the cross-track error, rad/(m s)", 0.0, 100.0)
    k_roll: float = param(0.3, "line mode: roll feed-forward, rad of heading uphill per unit sin(roll)",
                          0.0, 10.0)
    autostart: bool = param(False, "drive along yaw_initial as soon as it arrives, for ~distance, with no goal "
                                   "(the thesis's behaviour; sim.launch and the campaign set it); false: idle, "
                                   "silent, until the ~drive action or the ~enable service asks")
    stop_hold: float = param(0.5, "after every stop of a drive, publish zero Twists this long (s), then nothing",
                             0.0, 60.0)


# How a drive's line is given (DriveStraight.action's `line`): along the heading the robot has now, from where
# it is; along a given heading (rad, the IMU's yaw reference), from where it is; the line from a to b (odom
# frame), line mode only.
HEADING_NOW, HEADING, AB = 0, 1, 2
LINE_KINDS = (HEADING_NOW, HEADING, AB)
IDLE, DRIVING, HOLDING = "IDLE", "DRIVING", "HOLDING"   # a drive's states (autostart: always DRIVING)


@dataclass(frozen=True)
class DriveRequest:
    """A drive: ``distance`` m along the line (> 0; infinite only for ~enable), at ``speed`` m/s (signed; 0:
    ``~speed``)."""

    distance: float
    speed: float = 0.0
    line: int = HEADING_NOW
    heading: float = 0.0                      # rad, for HEADING
    a: Tuple[float, float] = (0.0, 0.0)       # m, odom frame, for AB
    b: Tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class DriveEnd:
    """How a drive ended: why, how far it got along its line (m) and where it was across it (m, left +)."""

    stop_reason: str
    distance: float
    lateral_offset: float

    @property
    def succeeded(self) -> bool:
        return self.stop_reason == "distance_reached"


# What dynamic_reconfigure may change while running (everything else needs a restart); cfg/Control2.cfg
# offers exactly these.
LIVE_PARAMS = ("speed", "gain", "tolerance", "max_recovery_heading", "kp", "ki", "kd", "k_cross", "k_soft",
               "k_heading", "ki_cross", "k_roll")


def _sign(value: float) -> float:
    return -1.0 if value < 0.0 else 1.0


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


@dataclass
class ControlOutput:
    """One control cycle: the command and the state behind it (fields of ControllerState.msg)."""

    linear: float          # m/s
    angular: float         # rad/s
    mode: str
    phase: str             # STRAIGHT, DEVIATION, RECOVERING, REALIGNING (thesis); TRACKING (pid, line); STOPPED
    stop_reason: str       # "" unless phase == STOPPED
    yaw_error: float       # rad, shortest signed yaw - yaw_initial (0 when unknown)
    lateral_offset: float  # m, left of the line positive
    distance: float        # m along the line
    publish: bool = True   # False while idle: the node publishes nothing


class StraightLineController:
    """Non-blocking straight-line controller: feed it data, call :meth:`step` once per timer tick."""

    def __init__(self, config: Optional[ControlConfig] = None) -> None:
        self.config = config if config is not None else ControlConfig()
        self.e_stop = False
        self.rejected_inputs = 0
        self.clock_jumps_back = 0
        self._yaw_initial: Optional[float] = None
        self._euler: Optional[Tuple[float, float, float]] = None    # (roll, pitch, yaw)
        self._euler_time: Optional[float] = None
        self._odom_xy: Optional[Tuple[float, float]] = None
        self._odom_yaw: Optional[float] = None
        self._odom_time: Optional[float] = None
        self.state = DRIVING if self.config.autostart else IDLE
        self._request: Optional[DriveRequest] = None
        self._hold_until = 0.0
        self.last_end: Optional[DriveEnd] = None   # the last drive's end, until the node takes it (take_end)
        self._origin: Optional[Tuple[float, float]] = None
        self._line_direction: Optional[float] = None
        self._restart()

    # -- inputs ------------------------------------------------------------------------------------------
    def set_yaw_initial(self, yaw_initial: float) -> None:
        """euler_angles' yaw_initial (rad). With ``autostart`` it is the heading of the line, and a new value
        starts a new line from the current pose; without, a drive's line comes from its request."""
        if not is_finite(yaw_initial):
            self.rejected_inputs += 1
            return
        if not self.config.autostart:
            return
        if self._yaw_initial is None or yaw_initial != self._yaw_initial:
            self._yaw_initial = yaw_initial
            self._restart()

    def on_euler(self, roll: float, pitch: float, yaw: float, now: float) -> None:
        """Orientation (rad) from euler_angles, received at ``now`` (s)."""
        if not is_finite(roll, pitch, yaw):
            self.rejected_inputs += 1
            return
        self._euler = (roll, pitch, yaw)
        self._euler_time = now

    def on_odom(self, x: float, y: float, now: float, yaw: Optional[float] = None) -> None:
        """Position (m) and, if known, heading (rad) in the odom frame. A drive's line is kept in the odom frame
        from the odom heading at its start; without a heading, odom is taken to share the IMU's yaw reference
        (ground truth, or an EKF fusing that IMU's absolute yaw)."""
        if not is_finite(x, y) or (yaw is not None and not is_finite(yaw)):
            self.rejected_inputs += 1
            return
        self._odom_xy = (x, y)
        self._odom_yaw = yaw
        self._odom_time = now

    # -- drives (without autostart) ----------------------------------------------------------------------
    def check_request(self, request: DriveRequest, unlimited: bool = False) -> str:
        """Why ``request`` cannot be driven ("" if it can): every bad goal is refused before it moves.
        ``unlimited``: an infinite distance is allowed (~enable with ~distance 0), not for a goal."""
        cfg = self.config
        numbers = [request.speed, request.heading, *request.a, *request.b]
        if not (unlimited and request.distance == math.inf):
            numbers.append(request.distance)
        if not is_finite(*numbers):
            return "a goal value is NaN or infinite"
        if request.distance <= 0.0:
            return "distance must be > 0 m"
        speed = request.speed or cfg.speed
        if abs(request.speed) > 5.0:
            return "|speed| {:g} m/s is above the limit of 5 m/s".format(abs(request.speed))
        if speed == 0.0:
            return "speed 0 and ~speed 0: nothing would move"
        if request.line not in LINE_KINDS:
            return "line {} is not HEADING_NOW (0), HEADING (1) or AB (2)".format(request.line)
        if request.line == AB:
            if cfg.mode != "line":
                return "an AB line needs line mode (mode is {})".format(cfg.mode)
            if request.a == request.b:
                return "an AB line needs a != b"
        return ""

    def start(self, request: DriveRequest, now: float, unlimited: bool = False) -> str:
        """Begin driving ``request`` (a running drive is replaced); returns why not ("" when started).
        ``unlimited`` allows an infinite distance (check_request)."""
        reason = self.check_request(request, unlimited)
        if not reason and self.config.autostart:
            reason = "~autostart is on (it drives along yaw_initial); goals and ~enable need it off"
        if not reason and self.e_stop:
            reason = "e_stop is on"
        if not reason and (self._euler is None or not self._fresh(self._euler_time, now)):
            reason = "no fresh orientation from euler_angles"
        odom_fresh = self._odom_xy is not None and self._fresh(self._odom_time, now)
        if not reason and request.line == AB and not odom_fresh:
            reason = "an AB line needs fresh odometry"
        if reason:
            return reason
        assert self._euler is not None
        imu_yaw = self._euler[2]
        # The IMU's and odom's headings may have different references: the line's direction in odom is the odom
        # heading now, turned as far as the requested heading is from the IMU's heading now.
        offset = (imu_yaw - self._odom_yaw) if (odom_fresh and self._odom_yaw is not None) else 0.0
        if request.line == AB:
            direction = math.atan2(request.b[1] - request.a[1], request.b[0] - request.a[0])
            heading = direction + offset
        else:
            heading = imu_yaw if request.line == HEADING_NOW else request.heading
            direction = heading - offset
        self._yaw_initial = heading
        self._restart()
        self._request = request
        self._line_direction = direction
        if request.line == AB:
            self._origin = request.a
        elif odom_fresh:
            self._origin = self._odom_xy
        self.state = DRIVING
        return ""

    def stop(self, reason: str, now: float) -> None:
        """End the running drive (cancel, disable): zero Twists for ``stop_hold``, then silence."""
        if self.state == DRIVING and not self.config.autostart:
            _, distance, lateral = self._progress(now)
            self._end(reason, (distance, lateral), now)

    def line(self) -> Optional[Tuple[Tuple[float, float], float, float]]:
        """The line being driven, for drawing: (its start (m, odom frame), its direction (rad, odom frame), the
        distance to drive along it (m; negative in reverse; 0 unlimited)), or None when not driving or before
        odometry gave its start (and once its distance is reached)."""
        if self.state != DRIVING or self.finished or self._origin is None or self._yaw_initial is None:
            return None
        direction = self._yaw_initial if self._line_direction is None else self._line_direction
        target = self._target_distance()
        return self._origin, direction, (target if math.isfinite(target) else 0.0) * _sign(self._speed())

    def take_end(self) -> Optional[DriveEnd]:
        """The end of the last drive, once (the node reports it as the goal's result)."""
        end, self.last_end = self.last_end, None
        return end

    def _end(self, reason: str, progress: Tuple[float, float], now: float) -> None:
        self.last_end = DriveEnd(reason, progress[0], progress[1])
        self.state = HOLDING
        self._hold_until = now + self.config.stop_hold
        self._request = None
        self._last_linear = self._last_angular = 0.0

    def _progress(self, now: float) -> Tuple[Optional[Tuple[float, float]], float, float]:
        """(the odom line frame, or None without fresh odom; distance along, m; lateral offset, m) of the drive
        now: from odometry where it is fresh (the lateral offset only in line mode), else dead-reckoned."""
        frame = self._line_frame() if self._fresh(self._odom_time, now) else None
        distance = abs(frame[0]) if frame is not None else abs(self._distance_dr)
        lateral = frame[1] if (frame is not None and self.config.mode == "line") else self._lateral_dr
        return frame, distance, lateral

    def _speed(self) -> float:
        return (self._request.speed if self._request is not None and self._request.speed else self.config.speed)

    def _target_distance(self) -> float:
        return self._request.distance if self._request is not None else self.config.distance

    def set_e_stop(self, stop: bool) -> None:
        """Latched: True stops the robot until False is received."""
        self.e_stop = bool(stop)

    def reconfigure(self, changes: Mapping[str, Any]) -> ControlConfig:
        """Apply live changes (only LIVE_PARAMS). Raises ParameterError and keeps the old config on a bad value."""
        unknown = set(changes) - set(LIVE_PARAMS)
        if unknown:
            raise params.ParameterError("not changeable while running: " + ", ".join(sorted(unknown)))
        self.config = params.replace(self.config, **changes)
        return self.config

    # -- state ---------------------------------------------------------------------------------------------
    def _restart(self) -> None:
        """A new line: forget offset, distance, integrators and the phase."""
        self.phase = "STRAIGHT"
        self.finished = False
        self._lateral_dr = 0.0          # dead-reckoned lateral offset, m
        self._distance_dr = 0.0         # dead-reckoned distance, m
        self._origin = None             # odom position where this line starts
        self._integral = 0.0            # pid: integral of yaw error (rad s); line: of cross-track (m s)
        self._prev_yaw_error: Optional[float] = None
        self._yaw_rate_filtered = 0.0
        self._last_linear = 0.0
        self._last_angular = 0.0
        self._last_step: Optional[float] = None
        self._line_direction = None     # the line's direction in odom (None: yaw_initial's)
        self._listing_reset()

    def _listing_reset(self) -> None:
        """Annex B's state as at its start: the Twist it keeps publishing, and its recovery loop not entered."""
        self._listing_command = (0.0, 0.0)   # the listing's `velocity` (linear.x, angular.z)
        self._listing_recovering = False      # inside its inner `while` loop
        self._listing_deviation = 0.0         # dist_deviation
        self._listing_recover = 0.0           # dist_recover
        self._listing_deviation_time = 0.0    # time_deviation, s

    def _fresh(self, stamp: Optional[float], now: float) -> bool:
        if stamp is None:
            return False
        age = now - stamp
        return 0.0 <= age <= self.config.sensor_timeout

    def _line_frame(self) -> Optional[Tuple[float, float]]:
        """(along, lateral) of the odom position in the line frame, m, or None without odom/origin."""
        if self._odom_xy is None or self._origin is None or self._yaw_initial is None:
            return None
        x, y = self._odom_xy
        direction = self._yaw_initial if self._line_direction is None else self._line_direction
        start = (self._origin[0], self._origin[1], direction)
        return along_line(x, y, start), lateral_offset(x, y, start)

    def _stopped(self, reason: str, yaw_error: float, lateral: float, distance: float) -> ControlOutput:
        self._last_linear = 0.0
        self._last_angular = 0.0
        self._listing_reset()
        return ControlOutput(0.0, 0.0, self.config.mode, "STOPPED", reason, yaw_error, lateral, distance)

    # -- one tick ------------------------------------------------------------------------------------------
    def step(self, now: float) -> ControlOutput:
        """Compute the command for the tick at ``now`` (s). Never NaN; |angular| <= max_angular. Without
        ``autostart``: nothing to publish while idle, zero Twists for ``stop_hold`` after a drive's stop."""
        if self.config.autostart:
            return self._drive(now)
        if self.state == HOLDING and now >= self._hold_until:
            self.state = IDLE
        if self.state != DRIVING:
            end = self.last_end
            reason = end.stop_reason if end is not None else ""
            return ControlOutput(0.0, 0.0, self.config.mode, "STOPPED" if self.state == HOLDING else IDLE, reason,
                                 0.0, 0.0, 0.0, publish=self.state == HOLDING)
        out = self._drive(now)
        if out.phase == "STOPPED":
            self._end(out.stop_reason, (out.distance, out.lateral_offset), now)
        return out

    def _drive(self, now: float) -> ControlOutput:
        """One tick of a drive: the command, or a zero Twist with the reason to stop."""
        cfg = self.config
        mode = cfg.mode
        if self._last_step is not None and now < self._last_step:
            # Clock went backwards (bag loop, sim reset): data stamped "later" than now is stale; wait for new.
            self.clock_jumps_back += 1
            self._euler_time = self._odom_time = None
            self._last_step = None
        dt = 0.0 if self._last_step is None else now - self._last_step
        if dt > MAX_STEP:
            dt = 0.0
        self._last_step = now

        # Integrate what the robot was told over the last period (before deciding the next command).
        yaw_error = 0.0
        if self._yaw_initial is not None and self._euler is not None:
            yaw_error = angle_diff(self._euler[2], self._yaw_initial)
        if dt > 0.0 and self._last_linear != 0.0:
            self._lateral_dr += self._last_linear * math.sin(yaw_error) * dt
            self._distance_dr += self._last_linear * math.cos(yaw_error) * dt
        if self._origin is None and self._odom_xy is not None and self._yaw_initial is not None:
            self._origin = self._odom_xy
        frame, distance, lateral = self._progress(now)

        if self.e_stop:
            return self._stopped("e_stop", yaw_error, lateral, distance)
        target = self._target_distance()
        if self.finished or (target > 0.0 and distance >= target):
            self.finished = True
            return self._stopped("distance_reached", yaw_error, lateral, distance)
        if self._yaw_initial is None:
            return self._stopped("no_yaw_initial", yaw_error, lateral, distance)
        if not self._fresh(self._euler_time, now):
            return self._stopped("euler_angles_stale", yaw_error, lateral, distance)
        if mode == "line" and frame is None:
            return self._stopped("odom_stale", yaw_error, lateral, distance)
        speed = self._speed()
        if speed == 0.0:
            return self._stopped("speed_zero", yaw_error, lateral, distance)

        linear = speed
        if mode == "thesis":
            angular = self._thesis(yaw_error, speed)
        elif mode == "listing":
            linear, angular = self._listing(now)
        elif mode == "pid":
            angular = self._pid(yaw_error, dt)
            self.phase = "TRACKING"
        else:
            angular = self._line(yaw_error, lateral, speed, dt)
            self.phase = "TRACKING"

        if dt > 0.0:   # rate limit against the previous command
            max_change = cfg.max_angular_accel * dt
            angular = self._last_angular + _clamp(angular - self._last_angular, max_change)
        angular = _clamp(angular, cfg.max_angular)
        if not math.isfinite(angular):  # unreachable with finite inputs; never let it reach the motors
            angular = 0.0
        self._last_linear, self._last_angular = linear, angular
        return ControlOutput(linear, angular, mode, self.phase, "", yaw_error, lateral, distance)

    def _thesis(self, yaw_error: float, speed: float) -> float:
        cfg = self.config
        gain, tolerance = cfg.gain, cfg.tolerance
        turn_rate = gain * abs(speed)
        offset = self._lateral_dr
        if abs(offset) > tolerance:
            self.phase = "RECOVERING"
        elif self.phase == "RECOVERING":
            self.phase = "REALIGNING"
        if self.phase == "RECOVERING":
            # Head towards the line; reversing, the same lateral motion needs the opposite heading.
            heading = min(cfg.max_recovery_heading, math.sqrt(2.0 * gain * abs(offset)))
            target = -_sign(offset) * _sign(speed) * heading
        else:
            target = 0.0
        error = target - yaw_error
        if self.phase != "RECOVERING":
            if abs(yaw_error) <= ON_HEADING:
                self.phase = "STRAIGHT"
            elif self.phase == "STRAIGHT":
                self.phase = "DEVIATION"
        return _clamp(error / THESIS_HEADING_TIME_CONSTANT, turn_rate)

    def _listing(self, now: float) -> Tuple[float, float]:
        """One pass of Annex B's loops: of its outer loop, or of its inner recovery loop while inside it.

        As executed: ``yaw == yaw_initial`` and the comparisons are on the raw angles (no wrap at +-pi); the
        deviation test is ``yaw > yaw_initial or (yaw < yaw_initial and linear > 0)`` (Python's ``and`` binds
        first); the "distances" take the cosine of the yaw in degrees times the linear command times the clock
        (``now``, s: the node's clock, sim time since the simulator started; the listing's
        ``rospy.Time.now()`` in Gazebo counted from the world's start) and, while recovering, times the time
        since the deviation; the turn is ``gain x speed`` towards yaw_initial; the recovery loop ends when
        ``| |deviation| - |recover| | <= tolerance`` (the command is left as it was: still turning) or when yaw
        equals yaw_initial (then angular 0). Returns the command (linear m/s, angular rad/s).
        """
        cfg = self.config
        assert self._euler is not None and self._yaw_initial is not None   # step() checked both
        yaw, yaw_initial, speed = self._euler[2], self._yaw_initial, self._speed()
        linear, angular = self._listing_command
        if not self._listing_recovering:
            self._listing_deviation = self._listing_recover = 0.0
            if yaw == yaw_initial:
                linear, angular = speed, 0.0
                self.phase = "STRAIGHT"
            elif yaw > yaw_initial or (yaw < yaw_initial and linear > 0.0):
                self._listing_deviation_time = now
                self._listing_deviation = math.cos(yaw * (180.0 / math.pi)) * linear * now
                self.phase = "DEVIATION"
            self._listing_recovering = self._listing_unbalanced()
        if self._listing_recovering:
            self.phase = "RECOVERING"
            turn = cfg.gain * linear if speed > 0.0 else -cfg.gain * linear
            elapsed = now - self._listing_deviation_time
            if yaw < yaw_initial:
                self._listing_recover = math.cos(-yaw * (180.0 / math.pi)) * linear * elapsed
                angular = turn
            elif yaw > yaw_initial:
                self._listing_recover = math.cos(-yaw * (180.0 / math.pi)) * linear * elapsed
                angular = -turn
            else:
                self._listing_deviation = self._listing_recover = 0.0
                angular = 0.0
                self._listing_recovering = False
                self.phase = "STRAIGHT"
            if self._listing_recovering:
                self._listing_recovering = self._listing_unbalanced()
        self._listing_command = (linear, angular)
        return linear, angular

    def _listing_unbalanced(self) -> bool:
        """The condition of Annex B's recovery loop: | |dist_deviation| - |dist_recover| | > tolerance (m)."""
        return abs(abs(self._listing_deviation) - abs(self._listing_recover)) > self.config.tolerance

    def _pid(self, yaw_error: float, dt: float) -> float:
        cfg = self.config
        kp, ki, kd = cfg.kp, cfg.ki, cfg.kd
        if dt > 0.0 and self._prev_yaw_error is not None:
            raw_rate = angle_diff(yaw_error, self._prev_yaw_error) / dt
            alpha = dt / (dt + 0.05)   # 50 ms low-pass: IMU yaw noise would dominate a raw derivative
            self._yaw_rate_filtered += alpha * (raw_rate - self._yaw_rate_filtered)
        self._prev_yaw_error = yaw_error
        proportional = -(kp * yaw_error + kd * self._yaw_rate_filtered)
        if dt > 0.0 and ki > 0.0:
            candidate = self._integral + yaw_error * dt
            unsaturated = abs(proportional - ki * candidate) < cfg.max_angular
            # Conditional integration: do not wind up while the output is saturated in the same direction.
            if unsaturated or abs(candidate) < abs(self._integral):
                self._integral = candidate
            limit = cfg.integral_limit / ki
            self._integral = _clamp(self._integral, limit)
        return proportional - ki * self._integral

    def _line(self, yaw_error: float, lateral: float, speed: float, dt: float) -> float:
        cfg = self.config
        direction = _sign(speed)
        if dt > 0.0 and cfg.ki_cross > 0.0:
            limit = cfg.integral_limit / cfg.ki_cross
            self._integral = _clamp(self._integral + lateral * dt, limit)
        roll = self._euler[0] if self._euler is not None else 0.0
        # Positive roll lifts the left side: the robot slides to the right (-y), so point left (uphill).
        heading = (-math.atan2(cfg.k_cross * lateral, cfg.k_soft + abs(speed))
                   - cfg.ki_cross * self._integral + cfg.k_roll * math.sin(roll))
        heading = _clamp(heading, 1.2)   # never steer more than ~70 deg off the line
        return cfg.k_heading * (direction * heading - yaw_error)
