"""The simulator's ``~trajectory_file``: a run's ground truth as the campaign reads it. ROS-free.

CSV with a header ``t,x,y,yaw``; the first row is the start pose with ``t`` = nan, then one row per ground-truth
sample (s; m and rad in the world frame), numbers written with ``repr`` (they read back exactly). Written
complete or not at all."""
import math
from typing import List, Optional, Sequence, Tuple

from dynamic_drive.files import atomic_write

Sample = Tuple[float, float, float, float]   # t s, x m, y m, yaw rad
HEADER = "t,x,y,yaw"


def write_trajectory(path: str, start: Tuple[float, float, float], samples: Sequence[Sample]) -> None:
    """``start`` (x, y, yaw) and the samples, to ``path``."""
    with atomic_write(path) as handle:
        handle.write(HEADER + "\n")
        handle.write("nan,{!r},{!r},{!r}\n".format(*start))
        for row in samples:
            handle.write(",".join(repr(v) for v in row) + "\n")


def read_trajectory(path: str) -> Tuple[List[Sample], Optional[Tuple[float, float, float]]]:
    """(samples, start pose or None) of a trajectory file; ValueError on a file that is not one."""
    samples: List[Sample] = []
    start = None
    with open(path) as handle:
        if handle.readline().strip() != HEADER:
            raise ValueError("{}: not a trajectory file (no {} header)".format(path, HEADER))
        for line in handle:
            t, x, y, yaw = (float(v) for v in line.split(","))
            if start is None and math.isnan(t):
                start = (x, y, yaw)
            else:
                samples.append((t, x, y, yaw))
    return samples, start
