"""The simulator ends a run when the driving node's drive ends (pybullet_sim ``~end_on_stop``), through ROS:
sim.launch with control2 in line mode on location 4's slope, its own master."""
import re
import shutil
import subprocess
import tempfile

import pytest

from dynamic_drive.campaign.graph import free_port, local_graph_env
from dynamic_drive.simulation.trajectory_file import read_trajectory

DURATION = 60.0   # sim s: the cap a run without ~end_on_stop runs to
SETTLE = 2.0      # sim s: pybullet_sim's ~end_settle default


@pytest.mark.ros
def test_the_simulator_stops_end_settle_after_control2_has_driven_its_distance(tmp_path):
    trajectory = str(tmp_path / "trajectory.csv")
    ros_home, port = tempfile.mkdtemp(prefix="dd_sim_end_"), free_port()
    rates = ["{}:=25".format(name) for name in ("imu_rate", "odom_rate", "clock_rate", "control_rate")]
    try:
        done = subprocess.run(
            ["roslaunch", "-p", str(port), "dynamic_drive", "sim.launch", "world:=inspection",
             "location:=location4", "mode:=line", "speed:=0.5", "distance:=2.0", "end_on_stop:=distance_reached",
             "duration:={}".format(DURATION), "real_time_factor:=0", "lockstep:=true", "trajectory_file:=" + trajectory]
            + rates, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300,
            env=local_graph_env(port, ros_home))
    finally:
        shutil.rmtree(ros_home, ignore_errors=True)
    ended = re.search(r"the drive ended \(distance_reached\) at t = ([0-9.]+) s", done.stdout)
    assert ended, done.stdout[-4000:]
    samples, _ = read_trajectory(trajectory)
    last = samples[-1][0]
    assert last < DURATION / 2, "ran on to t = {} s".format(last)
    assert float(ended.group(1)) + SETTLE <= last + 1e-6 <= float(ended.group(1)) + SETTLE + 0.1
