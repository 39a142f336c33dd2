"""The simulator's ``~trajectory_file``: a run's ground truth as the campaign reads it. ROS-free.

CSV with a header ``t,x,y,yaw``; the first row is the start pose with ``t`` = nan, then one row per ground-truth
sample (s; m and rad in the world frame), numbers written with ``repr`` (they read back exactly), and last a
comment line ``# ended: <how>``, one of :data:`RUN_ENDINGS` (pandas and numpy read the file with ``comment="#"``).
Written complete or not at all."""
import math
from typing import List, Optional, Sequence, Tuple

from dynamic_drive.files import atomic_write

Sample = Tuple[float, float, float, float]   # t s, x m, y m, yaw rad
HEADER = "t,x,y,yaw"
ENDED = "# ended: "

# How a run ended: it ran to ~duration, or ~end_settle after ~end_distance along its start line, or after the
# driving node's stop for one of ~end_on_stop's reasons; the robot left the world's map; the node was shut down.
DURATION, END_DISTANCE, DRIVE_ENDED, LEFT_TERRAIN, SHUT_DOWN = (
    "duration", "end_distance", "drive_ended", "left_terrain", "shut_down")
RUN_ENDINGS = (DURATION, END_DISTANCE, DRIVE_ENDED, LEFT_TERRAIN, SHUT_DOWN)


def write_trajectory(path: str, start: Tuple[float, float, float], samples: Sequence[Sample],
                     ending: str) -> None:
    """``start`` (x, y, yaw), the samples and ``ending`` (one of RUN_ENDINGS), to ``path``."""
    if ending not in RUN_ENDINGS:
        raise ValueError("unknown run ending {!r}; allowed: one of {}".format(ending, ", ".join(RUN_ENDINGS)))
    with atomic_write(path) as handle:
        handle.write(HEADER + "\n")
        handle.write("nan,{!r},{!r},{!r}\n".format(*start))
        for row in samples:
            handle.write(",".join(repr(v) for v in row) + "\n")
        handle.write(ENDED + ending + "\n")


def read_run_ending(path: str) -> Optional[str]:
    """How the run of a trajectory file ended (one of RUN_ENDINGS), None if the file does not say."""
    ending = None
    with open(path) as handle:
        for line in handle:
            if line.startswith(ENDED):
                ending = line[len(ENDED):].strip()
    return ending


def read_trajectory(path: str) -> Tuple[List[Sample], Optional[Tuple[float, float, float]]]:
    """(samples, start pose or None) of a trajectory file; ValueError on a file that is not one."""
    samples: List[Sample] = []
    start = None
    with open(path) as handle:
        if handle.readline().strip() != HEADER:
            raise ValueError("{}: not a trajectory file (no {} header)".format(path, HEADER))
        for line in handle:
            if line.startswith("#"):
                continue
            t, x, y, yaw = (float(v) for v in line.split(","))
            if start is None and math.isnan(t):
                start = (x, y, yaw)
            else:
                samples.append((t, x, y, yaw))
    return samples, start
