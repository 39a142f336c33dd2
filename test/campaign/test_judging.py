"""Judging a campaign's run from its trajectory file and bag (campaign.judging)."""
import pytest

from dynamic_drive.campaign.grid import RunSpec
from dynamic_drive.campaign.judging import judge
from dynamic_drive.campaign.results import RunSummary
from dynamic_drive.simulation.trajectory_file import DRIVE_ENDED, LEFT_TERRAIN, SHUT_DOWN, write_trajectory


def _run(tmp_path, ending, last_x=12.0):
    """A 10 m Teleop run's summary, judged from a trajectory file that ends ``ending`` at x = ``last_x``."""
    spec = RunSpec("inspection", "location1", "husky", "teleop", 0.5, 1, 1, 10.0)
    summary = RunSummary(spec.world, spec.location, spec.robot, spec.driver, spec.speed, spec.repeat, spec.seed)
    trajectory = str(tmp_path / "run.trajectory.csv")
    samples = [(0.02 * k, last_x * k / 100.0, 0.0, 0.0) for k in range(101)]
    write_trajectory(trajectory, (0.0, 0.0, 0.0), samples, ending)
    judge(spec, summary, str(tmp_path / "run.bag"), trajectory)
    return summary


def test_a_run_the_simulator_ended_as_asked_is_judged_by_its_distance(tmp_path):
    assert _run(tmp_path, DRIVE_ENDED).error == "" and _run(tmp_path, DRIVE_ENDED).distance_m == pytest.approx(12.0)
    assert _run(tmp_path, DRIVE_ENDED, last_x=9.0).error.startswith("stopped 9.00 m along")


def test_a_run_whose_robot_left_the_map_is_failed_by_its_trajectory_files_word_not_a_log_line(tmp_path):
    assert _run(tmp_path, LEFT_TERRAIN).error == "the robot left the inspection map at (12.0, 0.0), t = 2.0 s"


def test_a_run_the_simulator_did_not_end_itself_is_failed(tmp_path):
    assert _run(tmp_path, SHUT_DOWN).error == "the simulator was shut down before the run ended"


def test_ground_truth_is_read_from_a_runs_bag(tmp_path):
    # A run without its trajectory file falls back to the bag rosbag recorded: the package's ROS 1 reader reads it.
    import io
    import math

    import pytest
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry

    from dynamic_drive.campaign.judging import read_ground_truth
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
    from dynamic_drive.campaign.judging import read_stop_reason
    from dynamic_drive.replay.event_bags import write_events
    from dynamic_drive.replay.events import Event

    path = str(tmp_path / "run.bag")
    write_events(path, [Event(k + 1.0, "state", (0.5, 0.0, 0.0, 0.0, k), "DRIVING" if reason == "" else "STOPPED",
                              reason=reason) for k, reason in enumerate(("", "", "distance_reached"))])
    assert read_stop_reason(path) == "distance_reached"
    empty = str(tmp_path / "empty.bag")
    write_events(empty, [])
    assert read_stop_reason(empty) == ""
