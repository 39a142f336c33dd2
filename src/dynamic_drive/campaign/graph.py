"""A ROS graph of its own for each run: a master port that no other run or node can take, the environment that
points a roslaunch at it, and the processes that roslaunch started (from /proc). ROS-free.
"""
import os
import random
import socket
import threading
from typing import Dict, List, Optional, Set, Tuple

MASTER_PORTS_FROM = 20000    # masters take ports from here up to the kernel's ephemeral range
_ports_handed_out: Set[int] = set()
_ports_lock = threading.Lock()


def ephemeral_port_range() -> Tuple[int, int]:
    """The kernel's range for ports bound to 0 (/proc/sys/net/ipv4/ip_local_port_range)."""
    try:
        with open("/proc/sys/net/ipv4/ip_local_port_range") as handle:
            low, high = (int(value) for value in handle.read().split())
        return low, high
    except (OSError, ValueError):
        return 32768, 60999   # Linux's default


def _bindable(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        try:
            sock.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def free_port() -> int:
    """A TCP port for a run's ROS master: free on 127.0.0.1 now, never handed out twice by this process, and
    below the kernel's ephemeral range.

    Every node binds its XML-RPC and TCPROS servers to port 0, that is to a port of the ephemeral range: a
    master port taken from there could be bound by another run's node before rosmaster starts (seen once in
    74 runs: "Unable to start XML-RPC server, port ... is already in use", the run lost). Below the range
    only a program asking for that very port can take it. 11311, a user's own roscore, is left alone.
    """
    low, _ = ephemeral_port_range()
    below = range(MASTER_PORTS_FROM, max(MASTER_PORTS_FROM, low))
    with _ports_lock:
        for port in random.SystemRandom().sample(below, min(1000, len(below))):
            if port != 11311 and port not in _ports_handed_out and _bindable(port):
                _ports_handed_out.add(port)
                return port
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:   # no room below the range
            sock.bind(("127.0.0.1", 0))
            port = sock.getsockname()[1]
        _ports_handed_out.add(port)
        return port


def local_graph_env(port: int, ros_home: str) -> Dict[str, str]:
    """This process's environment for a ROS graph of its own: master on 127.0.0.1:``port``, ROS_HOME and logs
    in ``ros_home``. localhost keeps the graph independent of how the machine's hostname resolves; one OpenBLAS
    thread (unless set) spares roslaunch, which imports numpy, the thread pool that sim.launch spares its nodes."""
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:{}".format(port), ROS_HOME=ros_home,
               ROS_LOG_DIR=os.path.join(ros_home, "log"), ROS_HOSTNAME="localhost")
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    return env


def _stat_fields(pid: int) -> Optional[List[bytes]]:
    """The fields of /proc/PID/stat after the command name (state, ppid, ...), or None if it is gone."""
    try:
        with open("/proc/{}/stat".format(pid), "rb") as handle:
            stat = handle.read()
    except OSError:
        return None
    return stat[stat.rindex(b")") + 2:].split()   # the command name may hold spaces and parentheses


def node_pids(launcher: int) -> Dict[int, bytes]:
    """The processes roslaunch ``launcher`` started (from /proc), with their command lines; not the master."""
    children: Dict[int, List[int]] = {}
    for entry in os.listdir("/proc"):
        fields = _stat_fields(int(entry)) if entry.isdigit() else None
        if fields is not None:
            children.setdefault(int(fields[1]), []).append(int(entry))
    found: Dict[int, bytes] = {}
    todo = list(children.get(launcher, []))
    while todo:
        pid = todo.pop()
        todo.extend(children.get(pid, []))
        try:   # only the descendants' command lines are read
            with open("/proc/{}/cmdline".format(pid), "rb") as handle:
                command = handle.read()
        except OSError:   # exited meanwhile
            continue
        if b"rosmaster" not in command:
            found[pid] = command
    return found


def running(pid: int) -> bool:
    """Whether process ``pid`` exists and has not exited (a zombie has)."""
    fields = _stat_fields(pid)
    return fields is not None and fields[0] != b"Z"


