"""A plan as control2 drives it: a list of moves, each a straight line (an AB line goal in line mode, at the
segment's signed speed) or a turn in place to a heading (a PIVOT goal) where the next line starts more than
``align`` off the robot's heading. ROS-free; m and rad in the plan's frame (odom)."""
import math
from typing import List, NamedTuple, Sequence, Tuple

from dynamic_drive.coverage.planner import HEADLAND, SWATH, Plan
from dynamic_drive.geometry import angle_diff

Point2 = Tuple[float, float]
PIVOT_MOVE, LINE_MOVE = "pivot", "line"
LEG_TURN = 0.35      # rad: a curved segment is cut into straight legs where its heading has turned this far
LEG_LENGTH = 2.0     # m: or where a leg has grown this long
ALIGN = 0.4          # rad: a line starting further off the robot's heading is preceded by a pivot onto it
MIN_LINE = 0.05      # m: a shorter line is not driven


class Move(NamedTuple):
    """One goal for control2: a pivot to ``heading``, or a line from ``a`` to ``b`` at ``speed`` (m/s,
    negative: in reverse); ``segment``: the plan's segment it belongs to; ``cutting``: the tool cuts."""

    kind: str
    segment: int
    heading: float = 0.0
    a: Point2 = (0.0, 0.0)
    b: Point2 = (0.0, 0.0)
    speed: float = 0.0
    cutting: bool = False

    @property
    def length(self) -> float:
        return math.dist(self.a, self.b) if self.kind == LINE_MOVE else 0.0


def legs(points: Sequence[Point2]) -> List[Point2]:
    """A polyline's waypoints where it has turned LEG_TURN or run LEG_LENGTH since the last (ends kept)."""
    if len(points) <= 2:
        return list(points)
    kept = [points[0]]
    start_heading = math.atan2(points[1][1] - points[0][1], points[1][0] - points[0][0])
    run = 0.0
    for a, b in zip(points, points[1:]):
        if a == b:
            continue
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        run += math.dist(a, b)
        if abs(angle_diff(heading, start_heading)) >= LEG_TURN or run >= LEG_LENGTH:
            kept.append(a if kept[-1] != a else b)
            start_heading, run = heading, 0.0
    if kept[-1] != points[-1]:
        kept.append(points[-1])
    return kept


def moves(plan: Plan, position: Point2, heading: float, first_segment: int = 0) -> List[Move]:
    """The moves of the plan's segments from ``first_segment`` on, for a robot at ``position`` (m) headed
    ``heading`` (rad): first a line (forward) to where that segment starts."""
    out: List[Move] = []
    for index, segment in enumerate(plan.segments):
        if index < first_segment:
            continue
        cutting = segment.kind in (SWATH, HEADLAND)
        waypoints = legs(segment.points)
        if index == first_segment:
            waypoints = [position] + waypoints   # from where the robot is
            if math.dist(position, segment.points[0]) >= MIN_LINE:
                direction = math.atan2(segment.points[0][1] - position[1], segment.points[0][0] - position[0])
                if abs(angle_diff(direction, heading)) > ALIGN:
                    out.append(Move(PIVOT_MOVE, index, heading=direction))
                out.append(Move(LINE_MOVE, index, a=position, b=segment.points[0], speed=abs(segment.speed)))
                heading = direction
            waypoints = waypoints[1:]
        for a, b in zip(waypoints, waypoints[1:]):
            if math.dist(a, b) < MIN_LINE:
                continue
            direction = math.atan2(b[1] - a[1], b[0] - a[0])
            facing = direction if segment.speed > 0 else angle_diff(direction + math.pi, 0.0)
            if abs(angle_diff(facing, heading)) > ALIGN:
                out.append(Move(PIVOT_MOVE, index, heading=facing))
            out.append(Move(LINE_MOVE, index, a=a, b=b, speed=segment.speed, cutting=cutting))
            heading = facing
    return out


def time_left(remaining: Sequence[Move], pivot_rate: float, previous_heading: float) -> float:
    """s the moves take at their speeds, each pivot at ``pivot_rate`` (rad/s)."""
    total, heading = 0.0, previous_heading
    for move in remaining:
        if move.kind == PIVOT_MOVE:
            total += abs(angle_diff(move.heading, heading)) / pivot_rate
            heading = move.heading
        else:
            total += move.length / abs(move.speed)
    return total
