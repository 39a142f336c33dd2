"""Running a campaign's runs (campaign.runner)."""


from dynamic_drive.campaign.runner import Runner


def test_a_run_whose_robot_left_the_map_is_marked_failed():
    import io
    import threading

    class FakeLaunch:
        stdout = io.BytesIO(b"[INFO] pybullet_sim: husky on inspection\n"
                            b"[ERROR] [1.2]: pybullet_sim: the robot left the inspection map at (26.1, -27.0), "
                            b"t = 49.3 s; stopping (a heightfield world ends at its edge)\n"
                            b"[INFO] [1.3]: pybullet_sim: simulated 49.30 s in 3.00 s wall\n")

    log, ended, errors = io.StringIO(), threading.Event(), []
    Runner._copy_log(FakeLaunch(), log, ended, errors)
    assert ended.is_set() and "simulated 49.30" in log.getvalue()
    assert errors == ["the robot left the inspection map at (26.1, -27.0), t = 49.3 s; stopping (a heightfield "
                      "world ends at its edge)"]


def test_ground_truth_is_read_from_a_runs_bag(tmp_path):
    # A run without its trajectory file falls back to the bag rosbag recorded: the package's ROS 1 reader reads it.
    import io
    import math

    import pytest
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry

    from dynamic_drive.campaign.runner import read_ground_truth
    from dynamic_drive.replay.ros1_bag import Bag1Writer

    def raw(msg):
        buffer = io.BytesIO()
        msg.serialize(buffer)
        return buffer.getvalue()

    path = str(tmp_path / "run.bag")
    writer = Bag1Writer(path)
    truth = writer.add_connection("/odometry/ground_truth", Odometry._type, Odometry._full_text, Odometry._md5sum,
                                  False)
    start = writer.add_connection("/pybullet_sim/start_pose", PoseStamped._type, PoseStamped._full_text,
                                  PoseStamped._md5sum, True)
    pose = PoseStamped()
    pose.pose.position.x, pose.pose.position.y = 1.0, 2.0
    pose.pose.orientation.z, pose.pose.orientation.w = math.sin(0.25), math.cos(0.25)   # yaw 0.5
    writer.write(start, 1, raw(pose))
    for k in range(3):
        odometry = Odometry()
        odometry.header.stamp.secs = k + 1
        odometry.pose.pose.position.x = 1.0 + k
        odometry.pose.pose.orientation.w = 1.0
        writer.write(truth, (k + 1) * 10 ** 9, raw(odometry))
    writer.close()
    samples, start_pose = read_ground_truth(path)
    assert start_pose == pytest.approx((1.0, 2.0, 0.5))
    assert samples == [(1.0, 1.0, 0.0, 0.0), (2.0, 2.0, 0.0, 0.0), (3.0, 3.0, 0.0, 0.0)]


def test_control2s_last_stop_reason_is_read_from_a_runs_bag(tmp_path):
    # A run that control2 ended at the distance its own odometry measured is not a run cut short by the cap.
    from dynamic_drive.campaign.runner import read_stop_reason
    from dynamic_drive.replay.event_bags import write_events
    from dynamic_drive.replay.events import Event

    path = str(tmp_path / "run.bag")
    write_events(path, [Event(k + 1.0, "state", (0.5, 0.0, 0.0, 0.0, k), "DRIVING" if reason == "" else "STOPPED",
                              reason=reason) for k, reason in enumerate(("", "", "distance_reached"))])
    assert read_stop_reason(path) == "distance_reached"
    empty = str(tmp_path / "empty.bag")
    write_events(empty, [])
    assert read_stop_reason(empty) == ""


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
