"""The benchmark harness (bench/run.py): docs/benchmarks.md is what bench/results.json says."""
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench"))

import run  # noqa: E402  (bench/run.py)


def test_benchmarks_document_is_generated_from_the_results():
    with open(run.RESULTS) as handle:
        results = json.load(handle)
    with open(run.DOCUMENT) as handle:
        assert handle.read() == run.document(results), "stale: python bench/run.py --render"


def test_every_measured_key_is_explained_and_every_explained_key_measured():
    with open(run.RESULTS) as handle:
        measured = set(json.load(handle)) - {"machine"}
    assert measured == set(run.KEYS)


def test_each_target_is_judged_on_its_statistic():
    results = {"sim_rtf_inspection": {"median": 21.0, "min": 5.0, "max": 30.0},
               "control2_cpu_percent": {"median": 2.5, "min": 2.0, "max": 3.1},
               "replay_offline_x_realtime": {"median": 1200.0, "min": 1000.0, "max": 1300.0}}
    text = run.verdicts(results)
    assert "`sim_rtf_inspection` at least 20 (median) | 21 | met | - |" in text
    assert "`control2_cpu_percent` at most 3 (every run) | 3.1 | NOT met | - |" in text   # its worst run; no floor
    assert "`replay_offline_x_realtime` at least 1000 (every run) | 1e+03 | met | - |" in text
    assert "`campaign_full_wall_s` at most 600 | not measured | - | - |" in text


def test_a_target_is_shown_beside_its_floor():
    results = {"sim_rtf_inspection": {"median": 10.0, "min": 9.0, "max": 11.0},
               "sim_rtf_physics_only": {"median": 16.0, "min": 15.0, "max": 17.0},
               "campaign_quick_wall_s": {"median": 205.0, "min": 205.0, "max": 205.0, "physics_floor_s": 120.0},
               "control2_cpu_percent": {"median": 3.5, "min": 3.2, "max": 3.9},
               "rospy_floor_cpu_percent": {"median": 2.0, "min": 1.9, "max": 2.2}}
    text = run.verdicts(results)
    assert "`sim_rtf_inspection` at least 20 (median) | 10 | NOT met | 16 |" in text
    assert "`campaign_quick_wall_s` at most 90 (every run) | 205 | NOT met | 120 |" in text
    assert "`control2_cpu_percent` at most 3 (every run) | 3.9 | NOT met | 2 |" in text


def test_a_campaigns_physics_floor_is_its_runs_simulated_seconds_at_their_physics_cost(monkeypatch):
    costs = {("empty", 0.25): 0.4, ("inspection", 1.0718): 0.15}
    monkeypatch.setattr(run, "physics_cpu_s_per_sim_s",
                        lambda world, location, robot, speed, seconds: costs[(world, speed)])
    runs = [{"world": "empty", "location": "location1", "robot": "turtlebot3", "speed": 0.25, "sim_s": 200.0},
            {"world": "empty", "location": "location1", "robot": "turtlebot3", "speed": 0.25, "sim_s": 100.0},
            {"world": "inspection", "location": "location3", "robot": "husky", "speed": 1.0718, "sim_s": 40.0}]
    assert run.physics_floor_s(runs, jobs=2) == (300.0 * 0.4 + 40.0 * 0.15) / 2


def test_node_cpu_is_taken_over_the_probe_load_window_only():
    """The node's CPU counts between the probe's LOAD_START and LOAD_END only: its start-up before the window
    and whatever it does after it (as one can while a probe connects, warms up or disconnects) do not. A fake
    node and clock, advanced as each line is read: no timing, so a loaded machine cannot fail it."""
    node, clock = {"cpu": 0.0}, {"t": 0.0}
    # (line, node CPU seconds and wall seconds spent before the line is read)
    script = [("connecting", 5.0, 5.0), (run.LOAD_START, 0.0, 0.0), ("load", 0.25, 0.5), (run.LOAD_END, 0.25, 0.5),
              ("disconnecting", 9.0, 1.0), ('{"ok": 1}', 0.0, 0.0)]

    def lines():
        for line, cpu, wall in script:
            node["cpu"] += cpu
            clock["t"] += wall
            yield line + "\n"

    last, cpu = run.load_window_cpu(lines(), lambda: node["cpu"], lambda: clock["t"])
    assert json.loads(last) == {"ok": 1}
    assert cpu == 50.0   # 0.5 CPU s over the window's 1.0 s; the 14 s outside it left out
    assert math.isnan(run.load_window_cpu(lines(), None, lambda: clock["t"])[1])
