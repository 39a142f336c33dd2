"""The drive's speed on the terrain it meets (thesis 6.1: "changing the robot's speed depends on the type of
terrain"). ROS-free.

``~speed_policy constant`` (the default, the thesis's behaviour) drives at the drive's speed. ``terrain`` scales
it down, one law for every mode: each of five terrain measures x_i gives a factor

    f_i = 1 - (1 - min_speed / |speed|) * clamp((x_i - x_i_start) / (x_i_full - x_i_start), 0, 1)

(1 up to x_i_start: ground the robot holds well costs it no speed; min_speed / |speed| at x_i_full and
beyond), the commanded speed is ``speed`` times the smallest f_i, and it changes by at most ``speed_accel``
m/s^2. The measures, all from what control2 already has:

* climbing: the pitch against the direction of travel (REP-103: pitch positive nose down; uphill when driving
  forward is negative pitch), rad, against ``pitch_up_start`` / ``pitch_up_full``;
* descending: the same the other way, against ``pitch_down_start`` / ``pitch_down_full`` (separate limits: a
  slope machine brakes downhill on its grip, climbs on its power);
* roll, |rad|, against ``roll_start`` / ``roll_full``;
* slip: the side-slip estimate's |lateral_velocity| (control.slip; 0 while it is not valid), m/s, against
  ``slip_start`` / ``slip_full``;
* roughness: the RMS over ``roughness_window`` s of roll's and pitch's change over ``roughness_step`` s, rad,
  against ``roughness_start`` / ``roughness_full`` (the IMU's vibration: a rough track shakes the attitude
  from one instant to the next, a smooth slope does not). The changes are taken between orientations at least
  ``roughness_step`` apart, a longer gap's scaled down to that span, so that the measure means the same
  whatever the IMU's rate: between consecutive orientations, a 100 Hz IMU would see a quarter of a 25 Hz
  one's change for the same shaking.

A steady slope is a reason to slow only where the robot nears what it can hold: the roll and the descent start
well inside the tip-over guard's limits (control.tilt) and reach min_speed short of them, so that a guard stop
comes at a crawl. A climb is not, by default (its band begins at the Husky's ``~max_pitch``, where the guard
stops it): stopping on a climb pitches the robot forwards, away from tipping backwards, and a skid-steer crawling
up a steep climb loses its grip to any turn, its inner wheels turning slower than the ground goes by and
braking (docs/speed_policy.md). A machine that climbs on its power, not on its grip, sets a band below its limit.
Slowing on a slope it holds costs line mode accuracy too: its heading towards the line closes the offset at
speed x sin(heading), while the slope pushes at its own rate for longer.
"""
import math
from collections import deque
from dataclasses import dataclass
from typing import Deque, Optional, Tuple

from dynamic_drive.params import ParameterError, param

SPEED_POLICIES = ("constant", "terrain")
MEASURES = ("pitch_up", "pitch_down", "roll", "slip", "roughness")   # each has a _start and a _full parameter
# s by which an orientation may fall short of roughness_step after the last change's end and still end the
# next: stamps through floats lose nanoseconds, and at an IMU period equal to the step every orientation counts.
ROUGHNESS_SLACK = 1e-6


