"""How far ahead of the nodes in the loop a flat-out simulator may run. ROS-free.

Stepping as fast as it can, the simulator would outrun the Python nodes it feeds: their outputs arrive late
in sim time, and a controller that sees its input as stale stops the robot (with an 0.2 s sensor timeout at
15x real time, a node that is descheduled for 14 ms of wall time is enough). So the simulator follows its
inputs: for each one it knows the sim time its newest message reflects (the arrival time for ``cmd_vel``,
which has no stamp; the header stamp for stamped topics such as ``euler_angles``, which carries the stamp of
the IMU message it was computed from), and it waits while any of them is more than ``max_lag`` behind.

Before sim time starts, the simulator waits (holding t = 0, see the node) until every followed topic has been
heard and its own topics have their subscribers, so that nothing runs before the graph is connected.

An input that stays silent for the whole wait is given up (a node that died or was never there must not slow
the run down) until its next message.
"""
from typing import Dict, List, Optional


class InputPacer:
    """The newest sim time (s) each followed input reflects, and which inputs are lagging behind."""

    def __init__(self, max_lag: float) -> None:
        """``max_lag``: sim seconds an input may be behind before the simulator waits; <= 0 never waits."""
        self.max_lag = max_lag
        self._latest: Dict[str, Optional[float]] = {}
        self.given_up: Dict[str, int] = {}   # times each input was given up, for the log

    def heard(self, name: str, sim_time: float) -> None:
        """A message of ``name`` that reflects ``sim_time`` (s). Out-of-order stamps never move it back."""
        latest = self._latest.get(name)
        self._latest[name] = sim_time if latest is None else max(latest, sim_time)

    def unheard(self, names: List[str]) -> List[str]:
        """Those of ``names`` never heard."""
        return [name for name in names if name not in self._latest]

    def lagging(self, now: float) -> List[str]:
        """The inputs more than ``max_lag`` behind sim time ``now`` (s); none when pacing is off."""
        if self.max_lag <= 0.0:
            return []
        return [name for name, latest in self._latest.items()
                if latest is not None and now - latest > self.max_lag]

    def give_up(self, names: List[str]) -> None:
        """Stop waiting for ``names`` until each is heard again."""
        for name in names:
            self._latest[name] = None
            self.given_up[name] = self.given_up.get(name, 0) + 1
