"""``plan_coverage`` (coverage.cli): a field in, its plan as GeoJSON, JSON and a map out; bad input exits 2 and
says why, writing nothing."""
import json
import os

from dynamic_drive.coverage.cli import main
from dynamic_drive.simulation.gnss import WORLD_DATUM


def test_a_field_is_planned_into_geojson_json_and_a_map(tmp_path, capsys):
    field = tmp_path / "field.wkt"
    field.write_text("POLYGON((0 0, 40 0, 40 20, 0 20, 0 0), (15 8, 25 8, 25 12, 15 12, 15 8))")
    out = tmp_path / "plan"
    assert main([str(field), "--out", str(out), "--param", "overlap=0.05"]) == 0
    summary = json.loads((out / "plan.json").read_text())
    assert summary["planned_share"] >= 0.99 and summary["config"]["overlap"] == 0.05
    features = json.loads((out / "plan.geojson").read_text())["features"]
    assert features[0]["properties"]["kind"] == "field"
    kinds = {f["properties"]["kind"] for f in features[1:]}
    assert {"swath", "turn", "headland"} <= kinds
    assert os.path.getsize(out / "plan.png") > 10000


def test_wgs84_output_needs_and_uses_the_datum(tmp_path):
    field = tmp_path / "field.geojson"
    field.write_text(json.dumps({"type": "Feature", "properties": {"frame": "local"}, "geometry": {
        "type": "Polygon", "coordinates": [[[0, 0], [30, 0], [30, 12], [0, 12], [0, 0]]]}}))
    datum = ",".join(str(v) for v in WORLD_DATUM)
    assert main([str(field), "--out", str(tmp_path / "p"), "--datum", datum]) == 0
    first = json.loads((tmp_path / "p" / "plan.geojson").read_text())["features"][0]
    longitude, latitude = first["geometry"]["coordinates"][0][0]
    assert abs(latitude - WORLD_DATUM[0]) < 1e-3 and abs(longitude - WORLD_DATUM[1]) < 1e-3


def test_bad_input_exits_2_naming_the_problem_and_writes_nothing(tmp_path, capsys):
    field = tmp_path / "field.wkt"
    field.write_text("POLYGON((0 0, 10 0, 0 10, 10 10, 0 0))")
    assert main([str(field), "--out", str(tmp_path / "p")]) == 2
    assert "self_intersecting" in capsys.readouterr().err and not (tmp_path / "p").exists()
    field.write_text("POLYGON((0 0, 10 0, 10 10, 0 10, 0 0))")
    assert main([str(field), "--out", str(tmp_path / "p"), "--param", "tool_width=0"]) == 2
    assert "tool_width" in capsys.readouterr().err
    assert main([str(field), "--out", str(tmp_path / "p"), "--param", "headland_width=6"]) == 2
    assert "headland_too_wide" in capsys.readouterr().err
