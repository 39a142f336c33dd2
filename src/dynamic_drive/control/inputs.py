"""The latest of each input control2's core has (orientation from euler_angles, position from odometry), when
each arrived, and whether it is fresh. ROS-free; time (s) is passed in."""
from typing import Dict, Optional, Tuple

from dynamic_drive.geometry import is_finite

EULER_ANGLES, ODOM, FIX = "euler_angles", "odom", "fix"   # the inputs, by the topic they come on

# Longest gap (s) between ticks that is integrated; a longer one (paused sim, suspended laptop) is skipped.
MAX_STEP = 1.0


class LatestInputs:
    """The newest finite value of each input; a NaN/inf one is counted in ``rejected`` and ignored."""

    def __init__(self) -> None:
        self.euler: Optional[Tuple[float, float, float]] = None   # (roll, pitch, yaw), rad
        self.odom_xy: Optional[Tuple[float, float]] = None         # m, odom frame
        self.odom_yaw: Optional[float] = None                      # rad, odom frame, if odometry has one
        self.arrived: Dict[str, Optional[float]] = {EULER_ANGLES: None, ODOM: None}   # s (FIX: with gnss)
        self.rejected = 0

    def on_euler(self, roll: float, pitch: float, yaw: float, now: float) -> None:
        if not is_finite(roll, pitch, yaw):
            self.rejected += 1
            return
        self.euler = (roll, pitch, yaw)
        self.arrived[EULER_ANGLES] = now

    def on_odom(self, x: float, y: float, now: float, yaw: Optional[float]) -> None:
        if not is_finite(x, y) or (yaw is not None and not is_finite(yaw)):
            self.rejected += 1
            return
        self.odom_xy = (x, y)
        self.odom_yaw = yaw
        self.arrived[ODOM] = now

    def fresh(self, name: str, now: float, timeout: float) -> bool:
        """Whether input ``name`` arrived within ``timeout`` s before ``now`` (not "after" it: see forget)."""
        arrived = self.arrived[name]
        return arrived is not None and 0.0 <= now - arrived <= timeout

    def ages(self, now: float) -> Dict[str, Optional[float]]:
        """How old each input is at ``now``, s (None: never arrived, or forgotten)."""
        return {name: (None if arrived is None else now - arrived) for name, arrived in self.arrived.items()}

    def forget_arrivals(self) -> None:
        """The clock went backwards (bag loop, sim reset): what arrived "later" than now is stale; wait for new."""
        for name in self.arrived:
            self.arrived[name] = None


class TickClock:
    """The controller's ticks on the node's clock (s): the step since the last one, and the clock going back."""

    def __init__(self) -> None:
        self.last: Optional[float] = None
        self.jumps_back = 0

    def reset(self) -> None:
        """A new line: the next tick has no step before it."""
        self.last = None

    def tick(self, now: float) -> Tuple[float, bool]:
        """(the step to integrate, s: 0 at the first tick, after a jump back or a gap over MAX_STEP; whether the
        clock went back since the last tick)."""
        went_back = self.last is not None and now < self.last
        if went_back:
            self.jumps_back += 1
            self.last = None
        dt = 0.0 if self.last is None else now - self.last
        self.last = now
        return (0.0 if dt > MAX_STEP else dt), went_back
