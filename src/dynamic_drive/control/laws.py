"""control2's four control laws, one class each, each owning its state (reset at every new line).

REP-103: yaw counter-clockwise positive; rad, m, s. A law is given one tick's :class:`LawInputs` and the
parameters, and returns the command (linear m/s, angular rad/s) before output shaping (the controller rate
limits and saturates the angular command of every law the same way).

* :class:`ThesisLaw` -- the state machine of thesis section 4.2 with its intent made right. The lateral offset is
  dead-reckoned from the yaw error and the commanded speed (the listing's ``cos(yaw in degrees) * v * epoch``
  was meant to be ``v * sin(yaw error) * elapsed``). A heading deviation is turned back at the thesis's rate,
  ``|angular| = gain * |linear|``. When the offset exceeds ``tolerance`` the robot RECOVERS: it turns the
  opposite way (same rate) and holds a heading towards the line, ``sqrt(2 * gain * |offset|)`` capped at
  ``max_recovery_heading``; once within ``tolerance`` it REALIGNS to ``yaw_initial`` at the same rate. That
  heading is exactly the one from which the re-alignment turn (at gain * |v|) lands on the line, so the
  remaining offset is consumed by the turn back.
* :class:`PidLaw` -- PI(D) on the shortest yaw error with conditional-integration anti-windup: holds
  ``yaw_initial`` with zero steady-state error under a constant yaw disturbance (one track slipping).
* :class:`LineLaw` -- holds the line itself from ``odom`` position: a Stanley-type law (heading towards the line
  by ``atan(k_cross * e / (k_soft + |v|))``) plus an integral of the offset and a roll feed-forward that points
  uphill on a cross slope, so sideways sliding, which no heading controller sees, is corrected too. The
  feed-forward is a heading, ``k_roll * sin(roll)``, whatever the speed: a tyre or a track that holds on a
  slope slides sideways by a slip angle, a share of its speed (the simulator's Coulomb contacts do not slide
  at all in Bullet, and slide more as the robot slows in ODE: ``calibration.cross_slope_slide``,
  docs/physics.md). Where the fixes measure
  that slip angle (``~pose_source gnss``, tilt-corrected fixes of at most ``slip_max_sigma``), the measured one
  replaces the roll's guess: headed ``-k_slip * slip_angle`` off the line, the base's ground velocity is along it.
* :class:`ListingLaw` -- what Annex B does when it runs, one pass of its loops per tick (docs/thesis.md lists
  each quirk kept): straight only while yaw equals yaw_initial exactly, a bang-bang turn at gain x speed
  towards yaw_initial, and the listing's deviation and recovery "distances" deciding when the turn ends.
"""
import math
from typing import Callable, Dict, NamedTuple, Protocol, Tuple

from dynamic_drive.control.config import ControllerConfig, ThesisGains
from dynamic_drive.control.slip import MIN_SPEED, SlipEstimate
from dynamic_drive.control.speed_policy import clamp01
from dynamic_drive.control.states import DEVIATION, REALIGNING, RECOVERING, STRAIGHT, TRACKING
from dynamic_drive.geometry import angle_diff

# thesis mode: time constant (s) of the heading turn-back below the rate limit. The listing turns at a fixed
# rate (bang-bang), which chatters around the target at every tick; inside gain*|v|*tau of the target the
# turn rate tapers linearly instead.
THESIS_HEADING_TIME_CONSTANT = 0.5
# A yaw error at or below this (rad) counts as "on heading": euler_angles snaps yaw inside its deadband to
# exactly yaw_initial, so in practice the error is 0.0 there.
ON_HEADING = 1e-12
# line mode: the largest heading off the line it steers (rad, about 70 degrees): further off, the robot would
# mostly cross the line instead of driving along it.
LINE_MAX_HEADING = 1.2
# line mode: the share of its wheels' speed at which the robot must move along its heading over the ground for
# the offset's correction to act in full (:func:`carried_share`). Half: well below the share a Husky keeps of its
# wheels' speed on the worlds' steepest climb at the drive's speed (docs/reliability.md), so that only a stall or
# a slide back fades it.
LINE_CARRIED_SHARE = 0.5
# pid mode: time constant (s) of the low-pass on the yaw rate of its derivative term: IMU yaw noise would
# dominate a raw derivative.
PID_RATE_FILTER = 0.05

Command = Tuple[float, float]   # (linear m/s, angular rad/s)


def sign(value: float) -> float:
    """-1 for negative values, else 1 (0 counts as forward)."""
    return -1.0 if value < 0.0 else 1.0


def clamp(value: float, limit: float) -> float:
    """``value`` limited to [-limit, limit] (NaN: ``limit``). Comparisons, not min/max: it runs several times a
    tick."""
    if value < limit:
        return value if value > -limit else -limit
    return limit


