"""A ROS graph per run (campaign.graph): master ports and the launcher's processes."""
import os
import socket
import subprocess
import sys
import time

import pytest

from dynamic_drive.campaign import graph
from dynamic_drive.campaign.graph import running


def test_node_pids_finds_the_launchers_descendants_and_running_sees_zombies():
    # a "launcher" with a child and a grandchild, all sleeping
    child = "import subprocess; subprocess.call(['sleep', '30'])"
    launcher = subprocess.Popen([sys.executable, "-c", "import subprocess, sys, time; "
                                 "subprocess.Popen([sys.executable, '-c', {!r}]); time.sleep(30)".format(child)])
    found = []
    try:
        deadline = time.monotonic() + 10.0
        while len(found) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
            found = graph.node_pids(launcher.pid)
        assert len(found) == 2 and launcher.pid not in found
        assert all(running(pid) for pid in found)
    finally:
        for pid in found:
            os.kill(pid, 9)
        launcher.kill()
        launcher.wait()
    assert not running(launcher.pid)
    zombie = subprocess.Popen(["true"])
    deadline = time.monotonic() + 10.0
    while running(zombie.pid) and time.monotonic() < deadline:
        time.sleep(0.01)
    assert os.path.exists("/proc/{}".format(zombie.pid)), "not reaped yet: a zombie"
    assert not running(zombie.pid)
    zombie.wait()


def test_master_ports_are_below_the_ephemeral_range_free_and_never_repeat(monkeypatch):
    low, _ = graph.ephemeral_port_range()
    ports = [graph.free_port() for _ in range(50)]
    assert len(set(ports)) == 50
    assert all(graph.MASTER_PORTS_FROM <= port < low and port != 11311 for port in ports)
    # Two candidate ports, the first in use: the second is handed out, then (none left) an ephemeral one.
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as busy:
        busy.bind(("127.0.0.1", 0))
        taken = busy.getsockname()[1]
        monkeypatch.setattr(graph, "MASTER_PORTS_FROM", taken)
        monkeypatch.setattr(graph, "ephemeral_port_range", lambda: (taken + 2, 65535))
        monkeypatch.setattr(graph, "_ports_handed_out", set())
        if not graph._bindable(taken + 1):
            pytest.skip("port {} is in use on this machine".format(taken + 1))
        assert graph.free_port() == taken + 1
        fallback = graph.free_port()
        assert fallback not in (taken, taken + 1)


def test_a_runs_graph_env_is_local_and_keeps_a_set_openblas(monkeypatch):
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    env = graph.local_graph_env(12345, "/tmp/home")
    assert env["ROS_MASTER_URI"] == "http://127.0.0.1:12345" and env["ROS_HOSTNAME"] == "localhost"
    assert env["ROS_LOG_DIR"] == "/tmp/home/log" and env["OPENBLAS_NUM_THREADS"] == "1"
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "3")
    assert graph.local_graph_env(12345, "/tmp/home")["OPENBLAS_NUM_THREADS"] == "3"
