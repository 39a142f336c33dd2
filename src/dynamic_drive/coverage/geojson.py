"""A plan as GeoJSON: the field and every segment as features (properties: kind, index, speed, turn, swath),
in the field's frame (``"frame": "local"``, m) or, given the frame's datum, in WGS84 (longitude, latitude)."""
from typing import Any, Dict, List, Optional, Sequence, Tuple

from shapely.geometry import Polygon

from dynamic_drive.coverage.planner import Plan
from dynamic_drive.geodesy import LocalEnu

Point2 = Tuple[float, float]


def _coords(points: Sequence[Point2], datum: Optional[LocalEnu]) -> List[List[float]]:
    if datum is None:
        return [[x, y] for x, y in points]
    out = []
    for x, y in points:
        latitude, longitude, _ = datum.to_geodetic(x, y, 0.0)
        out.append([longitude, latitude])
    return out


def plan_geojson(plan: Plan, field: Polygon, datum: Optional[LocalEnu] = None) -> Dict[str, Any]:
    """The plan as a GeoJSON FeatureCollection."""
    frame = {} if datum is not None else {"frame": "local"}
    rings = [list(field.exterior.coords)] + [list(r.coords) for r in field.interiors]
    features: List[Dict[str, Any]] = [{
        "type": "Feature", "properties": dict(frame, kind="field", area_m2=plan.area),
        "geometry": {"type": "Polygon", "coordinates": [_coords(r, datum) for r in rings]}}]
    for index, segment in enumerate(plan.segments):
        features.append({
            "type": "Feature",
            "properties": dict(frame, kind=segment.kind, index=index, speed=segment.speed, turn=segment.turn,
                               swath=segment.swath),
            "geometry": {"type": "LineString", "coordinates": _coords(segment.points, datum)}})
    return {"type": "FeatureCollection", "features": features,
            "properties": {"heading": plan.heading, "spacing": plan.spacing, "turns": plan.turns,
                           "swath_length_m": plan.swath_length, "other_length_m": plan.other_length,
                           "duration_s": plan.duration, "max_roll": plan.max_roll, "max_pitch": plan.max_pitch,
                           "cost": plan.cost}}
