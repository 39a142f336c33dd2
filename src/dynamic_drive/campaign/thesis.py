"""The thesis's chapter 5 as data: its measured final positions (Tables 2-9), its speeds, and its formulas for
where a run should end (eqs. 4.4-4.8). ROS-free.

World frame (x, y) in m, yaw in rad. Speeds in m/s.
"""
import math
from typing import Dict, Optional, Tuple

from dynamic_drive.geometry import Line, along_line
from dynamic_drive.teleop import TELEOP

SPEEDS_EMPTY_WORLD = (0.11, 0.15, 0.25)        # location 1 (Tables 2 and 6)
SPEEDS_SLOPES = (0.8053, 1.0718, 1.5692)       # locations 2-4 (Tables 3-5 and 7-9)
CODE, TELEOP_COLUMN = "code", "teleop"         # the two columns of every table

# What the thesis ran where (chapter 5): the world, the robot, the speeds and the repeats of each cell.
THESIS_LOCATIONS: Dict[str, Tuple[str, str, Tuple[float, ...], int]] = {
    "location1": ("empty", "turtlebot3", SPEEDS_EMPTY_WORLD, 3),
    "location2": ("agriculture", "husky", SPEEDS_SLOPES, 2),
    "location3": ("inspection", "husky", SPEEDS_SLOPES, 2),
    "location4": ("inspection", "husky", SPEEDS_SLOPES, 2),
}

# The thesis's average start poses (Tables 2-5): location: {speed: {column: (x m, y m, yaw rad)}}.
THESIS_START: Dict[str, Dict[float, Dict[str, Line]]] = {
    "location1": {0.11: {CODE: (-0.000005, 0.000001, 0.000004), TELEOP_COLUMN: (-0.000005, 0.000001, 0.000004)},
                  0.15: {CODE: (-0.000005, 0.000001, 0.000004), TELEOP_COLUMN: (0.000005, 0.000001, 0.000008)},
                  0.25: {CODE: (-0.000005, 0.000001, 0.000004), TELEOP_COLUMN: (-0.000005, 0.000001, 0.000004)}},
    "location2": {0.8053: {CODE: (57.0039, 12.9984, 1.578652), TELEOP_COLUMN: (57.0039, 12.9984, 1.578622)},
                  1.0718: {CODE: (57.0039, 12.9986, 1.578632), TELEOP_COLUMN: (57.0039, 12.9983, 1.578634)},
                  1.5692: {CODE: (57.0039, 12.9985, 1.578628), TELEOP_COLUMN: (57.0039, 12.9985, 1.578647)}},
    "location3": {0.8053: {CODE: (15.9836, -10.4949, -0.059591), TELEOP_COLUMN: (15.9740, -10.4594, 0.008033)},
                  1.0718: {CODE: (15.9762, -10.4630, -0.072311), TELEOP_COLUMN: (15.9803, -10.4619, 0.004628)},
                  1.5692: {CODE: (15.9832, -10.4630, -0.068076), TELEOP_COLUMN: (15.9728, -10.4158, 0.005785)}},
    "location4": {0.8053: {CODE: (-23.0718, -27.4949, 0.088506), TELEOP_COLUMN: (-23.0549, -27.5011, 0.014949)},
                  1.0718: {CODE: (-23.0142, -27.5092, 0.042036), TELEOP_COLUMN: (-23.0724, -27.4949, 0.029483)},
                  1.5692: {CODE: (-23.1077, -27.5038, 0.039488), TELEOP_COLUMN: (-23.0670, -27.5017, 0.030777)}},
}
# Table 6's "y expected" (location 1): the thesis's own prediction of each final y.
THESIS_Y_EXPECTED = {0.11: {CODE: 0.0114602, TELEOP_COLUMN: 0.0114602}, 0.15: {CODE: 0.011663, TELEOP_COLUMN: 0.022980},
                     0.25: {CODE: 0.011527, TELEOP_COLUMN: 0.011484}}
LOCATION1_RUN = 50.0   # m: "approximately 50 meters"; Table 6 gives no x final

# The thesis's average measurements (Tables 2-9) to print next to ours. Speeds in m/s.
THESIS_FINAL: Dict[str, Dict[float, Dict[str, Tuple[Optional[float], float]]]] = {
    # location: {speed: {column: (x, y)}}; None where the table gives no value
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


def column_of(mode: str) -> str:
    """The table column a run's mode stands for: Teleop's, else Code's (our modes ran from its pose)."""
    return TELEOP_COLUMN if mode == TELEOP else CODE


def thesis_along(location: str, speed: float, column: str) -> float:
    """How far along its start line (m, signed: negative in reverse) the thesis's final of a cell lies."""
    final = THESIS_FINAL[location][speed][column]
    start = THESIS_START[location][speed][column]
    x = final[0] if final[0] is not None else start[0] + LOCATION1_RUN
    return along_line(x, final[1], start)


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


