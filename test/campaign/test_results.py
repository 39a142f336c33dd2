"""Run summaries and their files (campaign.results)."""
import json
import math
from dataclasses import asdict

import pytest

from dynamic_drive.campaign.report import tables_markdown
from dynamic_drive.campaign.results import RunSummary, load_summary, summarise, write_summary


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


def test_summary_json_loads_back_into_the_same_runs(tmp_path):
    run = summarise(RunSummary("inspection", "location3", "tracked", "line", -1.0718, 1, 1, sweep="", bag="b.bag"),
                    [(0.0, 16.0, -10.46, 0.0), (40.0, -25.0, -10.5, 0.01)], (16.0, -10.46, 0.0))
    failed = RunSummary("empty", "location1", "husky", "pid", 0.11, 0, 0, error="timed out")
    write_summary([run, failed], str(tmp_path))
    again = load_summary(str(tmp_path))
    # NaN fields (never compare equal) are compared through their JSON text
    assert [json.dumps(asdict(r)) for r in again] == [json.dumps(asdict(r)) for r in (run, failed)]
    assert isinstance(again[0], RunSummary) and again[0].trajectory == run.trajectory


def test_the_pose_source_survives_the_csv(tmp_path):
    # docs/ keeps summary.csv alone: what a run's control2 was fed must be in it.
    from dynamic_drive.campaign.results import RunSummary, load_summary, write_summary

    write_summary([RunSummary("inspection", "location4", "husky", "line", 1.0, 0, 0, pose_source="gnss-rtk")],
                  str(tmp_path))
    (tmp_path / "summary.json").unlink()
    assert load_summary(str(tmp_path))[0].pose_source == "gnss-rtk"


def test_the_slip_estimate_is_judged_in_one_second_means_against_the_truth():
    from dynamic_drive.campaign.results import slip_error

    # 50 Hz for 4 s: the truth slides at 0.1 m/s, the estimate reads 0.12 (and is not valid in the first second)
    estimates = [(k / 50.0, 0.12, k >= 50) for k in range(200)]
    truth = [(k / 50.0, 0.1) for k in range(200)]
    share, rms, largest = slip_error(estimates, truth)
    assert share == 0.75 and rms == pytest.approx(0.02) and largest == pytest.approx(0.12)
    # noise that averages out over a second is no error; no valid estimate is no figure
    noisy = [(k / 50.0, 0.1 + (0.05 if k % 2 else -0.05), True) for k in range(200)]
    assert slip_error(noisy, truth)[1] == pytest.approx(0.0, abs=1e-12)
    assert math.isnan(slip_error([(0.0, 0.0, False)], truth)[1])


def test_the_time_to_finish_runs_from_the_first_move_to_the_distance_along_the_start_line():
    from dynamic_drive.campaign.results import time_to_distance

    start = (1.0, 2.0, math.pi / 2)   # the line runs north
    # standing 3 s (within the settled start's stillness), then 0.5 m/s north with a sideways drift
    samples = [(0.1 * k, 1.0 + 0.001, 2.0, math.pi / 2) for k in range(30)]
    samples += [(3.0 + 0.1 * k, 1.0 + 0.01 * k, 2.0 + 0.05 * k, math.pi / 2) for k in range(1, 400)]
    # it leaves the start's 1 cm at the first moving sample (3.1 s) and is 10 m along at 3.0 + 20 s
    assert time_to_distance(samples, start, 10.0) == pytest.approx(20.0 - 0.1)
    assert math.isnan(time_to_distance(samples, start, 100.0))   # never got there
    assert math.isnan(time_to_distance(samples[:30], start, 1.0))   # never moved


def test_the_largest_sideways_speed_is_the_largest_one_second_mean():
    from dynamic_drive.campaign.results import largest_window_mean

    truth = [(0.05 * k, (0.3 if 40 <= k < 60 else 0.0) * (-1 if k % 2 else 1) - 0.1 * (20 <= k < 40))
             for k in range(100)]
    # second 1 (k 20..39): -0.1 throughout; second 2 (k 40..59): +-0.3 alternating, mean 0
    assert largest_window_mean(truth) == pytest.approx(0.1)
    assert math.isnan(largest_window_mean([]))


def test_a_runs_drive_spans_its_first_move_to_its_finish_and_slip_is_judged_within_it():
    from dynamic_drive.campaign.results import drive_span, during, slip_error

    start = (0.0, 0.0, 0.0)
    samples = [(0.1 * k, 0.0, 0.0, 0.0) for k in range(10)] + [(1.0 + 0.1 * k, 0.05 * k, 0.0, 0.0)
                                                               for k in range(400)]
    first_move, finish = drive_span(samples, start, 10.0)
    assert first_move == pytest.approx(1.0 + 0.1 * 1) and finish == pytest.approx(1.0 + 0.1 * 200)
    assert drive_span(samples, start, 100.0)[1] is None
    # after the finish the robot tumbles: the estimate overshoots there, and that is not the drive's slip
    truth = [(0.02 * k, 0.05 if 0.02 * k <= finish else 0.3) for k in range(2000)]
    estimates = [(t, v if t <= finish else 2.0 * v, True) for t, v in truth]
    assert slip_error(estimates, truth)[2] == pytest.approx(0.6)
    share, rms, largest = slip_error(during(estimates, (first_move, finish)), during(truth, (first_move, finish)))
    assert (share, rms, largest) == (1.0, pytest.approx(0.0, abs=1e-12), pytest.approx(0.05))
    assert during(truth, (None, None)) == truth
