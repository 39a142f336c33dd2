"""Reading a field (coverage.field): GeoJSON and WKT, local or WGS84 with a datum, and every way a polygon can be
wrong refused by its reason."""
import json

import pytest

from dynamic_drive.coverage.field import FieldError, read_field
from dynamic_drive.geodesy import LocalEnu
from dynamic_drive.simulation.gnss import WORLD_DATUM

SQUARE = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0], [0.0, 0.0]]
HOLE = [[2.0, 2.0], [4.0, 2.0], [4.0, 4.0], [2.0, 4.0], [2.0, 2.0]]


def feature(rings, frame="local"):
    return json.dumps({"type": "Feature", "properties": {"frame": frame} if frame else {},
                       "geometry": {"type": "Polygon", "coordinates": rings}})


def test_a_local_geojson_field_with_a_hole_reads_as_it_is():
    field = read_field(feature([SQUARE, HOLE]))
    assert field.area == pytest.approx(96.0) and len(field.interiors) == 1


def test_wkt_reads_the_same_field():
    assert read_field("POLYGON((0 0, 10 0, 10 10, 0 10, 0 0), (2 2, 4 2, 4 4, 2 4, 2 2))").area == pytest.approx(96.0)


def test_wgs84_coordinates_are_placed_in_the_datums_local_frame():
    datum = LocalEnu(*WORLD_DATUM)
    ring = []
    for x, y in SQUARE:
        latitude, longitude, _ = datum.to_geodetic(x, y, 0.0)
        ring.append([longitude, latitude])
    field = read_field(json.dumps({"type": "Polygon", "coordinates": [ring]}), datum)
    assert field.area == pytest.approx(100.0, rel=1e-6)
    assert field.bounds == pytest.approx((0.0, 0.0, 10.0, 10.0), abs=1e-6)


@pytest.mark.parametrize("text, reason", [
    ("", "empty"),
    ("{not json", "unreadable"),
    (feature([[[0, 0], [1, 0], [0, 0]]]), "empty"),
    (feature([[[0, 0], [10, 0], [10, 10], [0, 10]]]), "open_ring"),
    (feature([[[0, 0], [10, 0], [0, 10], [10, 10], [0, 0]]]), "self_intersecting"),
    (feature([SQUARE, [[20, 20], [21, 20], [21, 21], [20, 20]]]), "hole_outside"),
    (feature([SQUARE]).replace('"local"', '"odd"'), "no_datum"),
    (feature([[[0, 0], [float("nan"), 0], [1, 1], [0, 0]]]).replace("NaN", "NaN"), "bad_coordinates"),
    ("POINT(1 2)", "unreadable"),
    ("LINESTRING(0 0, 1 1)", "unreadable"),
])
def test_a_field_that_cannot_be_covered_is_refused_by_its_reason(text, reason):
    with pytest.raises(FieldError) as error:
        read_field(text)
    assert error.value.reason == reason, str(error.value)