@dataclass(frozen=True)
class SpeedPolicyConfig:
    """control2's ``~speed_policy`` and the terrain law's parameters."""

    speed_policy: str = param("constant", "constant: the drive's speed throughout (the thesis's); terrain: scaled "
                                          "down with pitch, roll, slip and roughness (docs/speed_policy.md)",
                              choices=SPEED_POLICIES)
    min_speed: float = param(0.2, "terrain policy: the slowest it drives, m/s (not above the drive's speed); ours: "
                                  "a fifth of the Husky's 1.0 m/s cap, at which it still climbs location 3's "
                                  "steepest climb turning at +-0.3 rad/s (calibration --climb-turns)",
                             0.0, 5.0, min_exclusive=True)
    pitch_up_start: float = param(0.62, "terrain policy: climbing pitch (rad) up to which it keeps the drive's "
                                        "speed; ours: the Husky's ~max_pitch, where the guard stops it (a stop "
                                        "uphill pitches it away from tipping; crawling, a turn costs a skid-steer "
                                        "its climbing grip)", 0.0, 1.5)
    pitch_up_full: float = param(0.72, "terrain policy: climbing pitch (rad) at which it is down to min_speed; "
                                       "ours: past the Husky's guard, so a climb never slows it (lower both for a "
                                       "machine that climbs on its power)", 0.0, 1.5, min_exclusive=True)
    pitch_down_start: float = param(0.17, "terrain policy: descending pitch (rad) up to which it keeps the drive's "
                                          "speed; ours: 10 deg, where ground of friction 1 leaves cos - sin = 0.81 "
                                          "of level ground's braking grip", 0.0, 1.5)
    pitch_down_full: float = param(0.35, "terrain policy: descending pitch (rad) at which it is down to min_speed; "
                                         "ours: 20 deg, where that grip is down to 0.60", 0.0, 1.5,
                                   min_exclusive=True)
    roll_start: float = param(0.26, "terrain policy: |roll| (rad) up to which it keeps the drive's speed; ours: 15 "
                                    "deg, under half the Husky's tip-over guard ~max_roll 0.57", 0.0, 1.5)
    roll_full: float = param(0.52, "terrain policy: |roll| (rad) at which it is down to min_speed; ours: 30 deg, "
                                   "~max_roll less its hysteresis (a guard stop at a crawl)", 0.0, 1.5,
                             min_exclusive=True)
    slip_start: float = param(0.05, "terrain policy: estimated sideways speed (m/s) up to which it keeps the "
                                    "drive's speed; ours: 2.5 times the 0.02 m/s the estimate is held to, below "
                                    "which a slide is not told from its error", 0.0, 10.0)
    slip_full: float = param(0.2, "terrain policy: estimated sideways speed (m/s) at which it is down to "
                                  "min_speed; ours: a fifth of the Husky's 1.0 m/s cap, a slip angle of 11 deg: no "
                                  "longer a small slide", 0.0, 10.0, min_exclusive=True)
    roughness_start: float = param(0.0, "terrain policy: roughness (rad) up to which it keeps the drive's speed; "
                                         "ours: 0, any shaking above the IMU's noise is the ground's", 0.0, 1.0)
    roughness_full: float = param(0.02, "terrain policy: RMS change of roll and pitch over ~roughness_step (rad) at "
                                        "which it is down to min_speed; ours, a judgement (neither derived nor "
                                        "fitted): the attitude shaking at 0.5 rad/s RMS", 0.0, 1.0,
                                  min_exclusive=True)
    roughness_window: float = param(1.0, "terrain policy: the span the roughness is taken over, s; ours: a second, "
                                          "as ~slip_window", 0.1, 10.0)
    roughness_step: float = param(0.04, "terrain policy: the span each change of roll and pitch is taken over, "
                                        "whatever the IMU's rate, s; ours: the campaign's IMU period (25 Hz), so "
                                        "that its runs measure as before", 0.001, 1.0)
    speed_accel: float = param(0.5, "terrain policy: rate limit of the commanded speed, m/s^2; ours: a sixth of "
                                    "husky_control's 3.0: from 1.0 m/s to min_speed in 1.6 s, about the roughness "
                                    "window, so that the speed does not chase each reading", 0.0, 100.0,
                               min_exclusive=True)


def clamp01(value: float) -> float:
    return 0.0 if value <= 0.0 else 1.0 if value >= 1.0 else value


