"""The golden bags (replay.golden), replayed offline through the cores (replay.compare, replay.bagio; no
master): the cores must reproduce what the golden bags recorded."""
import math
import os
import subprocess

import pytest

from dynamic_drive import params
from dynamic_drive.orientation import OrientationConfig, OrientationFilter
from dynamic_drive.replay.bagio import read_events, write_events
from dynamic_drive.replay.compare import replay_events
from dynamic_drive.replay.events import hostile_events
from dynamic_drive.replay.golden import GOLDEN, lockstep_run

BAGS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bags")
CONTROLLED = [name for name, run in GOLDEN.items() if run.control() is not None]


@pytest.mark.parametrize("name", CONTROLLED)
def test_replay_reproduces_the_recording(name):
    report = replay_events(read_events(os.path.join(BAGS, name + ".bag")), GOLDEN[name].control())
    assert report.euler_compared > 500 and report.state_compared > 500
    # Stated tolerances: euler_angles is a pure function of its inputs (1e-9 rad); control2 reruns the same
    # arithmetic on the same inputs in the same order (1e-6 rad/s, 1e-6 m), phases identical.
    assert report.within(euler_tol=1e-9, angular_tol=1e-6, linear_tol=1e-9, lateral_tol=1e-6), report


def test_teleop_bag_replays_euler_angles_exactly():
    report = replay_events(read_events(os.path.join(BAGS, "flat_teleop.bag")))
    assert report.euler_compared > 500 and report.euler_missing == 0 and report.euler_max_error <= 1e-9


@pytest.mark.parametrize("name, change", [
    ("flat_thesis", {"speed": 0.45}),
    ("inspection_line", {"k_cross": 2.0}),
    ("inspection_line", {"ki_cross": 0.0}),
])
def test_a_changed_controller_parameter_is_reported(name, change):
    """The comparison can fail: one changed gain makes the replay differ from the recording."""
    changed = params.replace(GOLDEN[name].control(), **change)
    assert not replay_events(read_events(os.path.join(BAGS, name + ".bag")), changed).within()


def test_a_changed_deadband_is_reported():
    report = replay_events(read_events(os.path.join(BAGS, "flat_thesis.bag")), GOLDEN["flat_thesis"].control(),
                           OrientationConfig(deadband=1e-3))
    assert report.euler_max_error > 1e-6


def test_golden_bags_are_regenerated_identically(tmp_path):
    fresh = lockstep_run(GOLDEN["flat_thesis"])
    path = str(tmp_path / "again.bag")
    write_events(path, fresh)
    again = read_events(path)
    golden = read_events(os.path.join(BAGS, "flat_thesis.bag"))
    assert [(e.kind, e.time) for e in again] == [(e.kind, e.time) for e in golden]
    # Bitwise equal on the machine that made them; another CPU or pybullet build may differ in the last bits.
    worst = max(abs(a - b) for x, y in zip(again, golden) for a, b in zip(x.values, y.values))
    assert worst < 1e-9, worst


def test_hostile_bag_never_produces_nan_and_counts_every_drop():
    events = read_events(os.path.join(BAGS, "hostile.bag"))
    core = OrientationFilter()
    for e in events:
        if e.kind == "cmd_vel":
            core.on_cmd_vel(e.values[0], e.values[1], e.time)
        elif e.kind == "imu":
            out = core.on_imu(*e.values, e.time)
            if out is not None:
                assert all(math.isfinite(v) for v in (out.roll, out.pitch, out.yaw))
    imu = [e for e in events if e.kind == "imu"]
    assert core.accepted + core.dropped == len(imu)
    assert core.dropped == sum(core.rejected.values()) and len(core.rejected) == 4
    assert core.cmd_rejected > 0
    stamps = [e.time if e.stamp is None else e.stamp for e in imu]
    assert sum(1 for a, b in zip(stamps, stamps[1:]) if b < a) == 1     # the header stamps jump back once
    assert len(events) == len(hostile_events())


@pytest.mark.ros
@pytest.mark.parametrize("name", sorted(list(GOLDEN) + ["hostile"]))
def test_ros_tools_read_the_bags(name):
    path = os.path.join(BAGS, name + ".bag")
    info = subprocess.run(["rosbag", "info", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert info.returncode == 0 and "/imu/data" in info.stdout, info.stdout
    check = subprocess.run(["rosbag", "check", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert "does not need any migrations" in check.stdout, check.stdout
    echo = subprocess.run(["rostopic", "echo", "-b", path, "-n", "1", "/imu/data"], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=60)
    assert "orientation" in echo.stdout, echo.stdout
