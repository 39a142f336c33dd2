"""What a campaign runs (campaign.grid)."""
import pytest

from dynamic_drive.campaign.grid import grid
from dynamic_drive.campaign.thesis import THESIS_START


def test_full_campaign_runs_the_thesis_speeds_and_repeats_and_the_sweeps_are_separate():
    full = grid("full", "", 0)
    sweeps = grid("sweeps", "", 0)
    assert len(full) == 82 and not any(run.sweep for run in full)
    assert len(sweeps) == 32 and all(run.sweep for run in sweeps)
    assert {r.driver for r in sweeps} == {"listing", "thesis"}
    assert len(grid("all", "", 0)) == len(full) + len(grid("thesis", "", 0)) + len(sweeps)
    # Table 6's grid: 3 speeds x 3 repeats x (Code, Teleop) on the empty world, with the Turtlebot
    empty = [r for r in full if r.location == "location1" and r.driver in ("thesis", "teleop")]
    assert sorted({r.speed for r in empty}) == [0.11, 0.15, 0.25] and len(empty) == 18
    assert {r.robot for r in empty} == {"turtlebot3"}
    assert {r.robot for r in full if r.location != "location1"} == {"husky", "tracked"}
    assert grid("quick", "husky", 0)[0].robot == "husky"   # --robot overrides the thesis's


def test_the_thesis_grid_is_its_columns_with_their_own_start_poses():
    runs = grid("thesis", "", 0)
    code = [r for r in runs if r.driver == "listing"]
    teleop = [r for r in runs if r.driver == "teleop"]
    assert len(code) == len(teleop) == 3 * 3 + 3 * 3 * 2   # location 1: 3 repeats, 2-4: 2 repeats
    location3 = [r for r in code if r.location == "location3" and r.speed == -1.0718]
    assert len(location3) == 2 and location3[0].start == THESIS_START["location3"][1.0718]["code"]
    assert location3[0].start[2] == pytest.approx(-0.072311)
    assert next(r for r in teleop if r.location == "location3").start[2] > 0.0   # Teleop's column: at +yaw
    ours = [r for r in runs if r.driver in ("thesis", "pid", "line")]
    assert len(ours) == 3 * 12 and all(r.start == THESIS_START[r.location][abs(r.speed)]["code"] for r in ours)
