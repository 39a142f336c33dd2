"""Judging a campaign's run from what it left behind: the simulator's trajectory file (the ground truth and how
the run ended, :mod:`~dynamic_drive.simulation.trajectory_file`) and the run's bag (control2's slip estimates and
stop reason; the ground truth when there is no trajectory file), into its
:class:`~dynamic_drive.campaign.results.RunSummary`."""
import os
from typing import Iterator, List, Optional, Tuple

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry

from dynamic_drive.campaign.grid import RunSpec
from dynamic_drive.campaign.results import (
    RunSummary,
    drive_span,
    during,
    largest_window_mean,
    slip_error,
    summarise,
    time_to_distance,
)
from dynamic_drive.campaign.validation import thesis_reading
from dynamic_drive.control.states import DISTANCE_REACHED
from dynamic_drive.geometry import Line, yaw_from_quaternion
from dynamic_drive.msg import ControllerState, SlipEstimate
from dynamic_drive.replay.ros1_bag import Bag1Reader
from dynamic_drive.simulation.trajectory_file import LEFT_TERRAIN, SHUT_DOWN, read_run_ending, read_trajectory
from dynamic_drive.teleop import TELEOP

SHORT_OF_DISTANCE = 0.5   # m: a run that ends this much short of its distance hit its cap: failed
SHORT_RUN = "stopped "    # how such a run's error begins
# A drive control2 ended at its odometry's distance is a drive of that distance when the robot is truly at least
# this share short of it (odometry's own error on these slopes is a few per cent); further short, its wheels spun.
ODOMETRY_SHORTFALL = 0.1


def _bag_messages(path: str, wanted: Tuple[str, ...]) -> Iterator[Tuple[str, bytes]]:
    """(topic, serialised message) of a bag's messages on the ``wanted`` topics, in the bag's order."""
    with Bag1Reader(path) as reader:
        topics = {c.id: c.topic for c in reader.connections if c.topic in wanted}
        for connection, _, raw in reader.messages(list(topics)):
            yield topics[connection], raw


def read_ground_truth(path: str) -> Tuple[List[Tuple[float, float, float, float]], Optional[Line]]:
    """Ground-truth samples (t, x, y, yaw) and the start pose (x, y, yaw) of a run's bag (rosbag record's)."""
    samples = []
    start = None
    for topic, raw in _bag_messages(path, ("/odometry/ground_truth", "/pybullet_sim/start_pose")):
        if topic == "/pybullet_sim/start_pose":
            pose = PoseStamped().deserialize(raw).pose
            q = pose.orientation
            start = (pose.position.x, pose.position.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        else:
            odometry = Odometry().deserialize(raw)
            p, q = odometry.pose.pose.position, odometry.pose.pose.orientation
            samples.append((odometry.header.stamp.to_sec(), p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w)))
    return samples, start


def read_slip(path: str) -> Tuple[List[Tuple[float, float, bool]], List[Tuple[float, float]]]:
    """control2's side-slip estimates (t, lateral m/s, valid) and the ground truth's sideways speed (t, m/s: its
    twist is in base_link) of a run's bag."""
    estimates, truth = [], []
    for topic, raw in _bag_messages(path, ("/control2/slip", "/odometry/ground_truth")):
        if topic == "/control2/slip":
            slip = SlipEstimate().deserialize(raw)
            estimates.append((slip.header.stamp.to_sec(), slip.lateral_velocity, slip.valid))
        else:
            odometry = Odometry().deserialize(raw)
            truth.append((odometry.header.stamp.to_sec(), odometry.twist.twist.linear.y))
    return estimates, truth


def read_stop_reason(path: str) -> str:
    """The stop reason of control2's last state in a run's bag ("" if it has none)."""
    reason = ""
    for _, raw in _bag_messages(path, ("/control2/state",)):
        reason = ControllerState().deserialize(raw).stop_reason
    return reason


def judge(spec: RunSpec, summary: RunSummary, bag: str, trajectory: str) -> None:
    """Fill ``summary`` from the run's ``bag`` and ``trajectory`` file: its distance, finish, slip figures and
    reading on the thesis's grid, and its error if it failed (an error already set, e.g. a timeout, is kept)."""
    if os.path.exists(trajectory):
        samples, start = read_trajectory(trajectory)
        ending = read_run_ending(trajectory)
    else:   # the simulator did not end the run itself (timed out, interrupted): what its bag recorded
        (samples, start), ending = read_ground_truth(bag), None
    if start is None:
        summary.error = summary.error or "bag has no start pose"
        return
    if ending == LEFT_TERRAIN and samples:
        _, x, y, _ = samples[-1]
        summary.error = summary.error or "the robot left the {} map at ({:.1f}, {:.1f}), t = {:.1f} s".format(
            spec.world, x, y, samples[-1][0])
    elif ending == SHUT_DOWN:
        summary.error = summary.error or "the simulator was shut down before the run ended"
    summarise(summary, samples, start)
    summary.finish_s = time_to_distance(samples, start, spec.distance)
    if spec.pose_source:
        # Over the drive, from the first move to the finish: past it, the simulator's end_settle lets the
        # robot roll on where no drive is (at location 4, tipping into the dip past the line's end).
        span = drive_span(samples, start, spec.distance)
        estimated, true = read_slip(bag)
        estimates, truth = during(estimated, span), during(true, span)
        summary.slip_valid_share, summary.slip_rms_error, summary.slip_max = slip_error(estimates, truth)
        summary.true_slip_max = largest_window_mean(truth)
    # Short of its distance is a failed run (the sim-time cap ended it), unless control2 ended its drive
    # there itself: off the thesis's grid it stops at the distance its own odometry measured, which on
    # slipping wheels is a little short of the true one, as on a robot.
    if not summary.error and summary.distance_m < spec.distance - SHORT_OF_DISTANCE:
        if spec.start is None and spec.driver != TELEOP and read_stop_reason(bag) == DISTANCE_REACHED:
            if summary.distance_m < (1.0 - ODOMETRY_SHORTFALL) * spec.distance:
                summary.error = ("control2 ended its drive at its odometry's {:.2f} m, {:.2f} m along: its "
                                 "wheels spun".format(spec.distance, summary.distance_m))
        else:
            summary.error = SHORT_RUN + "{:.2f} m along of its {:.2f} m (the run's sim-time cap)".format(
                summary.distance_m, spec.distance)
    if spec.start is not None:   # a cell of the thesis's own grid: read it where the thesis's final is
        reading = thesis_reading(spec.location, spec.speed, spec.driver, [(x, y) for _, x, y, _ in samples])
        if reading is None:
            summary.error = summary.error or "never as far along as the thesis's final"
        else:
            summary.thesis_reading = list(reading)
