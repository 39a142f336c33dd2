"""The tip-over guard: a drive stops when the robot tilts past what it can hold, and does not start (or, with
autostart, resume) until it is back inside by a hysteresis. ROS-free.

Roll and pitch (rad) are the IMU's, in base_link (REP-103: roll positive with the left side up, pitch positive
nose down). The defaults are the Husky's: two thirds of the angle at which its centre of mass passes over the
wheels' contact line (simulation.robots.tilt_limits; docs/reliability.md gives every robot's).
"""
import math
from dataclasses import dataclass
from typing import Optional

from dynamic_drive.params import ParameterError, param


@dataclass(frozen=True)
class TiltConfig:
    """The tip-over guard's parameters (control2's ``~max_roll`` ...)."""

    max_roll: float = param(0.57, "stop the drive (stop reason tilt) when |roll| exceeds this, rad; default: the "
                                  "Husky's, two thirds of its static tip-over roll (docs/reliability.md)",
                            0.0, math.pi / 2, min_exclusive=True)
    max_pitch: float = param(0.62, "stop the drive (stop reason tilt) when |pitch| exceeds this, rad; default: the "
                                   "Husky's, two thirds of its static tip-over pitch", 0.0, math.pi / 2,
                             min_exclusive=True)
    tilt_hysteresis: float = param(0.05, "rad by which |roll| and |pitch| must be back under their limits before "
                                         "a drive may start again", 0.0, 0.5)


class TiltGuard:
    """Latched: tilted from the first orientation beyond a limit until one inside both limits by the hysteresis."""

    def __init__(self, config: TiltConfig) -> None:
        if config.tilt_hysteresis >= min(config.max_roll, config.max_pitch):
            raise ParameterError("parameter ~tilt_hysteresis = {}: not below ~max_roll and ~max_pitch; allowed: "
                             "smaller than both".format(config.tilt_hysteresis))
        self.config = config
        self.tilted = False
        self.roll: Optional[float] = None   # rad, the last orientation seen
        self.pitch: Optional[float] = None

    def update(self, roll: float, pitch: float) -> bool:
        """The guard after an orientation (rad; a non-finite one changes nothing); True while tilted."""
        if not (math.isfinite(roll) and math.isfinite(pitch)):
            return self.tilted
        cfg = self.config
        self.roll, self.pitch = roll, pitch
        if abs(roll) > cfg.max_roll or abs(pitch) > cfg.max_pitch:
            self.tilted = True
        elif (abs(roll) < cfg.max_roll - cfg.tilt_hysteresis
              and abs(pitch) < cfg.max_pitch - cfg.tilt_hysteresis):
            self.tilted = False
        return self.tilted

    def describe(self) -> str:
        """The tilt now, for a refusal or a log line."""
        if self.roll is None or self.pitch is None:
            return "no orientation yet"
        return "roll {:.3f} rad, pitch {:.3f} rad (limits {:.3f}, {:.3f})".format(
            self.roll, self.pitch, self.config.max_roll, self.config.max_pitch)
