"""Running a campaign's runs (campaign.runner)."""


from dynamic_drive.campaign.runner import Runner


def test_the_simulators_closing_line_marks_its_end_and_every_line_reaches_the_log():
    import io
    import threading

    class FakeLaunch:
        stdout = io.BytesIO(b"[INFO] pybullet_sim: husky on inspection\n"
                            b"[ERROR] [1.2]: pybullet_sim: the robot left the inspection map at (26.1, -27.0)\n")

    log, ended = io.StringIO(), threading.Event()
    Runner._copy_log(FakeLaunch(), log, ended)
    assert not ended.is_set() and "left the inspection map" in log.getvalue()
    FakeLaunch.stdout = io.BytesIO(b"[INFO] [1.3]: pybullet_sim: simulated 49.30 s in 3.00 s wall\n")
    Runner._copy_log(FakeLaunch(), log, ended)
    assert ended.is_set()


def test_the_simulator_ends_a_run_where_control2_ends_its_drive_only_off_the_thesis_grid(tmp_path):
    # Off the grid control2 stops at its distance (odometry): the simulator is told to end there too. On the
    # thesis's grid (control2 drives on, the simulator ends at the thesis's final) and for Teleop, it is not.
    from dynamic_drive.campaign.grid import RunSpec

    runner = Runner(str(tmp_path), rtf=0.0)

    def end_on_stop(driver, start=None):
        spec = RunSpec("inspection", "location4", "husky", driver, 1.0718, 0, 0, 39.0, start=start)
        return [arg for arg in runner.launch_args(spec, "run.bag", "run.csv", 100.0) if arg.startswith("end_on")]

    assert end_on_stop("line") == ["end_on_stop:=distance_reached"]
    assert end_on_stop("teleop") == []
    assert end_on_stop("listing", start=(-23.0, -27.5, 0.04)) == []


def test_the_tracked_robot_runs_with_its_own_tip_over_guard_and_the_husky_with_control2s_defaults(tmp_path):
    # control2's ~max_roll / ~max_pitch defaults are the Husky's; the tracked robot tips later (robots.tilt_limits),
    # and with the Husky's limits its guard stopped it on the inspection climbs it can take.
    from dynamic_drive.campaign.grid import RunSpec
    from dynamic_drive.control.tilt import TiltConfig
    from dynamic_drive.simulation.robots import ROBOTS, tilt_limits

    runner = Runner(str(tmp_path), rtf=0.0)

    def guard(robot):
        spec = RunSpec("inspection", "location4", robot, "line", 1.0718, 0, 0, 39.0)
        return [arg for arg in runner.launch_args(spec, "run.bag", "run.csv", 100.0) if arg.startswith("max_")]

    roll, pitch = tilt_limits(ROBOTS["tracked"])
    assert guard("tracked") == ["max_roll:={:.3f}".format(roll), "max_pitch:={:.3f}".format(pitch)]
    assert guard("husky") == [] and guard("turtlebot3") == []
    defaults = TiltConfig()
    husky = tilt_limits(ROBOTS["husky"])
    assert (defaults.max_roll, defaults.max_pitch) == (round(husky[0], 2), round(husky[1], 2))
