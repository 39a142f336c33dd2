"""The thesis's chapter 5 as data: its measured final positions (Tables 2-9), its speeds, and its formulas for
where a run should end (eqs. 4.4-4.8). ROS-free.

World frame (x, y) in m, yaw in rad. Speeds in m/s.
"""
import math
from typing import Dict, Optional, Tuple

from dynamic_drive.geometry import Line

SPEEDS_EMPTY_WORLD = (0.11, 0.15, 0.25)        # location 1 (Tables 2 and 6)
SPEEDS_SLOPES = (0.8053, 1.0718, 1.5692)       # locations 2-4 (Tables 3-5 and 7-9)

# The thesis's average measurements (Tables 2-9) to print next to ours. Speeds in m/s.
THESIS_FINAL: Dict[str, Dict[float, Dict[str, Tuple[Optional[float], float]]]] = {
    # location: {speed: {"code": (x, y), "teleop": (x, y)}}; None where the table gives no value
    "location1": {0.11: {"code": (None, -0.0106694), "teleop": (None, 10.07538)},
                  0.15: {"code": (None, 0.047632), "teleop": (None, 7.013503)},
                  0.25: {"code": (None, 0.1571106), "teleop": (None, 3.650052)}},
    "location2": {0.8053: {"code": (58.2942, 90.5890), "teleop": (57.8994, 90.1814)},
                  1.0718: {"code": (58.2614, 90.4875), "teleop": (57.3758, 90.3627)},
                  1.5692: {"code": (56.7408, 90.5192), "teleop": (57.3790, 90.1819)}},
    "location3": {0.8053: {"code": (-24.6379, -6.8446), "teleop": (-26.1948, -10.2306)},
                  1.0718: {"code": (-25.8931, -6.8523), "teleop": (-25.4987, -10.2604)},
                  1.5692: {"code": (-25.2574, -6.8496), "teleop": (-21.9918, -12.3971)}},
    "location4": {0.8053: {"code": (16.0029, -23.3563), "teleop": (15.0731, -28.1254)},
                  1.0718: {"code": (16.7241, -25.2528), "teleop": (15.9400, -27.8872)},
                  1.5692: {"code": (16.5101, -25.3098), "teleop": (16.8976, -28.0113)}},
}
# location: (table of initial positions, table of final positions)
THESIS_TABLE: Dict[str, Tuple[int, int]] = {"location1": (2, 6), "location2": (3, 7), "location3": (4, 8),
                                            "location4": (5, 9)}


def expected_by_line_equation(start: Line, final_x: float,
                              final_y: float) -> Tuple[float, float]:
    """Thesis eqs. 4.4-4.6: the point of y = m x + b (m = tan yaw0, b = y0 - m x0) at the final x.

    The thesis's form breaks down when the line runs along y (yaw0 near +-pi/2, location 2: m -> inf); there
    the final y is kept and x is taken on the line (x = (y - b) / m), which is the same line.
    """
    x0, y0, yaw0 = start
    if abs(math.cos(yaw0)) > abs(math.sin(yaw0)):
        m = math.tan(yaw0)
        return final_x, m * final_x + (y0 - m * x0)
    inverse_slope = math.cos(yaw0) / math.sin(yaw0)
    return x0 + (final_y - y0) * inverse_slope, final_y


def expected_by_dead_reckoning(start: Line, speed: float, seconds: float) -> Tuple[float, float]:
    """Thesis eqs. 4.7-4.8 (with the angle in radians): x0 + cos(yaw0) v t, y0 + sin(yaw0) v t."""
    x0, y0, yaw0 = start
    return x0 + math.cos(yaw0) * speed * seconds, y0 + math.sin(yaw0) * speed * seconds


