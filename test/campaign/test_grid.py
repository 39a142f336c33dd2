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
    # --all runs each run once, each to its own bag: --poses's EKF odometry runs are --thesis's line runs on
    # their cells, and the constant policy's RTK runs are --poses's
    every = grid("all", "", 0)
    assert len(every) == (len(full) + len(grid("thesis", "", 0)) + len(grid("poses", "", 0))
                          + len(grid("policies", "", 0)) + len(sweeps) - 3 - 3)
    assert len({r.name for r in every}) == len(every)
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


def test_the_pose_campaign_runs_line_mode_with_every_pose_source_on_the_slopes():
    from dynamic_drive.campaign.grid import POSE_SOURCES

    runs = grid("poses", "", 0)
    assert len(runs) == 3 * len(POSE_SOURCES) == 18
    assert {r.driver for r in runs} == {"line"}
    assert {r.location for r in runs} == {"location2", "location3", "location4"}
    assert {r.pose_source for r in runs} == set(POSE_SOURCES)
    assert len({r.name for r in runs}) == len(runs)   # each its own bag
    # Every other campaign's control2 runs use the robot's own odometry; Teleop has no pose source.
    quick = grid("quick", "", 0)
    assert {r.pose_source for r in quick if r.driver != "teleop"} == {"odom"}
    assert {r.pose_source for r in quick if r.driver == "teleop"} == {""}


def test_a_runs_pose_source_reaches_sim_launch(tmp_path):
    from dynamic_drive.campaign.runner import Runner

    runs = {r.pose_source: r for r in grid("poses", "", 0) if r.location == "location4"}
    runner = Runner(str(tmp_path), 0.0)
    args = set(runner.launch_args(runs["gnss-rtk-untilted"], "b.bag", "t.csv", 10.0))
    assert {"pose_source:=gnss", "gnss:=rtk", "gnss_tilt_correction:=false", "mode:=line"} <= args
    assert "pose_source:=ground_truth" in runner.launch_args(runs["ground_truth"], "b.bag", "t.csv", 10.0)


def test_the_policy_campaign_runs_line_mode_on_rtk_with_each_speed_policy_and_passes_it_on(tmp_path):
    from dynamic_drive.campaign.runner import Runner
    from dynamic_drive.control.speed_policy import SPEED_POLICIES

    runs = grid("policies", "", 0)
    assert len(runs) == 3 * len(SPEED_POLICIES) == 6
    assert {(r.driver, r.pose_source) for r in runs} == {("line", "gnss-rtk")}
    assert {r.speed_policy for r in runs} == set(SPEED_POLICIES)
    assert len({r.name for r in runs}) == len(runs)
    terrain = next(r for r in runs if r.speed_policy == "terrain" and r.location == "location4")
    constant = next(r for r in runs if r.speed_policy == "constant" and r.location == "location4")
    # its sim-time cap leaves room to drive it all at the terrain policy's slowest
    assert terrain.drive_time > terrain.distance / 0.2 > constant.drive_time
    assert "speed_policy:=terrain" in Runner(str(tmp_path), 0.0).launch_args(terrain, "b.bag", "t.csv", 10.0)
    # the constant policy's run is --poses's RTK run, bag for bag
    poses = {r.name for r in grid("poses", "", 0)}
    assert {r.name for r in runs if r.speed_policy == "constant"} <= poses
    assert next(r for r in grid("quick", "", 0) if r.driver == "teleop").speed_policy == ""


def test_location2_thesis_runs_end_before_the_farm_gate_the_thesis_stopped_at():
    """The thesis's location 2 runs ended 0.9-1.3 m short of the posts of a farm gate across their line. A run
    that drives on past its reading into a post stalls until its sim-time cap and is failed (it happened to the
    1.5692 m/s Code cell with a 1 m margin)."""
    import functools

    import numpy as np

    from dynamic_drive.geometry import along_line, lateral_offset
    from dynamic_drive.simulation.robots import ROBOTS
    from dynamic_drive.simulation.terrain import load_world

    runs = [r for r in grid("thesis", "", 0) if r.location == "location2"]
    vertices = load_world(runs[0].world).mesh.vertices

    @functools.lru_cache(maxsize=None)   # the runs' corridors overlap: each vertex is judged once
    def stands(i):
        """Whether mesh point i stands more than 0.3 m above every point within 0.3 m of it (a post)."""
        near = np.hypot(*(vertices[:, :2] - vertices[i, :2]).T) < 0.3
        return vertices[i, 2] - vertices[near, 2].min() > 0.3

    for run in runs:
        along = along_line(vertices[:, 0], vertices[:, 1], run.start)
        lateral = lateral_offset(vertices[:, 0], vertices[:, 1], run.start)
        # the gate's posts: ahead and within 2 m of the line (the controlled runs' corridor; a post stands 0.75 m
        # either side of it)
        posts = [along[i] for i in np.flatnonzero((along > 0.0) & (abs(lateral) < 2.0)) if stands(i)]
        robot = ROBOTS[run.robot]
        front = robot.chassis_offset_x + robot.chassis_size[0] / 2.0
        assert posts and run.distance + front < min(posts), (run.name, run.distance, min(posts))
