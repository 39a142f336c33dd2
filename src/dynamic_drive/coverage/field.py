"""A field to cover: its boundary and holes, in metres of a local frame (REP-103: x east, y north), read from
GeoJSON or WKT, in that frame or in WGS84 with the datum of the robot's local frame (the GNSS pose source's).
Every way a polygon can be wrong is refused by name (:class:`FieldError`)."""
import json
from typing import Any, List, Optional, Sequence, Tuple

from shapely import wkt
from shapely.geometry import Polygon
from shapely.validation import explain_validity

from dynamic_drive.geodesy import GeodesyError, LocalEnu

Ring = List[Tuple[float, float]]   # (x, y) m, first point repeated last

WGS84, LOCAL = "wgs84", "local"   # a field's coordinates: (longitude, latitude) deg, or (x, y) m of the frame


class FieldError(ValueError):
    """A field that cannot be covered as given; ``reason`` is one of REASONS."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__("{}: {}".format(reason, detail))
        self.reason = reason


REASONS = ("unreadable", "empty", "open_ring", "self_intersecting", "hole_outside", "no_datum", "bad_coordinates")


def _ring(points: Sequence[Sequence[float]], what: str) -> Ring:
    """A closed ring of finite (x, y) points (a z is dropped); FieldError naming ``what`` otherwise."""
    ring: Ring = []
    for point in points:
        if len(point) < 2 or not all(isinstance(v, (int, float)) and v == v and abs(v) != float("inf")
                                     for v in point[:2]):
            raise FieldError("bad_coordinates", "{}: {!r} is not a finite (x, y) point".format(what, point))
        ring.append((float(point[0]), float(point[1])))
    if len(ring) < 4 or len(set(ring)) < 3:
        raise FieldError("empty", "{}: {} points, at least 3 distinct ones and the first again are needed".format(
            what, len(ring)))
    if ring[0] != ring[-1]:
        raise FieldError("open_ring", "{}: its last point {} is not its first {} (a ring closes on itself)".format(
            what, ring[-1], ring[0]))
    return ring


def field_polygon(boundary: Ring, holes: Sequence[Ring] = ()) -> Polygon:
    """The field's polygon from closed rings (m); FieldError when it is empty, crosses itself or a hole is not
    inside the boundary."""
    outer = Polygon(_ring(boundary, "boundary"))
    if not outer.is_valid:
        raise FieldError("self_intersecting", "boundary: " + explain_validity(outer))
    if outer.area <= 0.0:
        raise FieldError("empty", "boundary: no area")
    inner = []
    for index, hole in enumerate(holes):
        ring = _ring(hole, "hole {}".format(index))
        shape = Polygon(ring)
        if not shape.is_valid:
            raise FieldError("self_intersecting", "hole {}: {}".format(index, explain_validity(shape)))
        if not outer.contains(shape):
            raise FieldError("hole_outside", "hole {} is not inside the boundary".format(index))
        inner.append(ring)
    polygon = Polygon(outer.exterior.coords, inner)
    if not polygon.is_valid:
        raise FieldError("self_intersecting", "holes: " + explain_validity(polygon))
    return polygon


def _to_local(rings: Sequence[Sequence[Sequence[float]]], datum: Optional[LocalEnu]) -> List[Ring]:
    """WGS84 rings ((longitude, latitude) deg, GeoJSON's order) in the datum's ENU frame (m)."""
    if datum is None:
        raise FieldError("no_datum", "WGS84 coordinates need the datum of the robot's local frame (latitude, "
                                     "longitude, altitude)")
    local = []
    for ring in rings:
        points = []
        for point in ring:
            if len(point) < 2:
                raise FieldError("bad_coordinates", "{!r} is not a (longitude, latitude) point".format(point))
            try:
                east, north, _ = datum.to_enu(float(point[1]), float(point[0]), datum.datum[2])
            except (GeodesyError, TypeError, ValueError) as error:
                raise FieldError("bad_coordinates", "{!r}: {}".format(point, error)) from None
            points.append((east, north))
        local.append(points)
    return local


def _geojson_rings(data: Any) -> Tuple[List[Any], str]:
    """The rings of a GeoJSON Polygon (bare, a Feature, or a FeatureCollection of one) and its coordinates'
    kind: ``properties.frame`` "local" (m), else WGS84 as GeoJSON defines."""
    kind = WGS84
    if isinstance(data, dict) and data.get("type") == "FeatureCollection":
        features = data.get("features") or []
        if len(features) != 1:
            raise FieldError("unreadable", "a FeatureCollection of one Polygon feature is needed, not {}".format(
                len(features)))
        data = features[0]
    if isinstance(data, dict) and data.get("type") == "Feature":
        if (data.get("properties") or {}).get("frame") == LOCAL:
            kind = LOCAL
        data = data.get("geometry")
    if not isinstance(data, dict) or data.get("type") != "Polygon" or not data.get("coordinates"):
        raise FieldError("unreadable", "not a GeoJSON Polygon")
    return list(data["coordinates"]), kind


def read_field(text: str, datum: Optional[LocalEnu] = None, frame: str = "") -> Polygon:
    """A field from GeoJSON or WKT text. GeoJSON is WGS84 unless its feature says ``"frame": "local"``; WKT is in
    the frame unless ``frame`` is "wgs84" (then, as GeoJSON, x is the longitude). ``datum``: the local frame's
    origin, needed for WGS84 coordinates."""
    stripped = text.strip()
    if not stripped:
        raise FieldError("empty", "no text")
    if stripped.startswith("{"):
        try:
            data = json.loads(stripped)
        except ValueError as error:
            raise FieldError("unreadable", "not JSON: {}".format(error)) from None
        rings, kind = _geojson_rings(data)
    else:
        try:
            shape = wkt.loads(stripped)
        except Exception as error:   # shapely 1.x and 2.x raise different classes for bad WKT
            raise FieldError("unreadable", "not WKT: {}".format(error)) from None
        if shape.geom_type != "Polygon" or shape.is_empty:
            raise FieldError("empty" if shape.is_empty else "unreadable", "a WKT POLYGON is needed, not {}".format(
                shape.geom_type))
        rings = [list(shape.exterior.coords)] + [list(r.coords) for r in shape.interiors]
        kind = WGS84 if frame == WGS84 else LOCAL
    if kind == WGS84:
        rings = _to_local(rings, datum)
    return field_polygon(rings[0], rings[1:])
