"""Side-slip estimation: how fast the base moves sideways, its slip angle and its longitudinal slip, from what a
robot has. ROS-free.

With GNSS (control2 ``~pose_source gnss``): the base's ground velocity is the displacement of the base between
accepted fixes (the antenna's lever arm removed with the IMU's attitude, control.gnss_pose) over about
``~slip_window``, resolved along the IMU's mean heading over that span: forward and to the left (REP-103). The
wheels' speed is odometry's path over the same span. Then

* ``lateral_velocity`` = ground velocity to the left, m/s;
* ``slip_angle`` = atan2(lateral, |forward ground velocity|), rad, left positive in either direction of travel
  (0 below MIN_SPEED: undefined when standing);
* ``longitudinal_slip`` = (wheel speed - forward ground speed) / wheel speed (0 below MIN_SPEED): positive when
  the wheels spin faster than the robot goes.

Without GNSS nothing here can see the ground: wheel odometry moves with the wheels, and the IMU's
accelerometer, integrated over the seconds a slip lasts, drifts by its bias and by gravity leaking through every
error of the attitude on a slope, more than the slip it would measure. The estimate is then published with
``valid`` false and ``source`` "odometry".
"""
import math
from collections import deque
from dataclasses import dataclass
from typing import Deque, NamedTuple, Optional, Tuple

from dynamic_drive.geometry import angle_diff
from dynamic_drive.params import param

MIN_SPEED = 0.05   # m/s of ground speed below which the slip angle and ratio are undefined (given as 0)


@dataclass(frozen=True)
class SlipConfig:
    """Side-slip estimate parameters (control2's ``~slip_window`` ...)."""

    slip_window: float = param(1.0, "span of accepted fixes the slip estimate differences over, s (RTK's 1 cm "
                                    "over 1 s: about 0.014 m/s of noise)", 0.1, 10.0)
    slip_warn: float = param(0.1, "/diagnostics warns while the estimated sideways speed exceeds this, m/s",
                             0.0, 10.0, min_exclusive=True)


class SlipEstimate(NamedTuple):
    """One estimate (dynamic_drive/SlipEstimate's fields but the header)."""

    lateral_velocity: float    # m/s, to the left of the base
    slip_angle: float          # rad
    longitudinal_slip: float   # (wheel - ground) / wheel speed
    source: str                # "gnss" or "odometry"
    valid: bool
    # s: the instant the estimate describes, the middle of the span of fixes it is the mean over (NaN if not
    # valid): a mean velocity over a span is that of its middle, not of its end
    stamp: float = math.nan
    forward_velocity: float = math.nan   # m/s, the ground velocity along the base's heading, signed (NaN: unknown)
    wheel_speed: float = math.nan        # m/s, odometry's path over the same span, unsigned (NaN: unknown)


NOT_OBSERVABLE = SlipEstimate(0.0, 0.0, 0.0, "odometry", False)


class _Sample(NamedTuple):
    stamp: float                                  # s, the fix's
    east: float                                   # m, the base, in the GNSS pose's ENU frame
    north: float
    yaw: float                                    # rad, the IMU's heading then
    odom: Optional[Tuple[float, float]]           # odometry's (x, y) then, m


class SlipEstimator:
    """Feed it each accepted fix's base position (:meth:`on_fix`); :meth:`estimate` gives the slip now."""

    def __init__(self, config: SlipConfig) -> None:
        self.config = config
        self._samples: Deque[_Sample] = deque()

    def reset(self) -> None:
        """A new GNSS frame (a new drive, or the clock went back): the old positions are in another frame."""
        self._samples.clear()

    def on_fix(self, stamp: float, east: float, north: float, yaw: float,
               odom: Optional[Tuple[float, float]]) -> None:
        """An accepted fix: the base at (east, north) m at ``stamp`` s, the IMU's heading ``yaw`` rad, odometry's
        (x, y) m then (None if unknown). Non-finite values and stamps not after the last are ignored."""
        values = (stamp, east, north, yaw) + (odom if odom is not None else ())
        if not all(math.isfinite(v) for v in values):
            return
        if self._samples and stamp <= self._samples[-1].stamp:
            return
        self._samples.append(_Sample(stamp, east, north, yaw, odom))
        # Only the fixes of the last slip_window are ever used: the oldest of them begins the estimate's span.
        while self._samples[0].stamp < stamp - self.config.slip_window:
            self._samples.popleft()

    def estimate(self, now: float, max_age: float) -> SlipEstimate:
        """The slip over the last ``slip_window`` of fixes; valid only when the newest is at most ``max_age`` s
        old at ``now`` and the fixes span at least half the window."""
        if not self._samples:
            return SlipEstimate(0.0, 0.0, 0.0, "gnss", False)
        first, last = self._samples[0], self._samples[-1]
        span = last.stamp - first.stamp
        if span < 0.5 * self.config.slip_window or now - last.stamp > max_age:
            return SlipEstimate(0.0, 0.0, 0.0, "gnss", False)
        heading = first.yaw + 0.5 * angle_diff(last.yaw, first.yaw)
        de, dn = last.east - first.east, last.north - first.north
        forward = (de * math.cos(heading) + dn * math.sin(heading)) / span
        lateral = (-de * math.sin(heading) + dn * math.cos(heading)) / span
        ground = math.hypot(forward, lateral)
        angle = math.atan2(lateral, abs(forward)) if ground >= MIN_SPEED else 0.0
        ratio, wheel = 0.0, math.nan
        if first.odom is not None and last.odom is not None:
            wheel = math.hypot(last.odom[0] - first.odom[0], last.odom[1] - first.odom[1]) / span
            if wheel >= MIN_SPEED:
                ratio = (wheel - abs(forward)) / wheel
        return SlipEstimate(lateral, angle, ratio, "gnss", True, first.stamp + 0.5 * span, forward, wheel)
