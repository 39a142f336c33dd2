"""The coverage planner's parameters: one declaration each (name, default, meaning, range), from which the
coverage node's ~params and the docs' table derive."""
from dataclasses import dataclass

from dynamic_drive.params import param

DIRECTIONS = ("contour", "fall_line", "fixed", "optimal")
PATTERNS = ("boustrophedon", "snake")
TURNS = ("auto", "pivot", "u_turn", "k_turn", "shuttle")


@dataclass(frozen=True)
class CoverageConfig:
    """How a field is cut into swaths and turns (lengths in m of the field's frame, angles in rad)."""

    tool_width: float = param(1.57, "the tool's cutting width on the ground, m; ours: Table 1's width of the "
                                    "LV400 Pro, the widest its front tool can cut: set your tool's",
                              0.0, 100.0, min_exclusive=True)
    overlap: float = param(0.1, "share of the tool's width each swath overlaps the last (the pose's error and "
                                "the drift on a cross slope eat into it)", 0.0, 0.9)
    headland_width: float = param(-1.0, "width of the band along the boundary and round the holes where the "
                                         "robot turns, m, covered by passes round it; negative: as many tool "
                                         "widths as headland_passes", -1.0, 1000.0)
    headland_passes: int = param(2, "passes round the boundary (and each hole) when headland_width is negative",
                                 0, 20)
    direction: str = param("contour", "swath direction: contour (across the fall line: a tracked slope mower's), "
                                      "fall_line (up and down), fixed (~angle), optimal (least cost, docs/"
                                      "coverage.md)", choices=DIRECTIONS)
    angle: float = param(0.0, "fixed direction: the swaths' heading in the field's frame, rad (REP-103)",
                         -6.3, 6.3)
    pattern: str = param("boustrophedon", "order of the swaths: boustrophedon (each next to the last) or snake "
                                          "(every skip + 1-th first, then back through the rest: wider turns)",
                         choices=PATTERNS)
    skip: int = param(1, "snake: swaths skipped between two driven one after the other", 1, 10)
    turn: str = param("auto", "turn at a swath's end: auto (a U-turn where it fits, else a K-turn; a shuttle on "
                              "ground steeper than shuttle_slope), pivot (in place), u_turn, k_turn, shuttle "
                              "(reverse along the next swath)", choices=TURNS)
    min_turn_radius: float = param(0.0, "the smallest radius the robot turns at while moving, m (0: a "
                                        "skid-steer or tracked robot that pivots)", 0.0, 100.0)
    shuttle_slope: float = param(0.35, "auto turns: ground steeper than this (rad) is driven in shuttles, "
                                       "never turned on (a turn crosses the fall line)", 0.0, 1.6)
    swath_speed: float = param(0.5, "speed along a swath, m/s", 0.0, 5.0, min_exclusive=True)
    turn_speed: float = param(0.3, "speed in turns and headland transits, m/s", 0.0, 5.0, min_exclusive=True)
    max_roll: float = param(0.57, "hard limit of |roll| along a swath and a turn, rad (default: control2's "
                                  "~max_roll, the Husky's tip-over guard)", 0.0, 1.6, min_exclusive=True)
    max_pitch: float = param(0.62, "hard limit of |pitch| along a swath and a turn, rad (default: control2's "
                                   "~max_pitch)", 0.0, 1.6, min_exclusive=True)
    turn_cost: float = param(10.0, "optimal direction: a turn's cost, in metres of driving", 0.0, 1e6)
    roll_cost: float = param(20.0, "optimal direction: cost of driving 1 m at the roll limit, in metres (grows "
                                   "with (roll / max_roll)^2)", 0.0, 1e6)
    climb_cost: float = param(5.0, "optimal direction: cost of climbing 1 m, in metres of driving", 0.0, 1e6)
    sample_step: float = param(1.0, "along a swath, m between the points its slope is checked at", 0.05, 100.0)