def carried_share(slip: SlipEstimate, speed: float) -> float:
    """How much of line mode's offset correction acts, 0 to 1, from the ground velocity the side-slip estimate
    measured (GNSS) against its wheels' speed: 1 while the robot moves along its heading in ``speed``'s direction
    at LINE_CARRIED_SHARE of the wheels' speed or more, falling to 0 when it stands or slides back. Steering a
    robot its wheels do not carry along moves it sideways, not towards the line: on a slope too steep for it to
    turn on, the growing offset would turn it ever harder, and the skidding wheels lose the grip it climbs with.
    1 where the estimate cannot say (no GNSS, not valid, wheels below the estimate's MIN_SPEED)."""
    wheel = slip.wheel_speed
    if not slip.valid or not math.isfinite(slip.forward_velocity) or not (wheel >= MIN_SPEED):
        return 1.0
    return clamp01(sign(speed) * slip.forward_velocity / (LINE_CARRIED_SHARE * wheel))


class LawInputs(NamedTuple):
    """What a law sees at one tick (a tuple: one is made per tick)."""

    now: float          # s, the tick's time (the node's clock)
    dt: float           # s since the previous tick (0 at the first, or after a gap that is not integrated)
    speed: float        # m/s, signed: the drive's as the speed policy scales it (never 0: the controller stops first)
    roll: float         # rad, from euler_angles (REP-103: positive lifts the left side)
    yaw: float          # rad, from euler_angles
    yaw_initial: float  # rad, the line's heading in the IMU's yaw reference
    yaw_error: float    # rad, shortest signed yaw - yaw_initial
    lateral: float      # m, left of the line positive: odometry's in line mode, dead-reckoned in the others
    carried: float = 1.0  # the share of line mode's offset correction that acts: :func:`carried_share`
    slip_angle: float = math.nan  # rad, the estimated slip angle line mode takes out (NaN: none to trust)


class ControlLaw(Protocol):
    """What the controller needs of a law."""

    phase: str   # the phase of its last tick (states.PHASES)

    def reset(self) -> None:
        """A new line: forget everything."""

    def halt(self) -> None:
        """This tick is a zero Twist (stale input, e-stop, ...)."""

    def command(self, tick: LawInputs, config: ControllerConfig) -> Command:
        """The command (before output shaping) for this tick."""


