"""The campaign in lockstep repeats itself exactly: ``experiments --quick --only location1`` (five runs through
the real nodes) reproduces the committed test/campaign/lockstep/summary.json to the last bit, wall times aside.

Made on this machine by the same command; another CPU or pybullet build may differ in the last bits (then
renew it: ``rosrun dynamic_drive experiments --quick --only location1 --out DIR`` and copy DIR/summary.json).
"""
import json
import math
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
COMMITTED = os.path.join(HERE, "lockstep", "summary.json")
NOT_COMPARED = ("wall_s",)   # how long a run took on the wall clock


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b


@pytest.mark.ros
def test_a_lockstep_campaign_reproduces_the_committed_summary_exactly(tmp_path):
    out = str(tmp_path / "campaign")
    done = subprocess.run(["rosrun", "dynamic_drive", "experiments", "--quick", "--only", "location1", "--out", out],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:]
    with open(os.path.join(out, "summary.json")) as handle:
        fresh = json.load(handle)
    with open(COMMITTED) as handle:
        committed = json.load(handle)
    assert [(r["mode"], r["seed"]) for r in fresh] == [(r["mode"], r["seed"]) for r in committed]
    for new, old in zip(fresh, committed):
        assert not new["error"], new["error"]
        for key in old:
            if key not in NOT_COMPARED:
                assert same(new[key], old[key]), "{} run: {} differs ({!r} != {!r})".format(
                    old["mode"], key, new[key] if key != "trajectory" else "...", old[key] if key != "trajectory"
                    else "...")
    with open(os.path.join(out, "campaign.json")) as handle:
        assert json.load(handle)["lockstep"] is True
