"""The golden bags (replay.golden) replayed offline the way ``replay_bag`` replays a user's bag (robot_inputs ->
offline -> compare; no master): the cores must reproduce what the bags recorded, and each branch a bag
exercises must notice a 5 % change of the parameters it depends on."""
import math
import os
import subprocess

import pytest

from dynamic_drive import params
from dynamic_drive.orientation import OrientationConfig, OrientationFilter
from dynamic_drive.replay.cli import OUTPUT_KINDS, replay_inputs
from dynamic_drive.replay.compare import Tolerances, compare_outputs
from dynamic_drive.replay.event_bags import read_events, write_events
from dynamic_drive.replay.events import hostile_events
from dynamic_drive.replay.golden import BRANCHES, GOLDEN, lockstep_run
from dynamic_drive.replay.offline import ReplayConfig
from dynamic_drive.replay.robot_inputs import open_inputs

BAGS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bags")
CONTROLLED = [name for name, run in GOLDEN.items() if run.controller() is not None]


def bag(name):
    return os.path.join(BAGS, name + ".bag")


def replay(name, config):
    """(the recorded outputs, the replay's outputs, the replay) of golden bag ``name``."""
    outputs = []
    inputs = open_inputs([bag(name)])
    try:
        done = replay_inputs(inputs, config, outputs.append)
    finally:
        inputs.close()
    return read_events(bag(name), OUTPUT_KINDS), outputs, done


def config_of(name, **changes):
    controller = GOLDEN[name].controller()
    return ReplayConfig(controller=params.replace(controller, **changes) if changes else controller)


def test_every_mode_has_a_golden_bag_and_every_branch_its_parameters():
    modes = {GOLDEN[name].driver for name in CONTROLLED}
    assert modes == {"thesis", "pid", "line", "listing"}
    assert set(BRANCHES) == set(CONTROLLED)


@pytest.mark.parametrize("name", CONTROLLED)
def test_replay_reproduces_the_recording(name):
    recorded, replayed, _ = replay(name, config_of(name))
    differences = compare_outputs(recorded, replayed)
    assert differences.compared["euler"] > 500 and differences.compared["state"] > 500
    # Stated tolerances (Tolerances' defaults): euler_angles is a pure function of its inputs, control2 reruns
    # the same arithmetic on the same inputs in the same order; phases and stop reasons identical.
    assert not differences.beyond(Tolerances()), differences.report(Tolerances())


def test_the_branches_happen_where_the_bags_say():
    phases = {name: {e.text + (" " + e.reason if e.reason else "") for e in read_events(bag(name), ["state"])}
              for name in CONTROLLED}
    assert {"DEVIATION", "RECOVERING", "REALIGNING"} <= phases["slope_thesis"]
    assert {"RECOVERING", "REALIGNING"} <= phases["reverse_thesis"]
    assert "STOPPED e_stop" in phases["e_stop"] and "RECOVERING" in phases["e_stop"]
    assert "STOPPED euler_angles_stale" in phases["stale_imu"] and "TRACKING" in phases["stale_imu"]
    assert {"DEVIATION", "RECOVERING"} <= phases["flat_listing"]
    speeds = {e.values[0] for e in read_events(bag("reverse_thesis"), ["state"]) if e.text != "STOPPED"}
    assert speeds == {-0.5}


@pytest.mark.parametrize("name, parameter", [(name, p) for name in CONTROLLED for p in BRANCHES[name][1]])
@pytest.mark.parametrize("factor", [1.05, 0.95])
def test_a_five_percent_change_of_a_branchs_parameter_fails_the_replay(name, parameter, factor):
    value = GOLDEN[name].controller().value(parameter) * factor
    recorded, replayed, _ = replay(name, config_of(name, **{parameter: value}))
    differences = compare_outputs(recorded, replayed)
    assert differences.beyond(Tolerances()), "{} x{} went unnoticed".format(parameter, factor)


def test_a_changed_deadband_is_reported():
    recorded, replayed, _ = replay("flat_thesis", ReplayConfig(GOLDEN["flat_thesis"].controller(),
                                                               OrientationConfig(deadband=1e-3)))
    assert compare_outputs(recorded, replayed).max_error["euler"] > 1e-6


def test_the_teleop_bag_replays_euler_angles_exactly():
    recorded, replayed, _ = replay("flat_teleop", ReplayConfig())
    differences = compare_outputs(recorded, replayed)
    assert differences.compared["euler"] > 500 and differences.only_in == {"state": "B"}
    assert not differences.beyond(Tolerances())


def test_golden_bags_are_regenerated_identically(tmp_path):
    fresh = lockstep_run(GOLDEN["flat_thesis"])
    path = str(tmp_path / "again.bag")
    write_events(path, fresh)
    again = read_events(path)
    golden = read_events(bag("flat_thesis"))
    assert [(e.kind, e.time) for e in again] == [(e.kind, e.time) for e in golden]
    # Bitwise equal on the machine that made them; another CPU or pybullet build may differ in the last bits.
    worst = max(abs(a - b) for x, y in zip(again, golden) for a, b in zip(x.values, y.values))
    assert worst < 1e-9, worst


def test_hostile_bag_never_produces_nan_and_counts_every_drop():
    events = read_events(bag("hostile"))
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
    path = bag(name)
    info = subprocess.run(["rosbag", "info", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert info.returncode == 0 and "/imu/data" in info.stdout, info.stdout
    check = subprocess.run(["rosbag", "check", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert "does not need any migrations" in check.stdout, check.stdout
    echo = subprocess.run(["rostopic", "echo", "-b", path, "-n", "1", "/imu/data"], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=60)
    assert "orientation" in echo.stdout, echo.stdout
