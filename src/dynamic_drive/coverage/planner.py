"""The coverage planner: a field (with holes) cut into a headland and parallel swaths, the swaths ordered and
joined by turns a skid-steer or tracked robot can drive, each segment tagged swath / turn / headland /
transit with its direction and speed. ROS-free; m and rad in the field's frame (REP-103), slopes from a
:class:`~dynamic_drive.coverage.terrain.HeightGrid`.

The swaths' direction is ``contour`` (across the field's mean fall line), ``fall_line``, ``fixed`` or
``optimal``: the least :func:`plan_cost` over headings every 5 degrees, a plan whose swath or turn breaks the
roll and pitch limits not a candidate. Swaths are spaced by the tool's width less the overlap, as the tool
covers it on the slope: the map distance between two is that times the cosine of the cross slope under the
first. The last swath is pulled in so that the tool reaches the headland on that side too."""
import heapq
import math
from typing import Dict, List, NamedTuple, Optional, Sequence, Tuple

import numpy as np
from shapely import affinity
from shapely.geometry import LineString, MultiLineString, Point, Polygon
from shapely.ops import unary_union

from dynamic_drive.coverage.config import CoverageConfig
from dynamic_drive.coverage.terrain import HeightGrid, too_steep
from dynamic_drive.coverage.turns import K_TURN, PIVOT, SHUTTLE, U_TURN, Leg, fits_u_turn, turn_legs

SWATH, TURN, HEADLAND, TRANSIT = "swath", "turn", "headland", "transit"
SEGMENT_KINDS = (SWATH, TURN, HEADLAND, TRANSIT)
CANDIDATE_STEP = math.radians(5.0)   # optimal direction: headings tried, rad apart over half a turn
MIN_SWATH = 0.1                      # m: a shorter piece of a swath line is not driven
MITRE = 2                            # shapely's mitre join (the same number in shapely 1.x and 2.x)
TOLERANCE = 1e-6                     # m: containment slack of shapely's predicates


class PlanError(ValueError):
    """A field that cannot be planned with this configuration; ``reason`` says why (REASONS)."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__("{}: {}".format(reason, detail))
        self.reason = reason


REASONS = ("nothing_coverable", "headland_too_wide", "turn_does_not_fit", "no_route", "limits_exceeded")

Point2 = Tuple[float, float]


class Segment(NamedTuple):
    """One stretch of the route: its ``kind`` (SEGMENT_KINDS), points in driving order (m), speed (m/s,
    negative: driven in reverse), the turn's type for a turn, the swath it is (a swath) or leads to (a turn)."""

    kind: str
    points: Tuple[Point2, ...]
    speed: float
    turn: str = ""
    swath: int = -1

    @property
    def length(self) -> float:
        return sum(math.dist(a, b) for a, b in zip(self.points, self.points[1:]))


class Plan(NamedTuple):
    """A field's route and what it costs."""

    segments: List[Segment]
    heading: float           # rad: the swaths' heading (REP-103), of the first direction they are driven
    spacing: float           # m: the swaths' mean spacing on the map
    coverable: Polygon       # the field less the ground too steep to cover (its largest piece)
    no_go: Polygon           # the ground too steep to cover (made holes)
    turns: int
    swath_length: float      # m
    other_length: float      # m: turns, headland passes, transits
    duration: float          # s at the configured speeds
    max_roll: float          # rad, the largest along the route
    max_pitch: float         # rad, the largest |pitch| along the route
    cost: float              # plan_cost's, in metres of driving

    @property
    def area(self) -> float:
        """m^2: what the plan covers of the field (the field less its no-go ground)."""
        return self.coverable.area


def _lines(geometry) -> List[LineString]:
    """The line pieces of an intersection's result (a point or an empty result gives none)."""
    if geometry.is_empty:
        return []
    if isinstance(geometry, LineString):
        return [geometry]
    if isinstance(geometry, MultiLineString):
        return list(geometry.geoms)
    return [g for g in getattr(geometry, "geoms", []) if isinstance(g, LineString)]


