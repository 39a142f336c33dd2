"""Whether a coverage mission may drive on its GNSS fixes: the last fix at least ``min_fix`` good and not older
than ``max_age``. ROS-free; time (s) passed in; statuses as sensor_msgs/NavSatStatus's."""
from typing import Optional

# sensor_msgs/NavSatStatus: NO_FIX -1, FIX 0, SBAS_FIX 1, GBAS_FIX 2 (an RTK solution, as the simulator's
# receivers and most drivers report it).
FIX_LEVELS = {"none": None, "fix": 0, "sbas": 1, "gbas": 2}


class FixGate:
    """The last fix's status and arrival; ``ok`` when a mission may drive."""

    def __init__(self, min_fix: str, max_age: float) -> None:
        if min_fix not in FIX_LEVELS:
            raise ValueError("min_fix {!r}: one of {}".format(min_fix, ", ".join(FIX_LEVELS)))
        self.required: Optional[int] = FIX_LEVELS[min_fix]
        self.max_age = max_age
        self.status: Optional[int] = None
        self.arrival: Optional[float] = None

    def on_fix(self, status: int, now: float) -> None:
        self.status, self.arrival = status, now

    def ok(self, now: float) -> bool:
        """Whether the fixes allow driving at ``now``: always without a requirement."""
        if self.required is None:
            return True
        return (self.status is not None and self.arrival is not None and self.status >= self.required
                and 0.0 <= now - self.arrival <= self.max_age)

    def describe(self, now: float) -> str:
        """Why not, in words."""
        if self.status is None or self.arrival is None:
            return "no GNSS fix yet"
        if now - self.arrival > self.max_age:
            return "no GNSS fix for {:.1f} s".format(now - self.arrival)
        return "GNSS fix status {} below the required {}".format(self.status, self.required)