class TerrainSpeed:
    """The terrain law: feed it orientations (:meth:`on_attitude`); :meth:`speed` gives each tick's speed."""

    def __init__(self, config: SpeedPolicyConfig) -> None:
        bands = [(getattr(config, m + "_start"), getattr(config, m + "_full")) for m in MEASURES]
        for measure, (start, full) in zip(MEASURES, bands):
            if start >= full:
                raise ParameterError("parameter ~{0}_start = {1}: not below ~{0}_full = {2}; allowed: smaller than "
                                     "~{0}_full".format(measure, start, full))
        self.config = config
        self._bands = tuple((start, full - start) for start, full in bands)   # in MEASURES' order
        self._changes: Deque[Tuple[float, float]] = deque()   # (t, squared change of roll and pitch)
        self._last: Optional[Tuple[float, float, float]] = None   # (t s, roll, pitch rad): the changes' start
        self._last_time: Optional[float] = None   # s, the last orientation's
        self._commanded: Optional[float] = None   # m/s, the last speed given

    def reset(self) -> None:
        """A new drive starts from its speed."""
        self._commanded = None

    def check(self, speed: float) -> str:
        """Why this policy cannot drive at ``speed`` m/s ("" if it can)."""
        if self.config.speed_policy == "terrain" and speed != 0.0 and self.config.min_speed > abs(speed):
            return ("parameter ~min_speed = {} above the drive's speed {}: allowed: at most |speed|".format(
                self.config.min_speed, speed))
        return ""

    def on_attitude(self, roll: float, pitch: float, now: float) -> None:
        """An orientation (rad) at ``now`` (s); non-finite ones are ignored (and all under the constant policy,
        which has no use for the roughness), and so is one at the instant of the last: the same message again (a
        simulator holding its start republishes it) is no change of the ground's. The clock going back starts
        the window anew. A change is taken once ``roughness_step`` has passed since the last one's end (less
        ROUGHNESS_SLACK), scaled to that span when more has."""
        if self.config.speed_policy == "constant" or not (math.isfinite(roll) and math.isfinite(pitch)):
            return
        if now == self._last_time:
            return
        if self._last_time is not None and now < self._last_time:
            self._changes.clear()
            self._last = None
        self._last_time = now
        step = self.config.roughness_step
        if self._last is None:
            self._last = (now, roll, pitch)
        elif now - self._last[0] >= step - ROUGHNESS_SLACK:
            span = now - self._last[0]
            scale = step / span if span > step + ROUGHNESS_SLACK else 1.0
            d_roll, d_pitch = (roll - self._last[1]) * scale, (pitch - self._last[2]) * scale
            self._changes.append((now, d_roll * d_roll + d_pitch * d_pitch))
            self._last = (now, roll, pitch)
        while self._changes and self._changes[0][0] < now - self.config.roughness_window:
            self._changes.popleft()

    def roughness(self) -> float:
        """RMS change of roll and pitch over ``roughness_step`` within the window, rad."""
        if not self._changes:
            return 0.0
        return math.sqrt(sum(c for _, c in self._changes) / len(self._changes))

    def speed(self, speed: float, roll: float, pitch: float, lateral_slip: float, dt: float) -> float:
        """The commanded speed (m/s, the sign of ``speed``) for a drive at ``speed`` on this tick: ``roll``,
        ``pitch`` rad, ``lateral_slip`` m/s (0 when not known), ``dt`` s since the last tick."""
        cfg = self.config
        if cfg.speed_policy == "constant" or speed == 0.0:
            return speed
        direction = 1.0 if speed > 0.0 else -1.0
        climb = -pitch * direction   # nose up while driving forward: climbing
        floor = 1.0 - min(cfg.min_speed / abs(speed), 1.0)
        values = (max(climb, 0.0), max(-climb, 0.0), abs(roll), abs(lateral_slip), self.roughness())
        target = abs(speed) * min(1.0 - floor * clamp01((value - start) / span)
                                  for (start, span), value in zip(self._bands, values))
        if not math.isfinite(target):
            target = cfg.min_speed
        if self._commanded is not None and dt > 0.0:
            step = cfg.speed_accel * dt
            target = min(max(target, self._commanded - step), self._commanded + step)
        self._commanded = target
        return direction * target