def _samples(points: Sequence[Point2], step: float) -> List[Tuple[Point2, float]]:
    """Points every ``step`` m along a polyline, each with its heading (rad), the end included."""
    out: List[Tuple[Point2, float]] = []
    for a, b in zip(points, points[1:]):
        length = math.dist(a, b)
        if length == 0.0:
            continue
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        count = max(1, int(math.ceil(length / step)))
        out += [((a[0] + (b[0] - a[0]) * k / count, a[1] + (b[1] - a[1]) * k / count), heading)
                for k in range(count)]
        last = (b, heading)
    if out:
        out.append(last)
    return out


def to_swath_frame(point: Point2, heading: float) -> Point2:
    """``point`` (m) in the frame whose x runs along ``heading`` (rad): the swaths' frame."""
    c, s = math.cos(heading), math.sin(heading)
    return point[0] * c + point[1] * s, -point[0] * s + point[1] * c


def from_swath_frame(point: Point2, heading: float) -> Point2:
    """The inverse of :func:`to_swath_frame`."""
    c, s = math.cos(heading), math.sin(heading)
    return point[0] * c - point[1] * s, point[0] * s + point[1] * c


def headland_width(config: CoverageConfig) -> float:
    """The headland's width (m): as configured, or its passes' worth of spacing."""
    if config.headland_width >= 0.0:
        return config.headland_width
    return config.headland_passes * config.tool_width * (1.0 - config.overlap)


def mean_fall_line(field: Polygon, grid: HeightGrid, step: float) -> Optional[float]:
    """The heading (rad) straight down the field's mean slope; None on level ground."""
    x0, y0, x1, y1 = field.bounds
    gx = gy = 0.0
    count = 0
    n = max(3, int(min(40, max(x1 - x0, y1 - y0) / step)))
    for i in range(n):
        for j in range(n):
            p = (x0 + (x1 - x0) * (i + 0.5) / n, y0 + (y1 - y0) * (j + 0.5) / n)
            if field.contains(Point(p)):
                g = grid.gradient(*p)
                gx, gy, count = gx + g[0], gy + g[1], count + 1
    if count == 0 or math.hypot(gx, gy) / count < 1e-3:
        return None
    return math.atan2(-gy, -gx)


def _long_side(field: Polygon) -> float:
    """The heading (rad) of the long side of the field's smallest rotated rectangle: level ground's contour."""
    corners = list(field.minimum_rotated_rectangle.exterior.coords)
    sides = [(math.dist(a, b), math.atan2(b[1] - a[1], b[0] - a[0])) for a, b in zip(corners, corners[1:])]
    return max(sides)[1]


