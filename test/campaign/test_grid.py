"""What a campaign runs (campaign.grid)."""
import dataclasses

import pytest

from dynamic_drive.campaign.grid import POSE_LOCATIONS, grid
from dynamic_drive.campaign.thesis import THESIS_START


def test_full_campaign_runs_the_thesis_speeds_and_repeats_and_the_sweeps_are_separate():
    full = grid("full", "", 0)
    sweeps = grid("sweeps", "", 0)
    assert len(full) == 61 and not any(run.sweep for run in full)
    assert len(sweeps) == 32 and all(run.sweep for run in sweeps)
    assert {r.driver for r in sweeps} == {"listing", "thesis"}
    # --all runs each run once, each to its own bag: --poses's EKF odometry runs are --thesis's line runs on
    # their cells, and the constant policy's RTK runs are --poses's
    every = grid("all", "", 0)
    assert len(every) == (len(full) + len(grid("thesis", "", 0)) + len(grid("poses", "", 0))
                          + len(grid("policies", "", 0)) + len(sweeps) - 3 - 3)
    assert len({r.name for r in every}) == len(every)
    # Table 6's grid: 3 speeds x (Code, Teleop) on the empty world, with the Turtlebot, whose silent IMU leaves
    # its repeats nothing to vary; the Husky's thesis mode reads a noisy IMU: each cell twice, as the thesis ran it
    empty = [r for r in full if r.location == "location1" and r.driver in ("thesis", "teleop")]
    assert sorted({r.speed for r in empty}) == [0.11, 0.15, 0.25] and len(empty) == 6
    assert len([r for r in full if r.location == "location4" and r.driver == "thesis" and r.robot == "husky"]) == 6
    assert {r.robot for r in empty} == {"turtlebot3"}
    assert {r.robot for r in full if r.location != "location1"} == {"husky", "tracked"}
    assert grid("quick", "husky", 0)[0].robot == "husky"   # --robot overrides the thesis's


def test_the_thesis_grid_is_its_columns_with_their_own_start_poses():
    runs = grid("thesis", "", 0)
    code = [r for r in runs if r.driver == "listing"]
    teleop = [r for r in runs if r.driver == "teleop"]
    # the thesis's repeats (location 1: 3, locations 2-4: 2) where a seed can change the run: the Husky's Code
    assert len(code) == 3 + 3 * 3 * 2 and len(teleop) == 3 + 3 * 3
    # free running, a run's timing varies it: every repeat
    free = grid("thesis", "", 0, lockstep=False)
    assert len([r for r in free if r.driver == "teleop"]) == 3 * 3 + 3 * 3 * 2 and len(free) == 90
    location3 = [r for r in code if r.location == "location3" and r.speed == -1.0718]
    assert [r.seed for r in location3] == [0, 1] and location3[0].start == THESIS_START["location3"][1.0718]["code"]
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
    assert {r.pose_source for r in quick if r.driver not in ("teleop", "line")} == {"odom"}
    # make demo shows line mode on RTK with tilt correction too, on the inspection slopes, beside its odometry run
    lines = {(r.location, r.pose_source) for r in quick if r.driver == "line"}
    assert lines == ({(loc, "odom") for loc in ("location1",) + POSE_LOCATIONS}
                     | {("location3", "gnss-rtk"), ("location4", "gnss-rtk")})
    assert len(grid("quick", "", 0, lockstep=True)) == 20   # as many as before; --only location1 still five
    assert {r.location for r in quick if r.driver == "listing"} == {"location1", "location2"}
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


def _drive(robot, seed, traction_noise=None):
    """One second of a turning drive on the empty world with the simulator's defaults (and ``traction_noise``,
    if given): base_link's pose and the IMU's readings at 25 Hz."""
    from dynamic_drive.simulation.drive import TrackDisturbance
    from dynamic_drive.simulation.world import SimConfig, Simulation

    config = SimConfig(robot=robot, seed=seed)
    if traction_noise is not None:
        config = dataclasses.replace(config, disturbance=TrackDisturbance(traction_noise=traction_noise))
    sim = Simulation(config)
    try:
        readings = []
        for _ in range(25):
            sim.set_cmd_vel(0.2, 0.3)
            sim.step(int(round(sim.physics_rate / 25.0)))
            reading = sim.imu()
            readings.append((reading.orientation, reading.angular_velocity, reading.linear_acceleration))
        return sim.pose(), readings
    finally:
        sim.close()


@pytest.mark.parametrize("robot", ["husky", "turtlebot3", "tracked"])
def test_a_repeat_is_left_out_only_where_no_seed_reaches_what_drives_the_robot(robot):
    """seed_changes_course's premises, measured: without traction noise the physics draws nothing from the seed,
    and the IMU's readings change with it exactly when the robot's description gives the IMU errors."""
    from dynamic_drive.campaign.grid import RunSpec, seed_changes_course
    from dynamic_drive.simulation.robots import ROBOTS

    pose, readings = _drive(robot, 0)
    other_pose, other_readings = _drive(robot, 1)
    assert other_pose == pose
    assert (other_readings == readings) == ROBOTS[robot].imu.silent
    teleop = RunSpec("empty", "location1", robot, "teleop", 0.25, 1, 1, 50.0)
    listing = RunSpec("empty", "location1", robot, "listing", 0.25, 1, 1, 50.0)
    assert not seed_changes_course(teleop)
    assert seed_changes_course(listing) == (other_readings != readings)
    assert seed_changes_course(dataclasses.replace(listing, pose_source="gnss-rtk"))   # the fixes' errors


def test_traction_noise_makes_the_seed_reach_even_a_teleop_run():
    from dynamic_drive.campaign.grid import RunSpec, seed_changes_course

    assert _drive("turtlebot3", 0, traction_noise=0.05)[0] != _drive("turtlebot3", 1, traction_noise=0.05)[0]
    teleop = RunSpec("empty", "location1", "turtlebot3", "teleop", 0.25, 1, 1, 50.0, params={"traction_noise": 0.05})
    assert seed_changes_course(teleop)


def test_the_help_text_counts_each_campaigns_runs(capsys):
    import re

    from dynamic_drive.campaign.cli import main

    with pytest.raises(SystemExit):
        main(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    for option, kind in (("--full", "full"), ("--thesis", "thesis"), ("--poses", "poses"),
                         ("--speed-policies", "policies"), ("--sweeps", "sweeps")):
        said = re.search(r"{} (?:(?! --).)*?(\d+) runs".format(option), text)   # up to the next option
        assert said and int(said.group(1)) == len(grid(kind, "", 0)), option
