"""The campaign's analysis: lateral deviation, the thesis's expected positions, tables and summaries."""
import json
import math
from dataclasses import asdict

import pytest

from dynamic_drive.analysis import (
    RunSummary,
    along_line,
    deviation_markdown,
    expected_by_dead_reckoning,
    expected_by_line_equation,
    lateral_offset,
    load_summary,
    summarise,
    tables_markdown,
    write_summary,
)


def test_lateral_and_along_for_any_heading():
    start = (1.0, 2.0, math.pi / 2)       # heading +y
    assert lateral_offset(0.0, 5.0, start) == pytest.approx(1.0)   # x smaller = to the left when facing +y
    assert along_line(0.0, 5.0, start) == pytest.approx(3.0)
    reverse = (15.98, -10.46, 0.0)          # location 3 drives backwards along -x
    assert along_line(-25.0, -10.46, reverse) == pytest.approx(-40.98)
    assert lateral_offset(-25.0, -9.46, reverse) == pytest.approx(1.0)


def test_expected_positions_match_the_thesis_equations():
    start = (0.0, 0.0, 0.000004)             # Table 2's yaw initial
    # Line equation at the final x: y = tan(yaw0) * x + b.
    assert expected_by_line_equation(start, 50.0, 3.0) == pytest.approx((50.0, 50.0 * math.tan(0.000004)))
    # Location 2 runs along +y: the line is evaluated at the final y instead (tan -> inf).
    x, y = expected_by_line_equation((57.0039, 12.9985, 1.5786), 58.0, 90.0)
    assert y == 90.0 and x == pytest.approx(57.0039 + 77.0015 / math.tan(1.5786))
    assert expected_by_dead_reckoning((1.0, 1.0, 0.0), -0.5, 10.0) == pytest.approx((-4.0, 1.0))


def test_summarise_a_synthetic_run_and_write_it(tmp_path):
    start = (0.0, 0.0, 0.0)
    samples = [(0.2 * k, 0.05 * k, 0.001 * k, 0.0) for k in range(1001)]
    run = summarise(RunSummary("empty", "location1", "husky", "thesis", 0.25, 0, 0), samples, start)
    assert run.final_lateral_m == pytest.approx(1.0)
    assert run.max_lateral_m == pytest.approx(1.0)
    assert run.rms_lateral_m == pytest.approx(math.sqrt(sum((0.001 * k) ** 2 for k in range(1001)) / 1001))
    assert run.distance_m == pytest.approx(50.0)
    assert run.sim_s == pytest.approx(200.0)
    write_summary([run], str(tmp_path))
    loaded = json.loads((tmp_path / "summary.json").read_text())
    assert set(loaded[0]) >= {"world", "location", "robot", "mode", "speed", "repeat", "seed", "distance_m",
                              "final_lateral_m", "rms_lateral_m", "max_lateral_m", "start", "final",
                              "expected_final", "sim_s", "wall_s", "bag"}
    assert (tmp_path / "summary.csv").read_text().splitlines()[0].startswith("world,location,robot,mode")
    table = tables_markdown([run])
    # the thesis's Code y final at 0.25 m/s is printed beside ours
    assert "location1" in table and "thesis Table 2" in table and "0.1571" in table


def test_failed_runs_are_reported_not_hidden():
    failed = RunSummary("inspection", "location3", "husky", "line", -1.0718, 0, 0, error="timed out")
    assert "timed out" in tables_markdown([failed])
    assert summarise(RunSummary("e", "l", "husky", "pid", 1.0, 0, 0), [], (0, 0, 0)).error


def test_sweeps_get_their_own_table_and_stay_out_of_the_location_tables():
    start = (0.0, 0.0, 0.0)
    regular = summarise(RunSummary("empty", "location1", "husky", "thesis", 0.25, 0, 0),
                        [(0.0, 0.0, 0.0, 0.0), (200.0, 50.0, 0.02, 0.0)], start)
    sweep = summarise(RunSummary("empty", "location1", "husky", "thesis", 0.25, 0, 0, sweep="gain", sweep_value=0.7),
                      [(0.0, 0.0, 0.0, 0.0), (200.0, 50.0, 3.0, 0.0)], start)
    table = tables_markdown([regular, sweep])
    location_part, sweep_part = table.split("### Sweep")
    assert "| final lateral m | 0.020 |" in location_part and "3.000" not in location_part
    assert "Fig 5.4" in sweep_part and "| 0.7 | 3.000 |" in sweep_part


def test_deviation_table_gives_mean_range_and_count_of_repeats():
    start = (0.0, 0.0, 0.0)

    def run(mode, repeat, lateral, robot="husky"):
        return summarise(RunSummary("empty", "location1", robot, mode, 0.25, repeat, repeat),
                         [(0.0, 0.0, 0.0, 0.0), (200.0, 50.0, lateral, 0.0)], start)

    runs = [run("thesis", 0, 0.01), run("thesis", 1, 0.03), run("teleop", 0, 4.0), run("line", 0, -0.002, "tracked")]
    table = deviation_markdown(runs + [RunSummary("empty", "location1", "husky", "pid", 0.25, 0, 0, error="x")])
    lines = table.splitlines()
    assert lines[2] == "| husky | location1 | 0.25 | +0.020 (+0.010..+0.030, n=2) | - | - | +4.000 |"
    assert lines[3] == "| tracked | location1 | 0.25 | - | - | -0.002 | - |"   # after the Husky rows
    assert len(lines) == 4   # the failed pid run is not a row of its own
    assert table in tables_markdown(runs)


def test_summary_json_loads_back_into_the_same_runs(tmp_path):
    run = summarise(RunSummary("inspection", "location3", "tracked", "line", -1.0718, 1, 1, sweep="", bag="b.bag"),
                    [(0.0, 16.0, -10.46, 0.0), (40.0, -25.0, -10.5, 0.01)], (16.0, -10.46, 0.0))
    failed = RunSummary("empty", "location1", "husky", "pid", 0.11, 0, 0, error="timed out")
    write_summary([run, failed], str(tmp_path))
    again = load_summary(str(tmp_path))
    # NaN fields (never compare equal) are compared through their JSON text
    assert [json.dumps(asdict(r)) for r in again] == [json.dumps(asdict(r)) for r in (run, failed)]
    assert isinstance(again[0], RunSummary) and again[0].trajectory == run.trajectory