class _Planner:
    def __init__(self, field: Polygon, config: CoverageConfig, grid: HeightGrid) -> None:
        self.config, self.grid = config, grid
        self.no_go = too_steep(grid, field, min(config.max_roll, config.max_pitch), config.tool_width)
        coverable = field.difference(self.no_go) if not self.no_go.is_empty else field
        if coverable.geom_type == "MultiPolygon":   # the largest piece; the others cannot be reached
            coverable = max(coverable.geoms, key=lambda p: p.area)
        if coverable.is_empty or coverable.area <= 0.0:
            raise PlanError("nothing_coverable", "the whole field is steeper than the robot's limits")
        self.field = coverable
        self.headland = headland_width(config)
        self.inner = coverable.buffer(-self.headland, join_style=MITRE) if self.headland > 0 else coverable
        if self.inner.is_empty:
            raise PlanError("headland_too_wide", "a headland of {:.2f} m leaves nothing of the field".format(
                self.headland))
        self.room = coverable.buffer(TOLERANCE)   # where the robot's centre may go
        self.passes = self.headland_passes()      # the same whatever the swaths' direction
        simple = coverable.buffer(-0.05, join_style=MITRE).simplify(0.05)
        rings = [simple.exterior] + list(simple.interiors) if simple.geom_type == "Polygon" else []
        self.corners: List[Point2] = [tuple(c) for ring in rings for c in list(ring.coords)[:-1]]
        self.visible: Dict[Tuple[int, int], bool] = {}   # between two corners, inside the field

    # -- swaths ---------------------------------------------------------------------------------------------
    def spacing_at(self, piece: Sequence[Point2], heading: float) -> float:
        """The map distance (m) to the next swath from ``piece``: the tool's width less the overlap, on the slope."""
        nominal = self.config.tool_width * (1.0 - self.config.overlap)
        samples = _samples(piece, self.config.sample_step)
        if not samples:
            return nominal
        gx, gy = self.grid.gradients_at(np.array([p for p, _ in samples]))
        across = -gx * math.sin(heading) + gy * math.cos(heading)
        return nominal * math.cos(float(np.mean(np.abs(np.arctan(across)))))

    def swath_lines(self, heading: float) -> List[List[List[Point2]]]:
        """The swath pieces (m, each from its -x end to its +x end in the swaths' frame), line by line."""
        rotated = affinity.rotate(self.inner, -heading, origin=(0.0, 0.0), use_radians=True)
        x0, y0, x1, y1 = rotated.bounds
        # A line is cut by the swath region grown by half a spacing, then each piece shortened by as much at
        # either end: a line just short of a hole's headland still crosses it where the tool would reach, and
        # the strip between that headland and the next line is not left out.
        reach = self.config.tool_width * (1.0 - self.config.overlap) / 2.0
        region = rotated.buffer(reach, join_style=MITRE)
        half_tool = self.config.tool_width / 2.0
        lines: List[List[List[Point2]]] = []
        y = y0 + half_tool
        previous_spacing = self.config.tool_width * (1.0 - self.config.overlap)
        while True:
            y = min(y, y1 - half_tool) if lines else y
            cut = LineString([(x0 - 1.0 - reach, y), (x1 + 1.0 + reach, y)]).intersection(region)
            pieces = []
            for piece in sorted(_lines(cut), key=lambda p: p.bounds[0]):
                start, end = piece.bounds[0] + reach, piece.bounds[2] - reach
                if end - start < MIN_SWATH:
                    continue
                pieces.append([from_swath_frame((start, y), heading), from_swath_frame((end, y), heading)])
            if pieces:
                lines.append(pieces)
                previous_spacing = min(self.spacing_at(p, heading) for p in pieces)
            if y >= y1 - half_tool - TOLERANCE:
                break
            y += previous_spacing
        return lines

    # -- route ----------------------------------------------------------------------------------------------
    def order(self, lines: List[List[List[Point2]]], heading: float) -> List[List[List[Point2]]]:
        """The pieces in chains of neighbouring lines (a hole splits a line: each side is a chain of its own),
        each chain in the pattern's order."""
        def span(piece: List[Point2]) -> Tuple[float, float]:
            xs = [to_swath_frame(c, heading)[0] for c in (piece[0], piece[-1])]
            return min(xs), max(xs)

        left = [[(k, i) for i in range(len(pieces))] for k, pieces in enumerate(lines)]
        chains: List[List[List[Point2]]] = []
        while any(left):
            k = next(k for k, row in enumerate(left) if row)
            _, i = left[k].pop(0)
            chain = [lines[k][i]]
            current = span(lines[k][i])
            k += 1
            while k < len(lines):
                overlapping = [(j, (k2, i2)) for j, (k2, i2) in enumerate(left[k])
                               if span(lines[k2][i2])[0] < current[1] and span(lines[k2][i2])[1] > current[0]]
                if not overlapping:
                    break
                j, (_, i2) = overlapping[0]
                left[k].pop(j)
                chain.append(lines[k][i2])
                current = span(lines[k][i2])
                k += 1
            chains.append(self.pattern(chain))
        return chains

    def pattern(self, chain: List[List[Point2]]) -> List[List[Point2]]:
        """A chain's swaths in the order they are driven: one after the other, or snake: every (skip + 1)-th
        out, then back through those between."""
        if self.config.pattern != "snake" or len(chain) <= self.config.skip + 1:
            return chain
        step = self.config.skip + 1
        ordered: List[List[Point2]] = []
        for residue in range(step):
            indices = list(range(residue, len(chain), step))
            ordered += [chain[i] for i in (indices if residue % 2 == 0 else indices[::-1])]
        return ordered

    def inside(self, points: Sequence[Point2]) -> bool:
        return len(points) < 2 or self.room.contains(LineString(points))

    def steep(self, chain: List[List[Point2]]) -> bool:
        """Whether the ground at any of a chain's swath ends is steeper than ``shuttle_slope``: it is then
        driven in shuttles, never turned on."""
        limit = math.tan(self.config.shuttle_slope)
        return any(math.hypot(*self.grid.gradient(*p)) > limit for piece in chain for p in (piece[0], piece[-1]))

    def turn(self, end: Point2, travel: float, start: Point2, heading: float, forced: str) -> Tuple[str, List[Leg]]:
        """The turn from a swath's ``end``, driven towards ``travel`` x of the swaths' frame (+1 or -1), to the
        next one's ``start``: ``forced`` (a shuttle chain's), the configured type, or (auto) the first that fits
        of a U-turn (a K-turn where the swaths are closer than twice the turning radius) and a pivot."""
        config = self.config
        e, b = to_swath_frame(end, heading), to_swath_frame(start, heading)
        offset = b[1] - e[1]
        if forced:
            kinds = [forced]
        elif config.turn != "auto":
            kinds = [config.turn]
        else:
            kinds = [U_TURN if fits_u_turn(offset, config.min_turn_radius) else K_TURN, PIVOT]
        for kind in kinds:
            if kind == U_TURN and not fits_u_turn(offset, config.min_turn_radius):
                continue
            legs = turn_legs(kind, e, travel, b, config.min_turn_radius)
            back = [Leg([from_swath_frame(p, heading) for p in leg.points], leg.reverse) for leg in legs]
            if all(self.inside(leg.points) for leg in back):
                return kind, back
        raise PlanError("turn_does_not_fit", "no {} turn fits between ({:.2f}, {:.2f}) and ({:.2f}, {:.2f}) inside "
                        "the field (headland {:.2f} m)".format(" or ".join(kinds), end[0], end[1], start[0],
                                                               start[1], self.headland))

    def transit(self, a: Point2, b: Point2) -> List[Point2]:
        """The shortest way from ``a`` to ``b`` inside the field (a visibility graph over its corners)."""
        if self.inside([a, b]):
            return [a, b]
        nodes: List[Point2] = [a, b] + self.corners
        best: Dict[int, float] = {0: 0.0}
        previous: Dict[int, int] = {}
        queue = [(0.0, 0)]
        while queue:
            distance, node = heapq.heappop(queue)
            if node == 1:
                break
            if distance > best.get(node, math.inf):
                continue
            for other in range(len(nodes)):
                if other == node:
                    continue
                step = math.dist(nodes[node], nodes[other])
                if distance + step < best.get(other, math.inf) and self.sees(nodes, node, other):
                    best[other] = distance + step
                    previous[other] = node
                    heapq.heappush(queue, (distance + step, other))
        if 1 not in previous:
            raise PlanError("no_route", "no way inside the field from ({:.1f}, {:.1f}) to ({:.1f}, {:.1f})".format(
                a[0], a[1], b[0], b[1]))
        path, node = [nodes[1]], 1
        while node != 0:
            node = previous[node]
            path.append(nodes[node])
        return path[::-1]

    def sees(self, nodes: List[Point2], one: int, other: int) -> bool:
        """Whether the straight way between two of a transit's nodes stays inside the field (between two
        corners: remembered, the corners are every transit's)."""
        if one < 2 or other < 2:
            return self.inside([nodes[one], nodes[other]])
        key = (min(one, other), max(one, other))
        if key not in self.visible:
            self.visible[key] = self.inside([nodes[one], nodes[other]])
        return self.visible[key]

    def headland_passes(self) -> List[List[Point2]]:
        """The passes round the boundary and the holes, from the outside in, each a closed ring (m) that goes on
        half a tool's width past its start (so that where it starts is cut too). Pass k runs w/2 + k s in from
        the edge (w the tool's width, s the spacing); the last one overlaps the first swath by the overlap."""
        if self.headland <= 0.0:
            return []
        width = self.config.tool_width
        spacing = width * (1.0 - self.config.overlap)
        passes = max(1, int(math.ceil((self.headland - width) / spacing - 1e-9)) + 1)
        rings: List[List[Point2]] = []
        for k in range(passes):
            inset = min(width / 2.0 + k * spacing, self.headland - width / 2.0 + self.config.overlap * width)
            shape = self.field.buffer(-max(inset, 0.0), join_style=MITRE)
            for polygon in (shape.geoms if shape.geom_type == "MultiPolygon" else [shape]):
                if polygon.is_empty:
                    continue
                for ring in [polygon.exterior] + list(polygon.interiors):
                    points = [(float(x), float(y)) for x, y in ring.coords]
                    (xa, ya), (xb, yb) = points[0], points[1]
                    run = min(width / 2.0, math.dist(points[0], points[1])) / max(math.dist(points[0], points[1]),
                                                                                  1e-9)
                    rings.append(points + [(xa + (xb - xa) * run, ya + (yb - ya) * run)])
        return rings

    def route(self, heading: float) -> Plan:
        config = self.config
        lines = self.swath_lines(heading)
        if not lines:
            raise PlanError("nothing_coverable", "no swath fits inside the headland")
        segments: List[Segment] = []
        position: Optional[Point2] = None
        for ring in self.passes:
            if position is not None:
                segments.append(Segment(TRANSIT, tuple(self.transit(position, ring[0])), config.turn_speed))
            segments.append(Segment(HEADLAND, tuple(ring), config.turn_speed))
            position = ring[-1]
        swath_index = 0
        for chain in self.order(lines, heading):
            shuttles = config.turn == SHUTTLE or (config.turn == "auto" and self.steep(chain))
            travel, backwards = 1.0, False   # along the swaths' frame's x; whether the robot drives in reverse
            if position is not None:   # start the chain at the corner nearest to where the robot is
                corners = [(math.dist(position, piece[index]), first, sign)
                           for first, piece in ((False, chain[0]), (True, chain[-1])) for index, sign in ((0, 1.0),
                                                                                                  (-1, -1.0))]
                _, from_last, travel = min(corners)
                chain = chain[::-1] if from_last else chain
            for n, piece in enumerate(chain):
                points = piece if travel > 0 else piece[::-1]
                if n == 0:
                    if position is not None:
                        segments.append(Segment(TRANSIT, tuple(self.transit(position, points[0])),
                                                config.turn_speed))
                else:
                    assert position is not None   # the chain's last swath ended there
                    kind, legs = self.turn(position, -travel, points[0], heading, SHUTTLE if shuttles else "")
                    for leg in legs:
                        reverse = leg.reverse != (backwards if kind == SHUTTLE else False)
                        segments.append(Segment(TURN, tuple(leg.points), -config.turn_speed if reverse
                                                else config.turn_speed, kind, swath_index))
                    if kind == SHUTTLE:
                        backwards = not backwards
                        points = [legs[-1].points[-1]] + list(points[1:])
                segments.append(Segment(SWATH, tuple(points), -config.swath_speed if backwards
                                        else config.swath_speed, swath=swath_index))
                swath_index += 1
                position = points[-1]
                travel = -travel
        return self.summarise(segments, heading, lines)

    def summarise(self, segments: List[Segment], heading: float, lines: List[List[List[Point2]]]) -> Plan:
        config = self.config
        swath = sum(s.length for s in segments if s.kind == SWATH)
        other = sum(s.length for s in segments if s.kind != SWATH)
        duration = sum(s.length / abs(s.speed) for s in segments)
        turns = len({(s.swath, s.turn) for s in segments if s.kind == TURN})
        roll_max = pitch_max = exposure = climb = 0.0
        for s in segments:
            samples = _samples(s.points, config.sample_step)
            if not samples:
                continue
            points = np.array([p for p, _ in samples])
            headings = np.array([h for _, h in samples])
            heights = self.grid.heights_at(points)
            climb += float(np.sum(np.clip(np.diff(heights), 0.0, None)))
            gx, gy = self.grid.gradients_at(points)
            rolls = np.abs(np.arctan(-gx * np.sin(headings) + gy * np.cos(headings)))
            pitches = np.abs(np.arctan(gx * np.cos(headings) + gy * np.sin(headings)))
            roll_max, pitch_max = max(roll_max, float(rolls.max())), max(pitch_max, float(pitches.max()))
            exposure += float(np.sum((rolls / config.max_roll) ** 2)) * config.sample_step
        ys = [to_swath_frame(line[0][0], heading)[1] for line in lines]
        spacing = (ys[-1] - ys[0]) / (len(ys) - 1) if len(ys) > 1 else config.tool_width
        cost = plan_cost(swath + other, turns, exposure, climb, config)
        return Plan(segments, heading, spacing, self.field, self.no_go, turns, swath, other, duration,
                    roll_max, pitch_max, cost)


