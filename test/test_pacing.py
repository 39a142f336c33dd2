"""The simulator's pacing (simulation.pacing) and the campaign's process handling (nodes.experiments)."""
import os
import socket
import subprocess
import sys
import time

import pytest

from dynamic_drive.simulation.pacing import InputPacer


def test_an_input_lags_once_it_is_more_than_max_lag_behind():
    pacer = InputPacer(max_lag=0.1)
    assert pacer.lagging(5.0) == []                  # never heard: nothing to wait for
    pacer.heard("euler_angles", 1.00)
    assert pacer.lagging(1.09) == []
    assert pacer.lagging(1.11) == ["euler_angles"]
    pacer.heard("euler_angles", 1.05)
    assert pacer.lagging(1.11) == []


def test_out_of_order_stamps_never_move_an_input_back():
    pacer = InputPacer(max_lag=0.1)
    pacer.heard("euler_angles", 2.0)
    pacer.heard("euler_angles", 1.0)
    assert pacer.lagging(2.05) == []


def test_a_given_up_input_is_not_waited_for_until_heard_again():
    pacer = InputPacer(max_lag=0.1)
    pacer.heard("cmd_vel", 0.0)
    pacer.heard("euler_angles", 0.95)
    assert pacer.lagging(1.0) == ["cmd_vel"]
    pacer.give_up(["cmd_vel"])
    assert pacer.lagging(1.0) == [] and pacer.given_up == {"cmd_vel": 1}
    assert pacer.unheard(["cmd_vel", "euler_angles", "odom"]) == ["odom"]   # given up is not unheard
    pacer.heard("cmd_vel", 1.0)
    assert pacer.lagging(1.2) == ["cmd_vel", "euler_angles"]


def test_pacing_off_never_waits():
    pacer = InputPacer(max_lag=0.0)
    pacer.heard("cmd_vel", 0.0)
    assert pacer.lagging(100.0) == []


def test_full_campaign_is_the_thesis_grid_and_the_sweeps_are_separate():
    experiments = pytest.importorskip("dynamic_drive.nodes.experiments")
    full = experiments.campaign("full", "husky", 0)
    sweeps = experiments.campaign("sweeps", "husky", 0)
    assert len(full) == 74 and not any(run.sweep for run in full)
    assert len(sweeps) == 16 and all(run.sweep for run in sweeps)
    assert len(experiments.campaign("all", "husky", 0)) == len(full) + len(sweeps)
    # Table 6's grid: 3 speeds x 3 repeats x (Code, Teleop) on the empty world
    empty = [r for r in full if r.location == "location1" and r.mode in ("thesis", "teleop")]
    assert sorted({r.speed for r in empty}) == [0.11, 0.15, 0.25] and len(empty) == 18


def test_node_pids_finds_the_launchers_descendants_and_running_sees_zombies():
    experiments = pytest.importorskip("dynamic_drive.nodes.experiments")
    # a "launcher" with a child and a grandchild, all sleeping
    child = "import subprocess; subprocess.call(['sleep', '30'])"
    launcher = subprocess.Popen([sys.executable, "-c", "import subprocess, sys, time; "
                                 "subprocess.Popen([sys.executable, '-c', {!r}]); time.sleep(30)".format(child)])
    found = []
    try:
        deadline = time.monotonic() + 10.0
        while len(found) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
            found = experiments.node_pids(launcher.pid)
        assert len(found) == 2 and launcher.pid not in found
        assert all(experiments._running(pid) for pid in found)
    finally:
        for pid in found:
            os.kill(pid, 9)
        launcher.kill()
        launcher.wait()
    assert not experiments._running(launcher.pid)
    zombie = subprocess.Popen(["true"])
    deadline = time.monotonic() + 10.0
    while experiments._running(zombie.pid) and time.monotonic() < deadline:
        time.sleep(0.01)
    assert os.path.exists("/proc/{}".format(zombie.pid)), "not reaped yet: a zombie"
    assert not experiments._running(zombie.pid)
    zombie.wait()


def test_master_ports_are_below_the_ephemeral_range_free_and_never_repeat(monkeypatch):
    experiments = pytest.importorskip("dynamic_drive.nodes.experiments")
    low, _ = experiments.ephemeral_port_range()
    ports = [experiments.free_port() for _ in range(50)]
    assert len(set(ports)) == 50
    assert all(experiments.MASTER_PORTS_FROM <= port < low and port != 11311 for port in ports)
    # Two candidate ports, the first in use: the second is handed out, then (none left) an ephemeral one.
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as busy:
        busy.bind(("127.0.0.1", 0))
        taken = busy.getsockname()[1]
        monkeypatch.setattr(experiments, "MASTER_PORTS_FROM", taken)
        monkeypatch.setattr(experiments, "ephemeral_port_range", lambda: (taken + 2, 65535))
        monkeypatch.setattr(experiments, "_ports_handed_out", set())
        if not experiments._bindable(taken + 1):
            pytest.skip("port {} is in use on this machine".format(taken + 1))
        assert experiments.free_port() == taken + 1
        fallback = experiments.free_port()
        assert fallback not in (taken, taken + 1)


def test_a_run_whose_robot_left_the_map_is_marked_failed():
    experiments = pytest.importorskip("dynamic_drive.nodes.experiments")
    import io
    import threading

    class FakeLaunch:
        stdout = io.BytesIO(b"[INFO] pybullet_sim: husky on inspection\n"
                            b"[ERROR] [1.2]: pybullet_sim: the robot left the inspection map at (26.1, -27.0), "
                            b"t = 49.3 s; stopping (a heightfield world ends at its edge)\n"
                            b"[INFO] [1.3]: pybullet_sim: simulated 49.30 s in 3.00 s wall\n")

    log, ended, errors = io.StringIO(), threading.Event(), []
    experiments.Runner._copy_log(FakeLaunch(), log, ended, errors)
    assert ended.is_set() and "simulated 49.30" in log.getvalue()
    assert errors == ["the robot left the inspection map at (26.1, -27.0), t = 49.3 s; stopping (a heightfield "
                      "world ends at its edge)"]
