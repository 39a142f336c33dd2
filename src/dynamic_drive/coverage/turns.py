"""The turns between two swaths that a skid-steer or tracked robot can drive: a pivot in place, a U-turn, a
K-turn (forward arc, reverse, forward arc) where the swaths are closer than twice the turning radius, and a
shuttle (on, then reverse along the next swath, never crossing the fall line). ROS-free; m and rad in the
swaths' own frame: the swath just driven runs along +x or -x, the next one is ``offset`` m to its left (+y) or
right (-y)."""
import math
from typing import List, NamedTuple, Tuple

Point = Tuple[float, float]

PIVOT, U_TURN, K_TURN, SHUTTLE = "pivot", "u_turn", "k_turn", "shuttle"
ARC_STEP = 0.2            # m between the points of an arc
SHUTTLE_ANGLE = 0.5       # rad: the heading off the swaths while a shuttle reverses across to the next one (ours)


class Leg(NamedTuple):
    """One stretch of a turn driven in one direction: its points in order, and whether it is driven in reverse."""

    points: List[Point]
    reverse: bool


def _arc(centre: Point, radius: float, start: float, end: float) -> List[Point]:
    """Points of a circle's arc from angle ``start`` to ``end`` (rad), both included."""
    steps = max(2, int(math.ceil(abs(end - start) * radius / ARC_STEP)) + 1)
    return [(centre[0] + radius * math.cos(start + (end - start) * k / (steps - 1)),
             centre[1] + radius * math.sin(start + (end - start) * k / (steps - 1))) for k in range(steps)]


def turn_legs(kind: str, end: Point, heading_sign: float, start: Point, radius: float) -> List[Leg]:
    """The legs of a turn of ``kind`` from the end of a swath driven towards ``heading_sign`` x (+1 or -1) to the
    start of the next, driven the other way (a shuttle: the same way, in reverse). ``radius``: the robot's
    smallest turning radius while moving (m; a U-turn's is half the offset, at least this)."""
    (xe, ye), (xb, yb) = end, start
    offset = yb - ye
    side = 1.0 if offset >= 0.0 else -1.0
    if kind == SHUTTLE:
        # On past the end by the run a SHUTTLE_ANGLE diagonal needs, then in reverse across onto the next swath.
        run = abs(offset) / math.tan(SHUTTLE_ANGLE)
        far = (xe + heading_sign * run, ye)
        return [Leg([end, far], False), Leg([far, (xe, yb)], True)]
    # The turn starts where the further-out of the two swath ends is.
    x_turn = max(xe, xb) if heading_sign > 0 else min(xe, xb)
    lead_in = [end, (x_turn, ye)] if x_turn != xe else [end]
    lead_out = [(xb, yb)] if x_turn != xb else []
    if kind == PIVOT:
        return [Leg(lead_in + [(x_turn, yb)] + lead_out, False)]
    if kind == U_TURN:
        r = abs(offset) / 2.0
        centre = (x_turn, ye + side * r)
        # From the swath's end round the far side of the circle to the next swath's line.
        begin = -side * math.pi / 2.0
        finish = begin + side * math.pi if heading_sign > 0 else begin - side * math.pi
        return [Leg(lead_in + _arc(centre, r, begin, finish)[1:] + lead_out, False)]
    if kind == K_TURN:
        r = radius
        # Forward a quarter circle towards the next swath, reverse along y, forward a quarter circle onto it.
        c1 = (x_turn, ye + side * r)
        a0 = -side * math.pi / 2.0
        a1 = a0 + side * heading_sign * math.pi / 2.0
        first = _arc(c1, r, a0, a1)
        c2 = (x_turn, yb - side * r)
        b0 = a1
        b1 = b0 + side * heading_sign * math.pi / 2.0
        second = _arc(c2, r, b0, b1)
        return [Leg(lead_in + first[1:], False), Leg([first[-1], second[0]], True), Leg(second + lead_out, False)]
    raise ValueError("unknown turn {!r}".format(kind))


def fits_u_turn(offset: float, radius: float) -> bool:
    """Whether a U-turn joins swaths ``offset`` m apart at a radius of at least ``radius``."""
    return abs(offset) >= 2.0 * radius