def plan_cost(distance: float, turns: int, roll_exposure: float, climb: float, config: CoverageConfig) -> float:
    """The optimal direction's cost (m of driving): the route's length, ``turn_cost`` per turn, ``roll_cost``
    times the integral of (roll / max_roll)^2 over the route (m), ``climb_cost`` per metre climbed."""
    return distance + config.turn_cost * turns + config.roll_cost * roll_exposure + config.climb_cost * climb


def within_limits(plan: Plan, config: CoverageConfig) -> bool:
    return plan.max_roll <= config.max_roll and plan.max_pitch <= config.max_pitch


def plan_coverage(field: Polygon, config: CoverageConfig, grid: Optional[HeightGrid] = None) -> Plan:
    """The route covering ``field`` (PlanError when there is none)."""
    grid = grid or HeightGrid.flat()
    planner = _Planner(field, config, grid)
    fall = mean_fall_line(planner.field, grid, config.sample_step * 5)
    contour = _long_side(planner.field) if fall is None else fall + math.pi / 2.0
    if config.direction == "contour":
        headings = [contour]
    elif config.direction == "fall_line":
        headings = [contour - math.pi / 2.0]
    elif config.direction == "fixed":
        headings = [config.angle]
    else:
        headings = [contour, contour - math.pi / 2.0] + [k * CANDIDATE_STEP for k in
                                                         range(int(round(math.pi / CANDIDATE_STEP)))]
    best: Optional[Plan] = None
    errors: List[PlanError] = []
    for heading in headings:
        try:
            candidate = planner.route(heading)
        except PlanError as error:
            errors.append(error)
            continue
        if not within_limits(candidate, config):
            errors.append(PlanError("limits_exceeded", "heading {:.3f} rad: roll {:.3f}, pitch {:.3f} rad".format(
                heading, candidate.max_roll, candidate.max_pitch)))
            continue
        if best is None or candidate.cost < best.cost:
            best = candidate
    if best is None:
        raise errors[0]
    return best


def covered_polygon(segments: Sequence[Segment], tool_width: float) -> Polygon:
    """What the tool sweeps along the segments that cut (swaths and headland passes)."""
    strips = [LineString(s.points).buffer(tool_width / 2.0, cap_style=2) for s in segments
              if s.kind in (SWATH, HEADLAND) and len(s.points) > 1 and LineString(s.points).length > 0.0]
    return unary_union(strips)