class ThesisLaw:
    """Thesis mode (module docstring). Its offset is the dead-reckoned one, which the controller keeps."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """A new line: on heading."""
        self.phase = STRAIGHT

    def halt(self) -> None:
        """A zero-Twist tick (stale input, e-stop): the state machine carries on where it was."""

    def command(self, tick: LawInputs, config: ControllerConfig) -> Command:
        gains = config.thesis
        gain, offset = gains.gain, tick.lateral
        turn_rate = gain * abs(tick.speed)
        if abs(offset) > gains.tolerance:
            self.phase = RECOVERING
        elif self.phase == RECOVERING:
            self.phase = REALIGNING
        if self.phase == RECOVERING:
            # Head towards the line; reversing, the same lateral motion needs the opposite heading.
            heading = min(gains.max_recovery_heading, math.sqrt(2.0 * gain * abs(offset)))
            target = -sign(offset) * sign(tick.speed) * heading
        else:
            target = 0.0
        if self.phase != RECOVERING:
            if abs(tick.yaw_error) <= ON_HEADING:
                self.phase = STRAIGHT
            elif self.phase == STRAIGHT:
                self.phase = DEVIATION
        return tick.speed, clamp((target - tick.yaw_error) / THESIS_HEADING_TIME_CONSTANT, turn_rate)


class PidLaw:
    """pid mode (module docstring): its integral is of the yaw error (rad s)."""

    def __init__(self) -> None:
        self.phase = TRACKING
        self.reset()

    def reset(self) -> None:
        """A new line: no integral, no previous error, no rate."""
        self.integral = 0.0
        self.previous_yaw_error: float = math.nan
        self.yaw_rate_filtered = 0.0

    def halt(self) -> None:
        """A zero-Twist tick: the integral is kept (the disturbance it learnt is still there)."""

    def command(self, tick: LawInputs, config: ControllerConfig) -> Command:
        gains, limits = config.pid, config.control
        kp, ki, kd, dt, yaw_error = gains.kp, gains.ki, gains.kd, tick.dt, tick.yaw_error
        if dt > 0.0 and not math.isnan(self.previous_yaw_error):
            raw_rate = angle_diff(yaw_error, self.previous_yaw_error) / dt
            self.yaw_rate_filtered += dt / (dt + PID_RATE_FILTER) * (raw_rate - self.yaw_rate_filtered)
        self.previous_yaw_error = yaw_error
        proportional = -(kp * yaw_error + kd * self.yaw_rate_filtered)
        if dt > 0.0 and ki > 0.0:
            candidate = self.integral + yaw_error * dt
            unsaturated = abs(proportional - ki * candidate) < limits.max_angular
            # Conditional integration: do not wind up while the output is saturated in the same direction.
            if unsaturated or abs(candidate) < abs(self.integral):
                self.integral = candidate
            self.integral = clamp(self.integral, limits.integral_limit / ki)
        return tick.speed, proportional - ki * self.integral


class LineLaw:
    """line mode (module docstring): its integral is of the cross-track offset (m s)."""

    def __init__(self) -> None:
        self.phase = TRACKING
        self.reset()

    def reset(self) -> None:
        """A new line: no integral."""
        self.integral = 0.0

    def halt(self) -> None:
        """A zero-Twist tick: the integral is kept."""

    def command(self, tick: LawInputs, config: ControllerConfig) -> Command:
        carried, gains = tick.carried, config.line
        if tick.dt > 0.0 and gains.ki_cross > 0.0:
            self.integral = clamp(self.integral + carried * tick.lateral * tick.dt,
                                  config.control.integral_limit / gains.ki_cross)
        if math.isnan(tick.slip_angle):
            # Positive roll lifts the left side: the robot slides to the right (-y), so point left (uphill).
            feed_forward = gains.k_roll * math.sin(tick.roll)
        else:
            # Heading -slip_angle off the line (either direction of travel), the ground velocity is along it.
            feed_forward = -gains.k_slip * carried * tick.slip_angle
        heading = (carried * (-math.atan2(gains.k_cross * tick.lateral, gains.k_soft + abs(tick.speed))
                              - gains.ki_cross * self.integral) + feed_forward)
        heading = clamp(heading, LINE_MAX_HEADING)
        return tick.speed, gains.k_heading * (sign(tick.speed) * heading - tick.yaw_error)


class ListingLaw:
    """listing mode: one pass of Annex B's loops per tick, of its outer loop, or of its inner recovery loop
    while inside it.

    As executed: ``yaw == yaw_initial`` and the comparisons are on the raw angles (no wrap at +-pi); the
    deviation test is ``yaw > yaw_initial or (yaw < yaw_initial and linear > 0)`` (Python's ``and`` binds
    first); the "distances" take the cosine of the yaw in degrees times the linear command times the clock
    (``now``, s: the node's clock, sim time since the simulator started; the listing's ``rospy.Time.now()`` in
    Gazebo counted from the world's start) and, while recovering, times the time since the deviation; the turn
    is ``gain x speed`` towards yaw_initial; the recovery loop ends when ``| |deviation| - |recover| | <=
    tolerance`` (the command is left as it was: still turning) or when yaw equals yaw_initial (then angular 0).
    """

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Annex B's state as at its start: the Twist it keeps publishing, and its recovery loop not entered."""
        self.phase = STRAIGHT
        self.halt()

    def halt(self) -> None:
        """A zero-Twist tick ends the listing's loops: it starts again as at its start (the phase is kept)."""
        self.command_kept: Command = (0.0, 0.0)   # the listing's `velocity` (linear.x, angular.z)
        self.recovering = False                    # inside its inner `while` loop
        self.deviation = 0.0                       # dist_deviation
        self.recover = 0.0                         # dist_recover
        self.deviation_time = 0.0                  # time_deviation, s

    def command(self, tick: LawInputs, config: ControllerConfig) -> Command:
        yaw, yaw_initial, speed, now = tick.yaw, tick.yaw_initial, tick.speed, tick.now
        linear, angular = self.command_kept
        if not self.recovering:
            self.deviation = self.recover = 0.0
            if yaw == yaw_initial:
                linear, angular = speed, 0.0
                self.phase = STRAIGHT
            elif yaw > yaw_initial or (yaw < yaw_initial and linear > 0.0):
                self.deviation_time = now
                self.deviation = math.cos(yaw * (180.0 / math.pi)) * linear * now
                self.phase = DEVIATION
            self.recovering = self._unbalanced(config.thesis)
        if self.recovering:
            self.phase = RECOVERING
            turn = config.thesis.gain * linear if speed > 0.0 else -config.thesis.gain * linear
            elapsed = now - self.deviation_time
            if yaw < yaw_initial:
                self.recover = math.cos(-yaw * (180.0 / math.pi)) * linear * elapsed
                angular = turn
            elif yaw > yaw_initial:
                self.recover = math.cos(-yaw * (180.0 / math.pi)) * linear * elapsed
                angular = -turn
            else:
                self.deviation = self.recover = 0.0
                angular = 0.0
                self.recovering = False
                self.phase = STRAIGHT
            if self.recovering:
                self.recovering = self._unbalanced(config.thesis)
        self.command_kept = (linear, angular)
        return linear, angular

    def _unbalanced(self, gains: ThesisGains) -> bool:
        """The condition of Annex B's recovery loop: | |dist_deviation| - |dist_recover| | > tolerance (m)."""
        return abs(abs(self.deviation) - abs(self.recover)) > gains.tolerance


LAWS: Dict[str, Callable[[], ControlLaw]] = {"thesis": ThesisLaw, "pid": PidLaw, "line": LineLaw, "listing": ListingLaw}
