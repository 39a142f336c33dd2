"""What a driven track covered of a field: the track (x, y in the field's frame, m, in driving order) swept by
the tool's width, against the field. ROS-free."""
from typing import List, NamedTuple, Sequence, Tuple

from shapely.geometry import LineString, Polygon
from shapely.ops import unary_union

Point2 = Tuple[float, float]
MIN_MISS = 0.05      # m^2: a missed patch smaller than this is the polygons' rounding, not a miss


class Coverage(NamedTuple):
    """The covered share of the field, the overlap (1 - the swept area / the tracks' length times the tool's
    width: the share of what the tool passed over that it passed over before), the missed patches, the swept
    area inside the field (m^2)."""

    share: float
    overlap: float
    missed: List[Polygon]
    covered_area: float


def measure(field: Polygon, tracks: Sequence[Sequence[Point2]], tool_width: float) -> Coverage:
    """What ``tracks`` (each a cutting pass: a swath or headland pass as driven) covered of ``field``."""
    lines = [LineString(track) for track in tracks if len(track) > 1]
    lines = [line for line in lines if line.length > 0.0]
    if not lines or field.area <= 0.0:
        return Coverage(0.0, 0.0, [field] if field.area > 0 else [], 0.0)
    # Flat ends (the tool's edge), round bends (a tool swings round as its robot turns).
    union = unary_union([line.buffer(tool_width / 2.0, cap_style=2) for line in lines])
    total = sum(line.length for line in lines) * tool_width
    inside = union.intersection(field)
    rest = field.difference(union)
    missed = [p for p in (rest.geoms if hasattr(rest, "geoms") else [rest]) if p.area >= MIN_MISS]
    return Coverage(inside.area / field.area, 1.0 - union.area / total if total > 0 else 0.0, missed, inside.area)
