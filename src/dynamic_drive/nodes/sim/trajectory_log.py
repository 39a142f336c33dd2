"""``~trajectory_file``: the ground truth kept through the run, written with the start pose and how the run ended
when it ends (:mod:`~dynamic_drive.simulation.trajectory_file`)."""
from typing import List, Tuple

from dynamic_drive.simulation.trajectory_file import Sample, write_trajectory


class TrajectoryLog:
    """The ground truth (t, x, y, yaw in the world frame; s, m, rad) at the odometry's instants."""

    def __init__(self, path: str, start: Tuple[float, float, float]) -> None:
        self.path, self.start = path, start
        self.samples: List[Sample] = []

    def record(self, now: float, x: float, y: float, yaw: float) -> None:
        """A sample, unless one of this instant is there (the start's hold republishes t = 0)."""
        if not self.samples or now > self.samples[-1][0]:
            self.samples.append((now, x, y, yaw))

    def write(self, ending: str) -> None:
        """The file, complete, with ``ending`` (how the run ended: trajectory_file.RUN_ENDINGS)."""
        write_trajectory(self.path, self.start, self.samples, ending)
