#!/usr/bin/env python3
"""make bench: latency, CPU, simulation speed, replay throughput, memory. Writes bench/results.json and
docs/benchmarks.md (``python bench/run.py --render`` rewrites the latter from the former alone).

Every figure is the median of --repeats runs (spread = min..max), measured now on this machine; each ROS
measurement starts with 1 s of warm-up that is not counted. Run it on an idle machine: the load average
before and after is recorded with the results.
"""
import argparse
import contextlib
import json
import math
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import timeit
from typing import Any, Callable, Dict, Iterable, List, Optional, Tuple

from ros_probe import LOAD_END, LOAD_START  # bench/, this script's folder

from dynamic_drive.campaign.graph import free_port, local_graph_env, node_pids
from dynamic_drive.campaign.grid import CAMPAIGN_RATES, NODE_DEFAULT_RATES
from dynamic_drive.files import atomic_write

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "results.json")
DOCUMENT = os.path.join(os.path.dirname(HERE), "docs", "benchmarks.md")
# What each key of results.json measures (docs/benchmarks.md lists them in this order).
# The issues' speed targets: key -> (at least / at most, bound, the statistic judged: "every run" is the worst).
TARGETS: Dict[str, Tuple[str, float, str]] = {
    "sim_rtf_inspection": ("at least", 20.0, "median"),
    "campaign_quick_wall_s": ("at most", 90.0, "max"),
    "campaign_full_wall_s": ("at most", 600.0, "max"),
    "control2_cpu_percent": ("at most", 3.0, "max"),
    "replay_offline_x_realtime": ("at least", 1000.0, "min"),
}
KEYS = {
    "euler_core_us_per_msg": "the orientation core alone, per IMU message (pure Python, no ROS)",
    "control_core_us_per_tick": "the control core alone, per tick of line mode, ticks back to back",
    "control_core_us_per_tick_at_50hz": "the same tick's CPU time when made every 20 ms with the thread asleep "
                                        "between, as control2's timer makes it (median of 300): the gap to the "
                                        "back-to-back figure is what the sleeps cost each tick's start",
    "euler_latency_ms_p50": "IMU message published (stamp = send time) -> its `euler_angles` received, through "
                            "ROS on localhost, at 100 Hz and 1 kHz input",
    "euler_latency_ms_p99": "the same, 99th percentile",
    "euler_messages_1khz": "IMU messages sent and `euler_angles` received in a 1 kHz window",
    "euler_cpu_percent_1khz": "euler_angles' CPU at 1 kHz input, per cent of one core (/proc)",
    "euler_cpu_percent_100hz": "the same at 100 Hz",
    "control_latency_ms_p99": "a step in `euler_angles` published -> the first `cmd_vel` that moves with it "
                              "(bounded by the 20 ms timer period)",
    "control_latency_ms_p50": "the same, median",
    "control_period_ms": "control2's `cmd_vel` period at `~rate` 50",
    "control2_cpu_percent": "control2's CPU at 50 Hz",
    "rospy_floor_cpu_percent": "the same probe against `bench/rospy_floor.py`: control2's subscriptions with "
                               "callbacks that return at once and a Twist published by a 50 Hz `rospy.Timer`, "
                               "nothing else (what rospy alone costs for that wiring here)",
    "control2_200hz": "deviation of the `cmd_vel` inter-arrival time from the 5 ms period at `~rate` 200, and CPU",
    "stall_zero_twist_ms": "last `euler_angles` message -> first zero Twist, `~sensor_timeout` 0.2 s",
    "sim_rtf_physics_only": "the simulator's physics alone on the inspection world (no ROS), x real time",
    "physics_cpu_s_per_sim_s": "CPU s of the physics alone per simulated s (a constant 0.8 m/s command at 25 Hz, no "
                               "ROS) for each world's robot from a start of the campaigns, at the simulator's "
                               "settings (the worlds' step, 200 Bullet iterations) and, `_earlier`, at the 240 Hz and "
                               "10 iterations it had before (issue 25)",
    "sim_rtf_inspection": "the simulator with euler_angles and control2 (line mode) in the loop on the inspection "
                          "world, flat out at the nodes' default rates (`roslaunch dynamic_drive sim.launch "
                          "real_time_factor:=0 ...`, so with SCHED_BATCH nodes)",
    "sim_rtf_inspection_normal_scheduling": "the same with `batch_nodes:=false`",
    "sim_rtf_inspection_pinned": "the same launched as `taskset -c 1 chrt --batch 0 roslaunch ... sim_cpus:=0` "
                                 "(the simulator alone on the first CPU)",
    "sim_rtf_inspection_campaign_rates": "as `sim_rtf_inspection`, at the campaign's 25 Hz rates",
    "sim_rtf_inspection_lockstep": "as `sim_rtf_inspection` (node rates) and `..._campaign_rates`, in lockstep "
                                   "(`lockstep:=true`: each control tick's command before the next step)",
    "graph_cpu_s_per_sim_s": "CPU seconds of every process of that launch (simulator, nodes, master, rosout) per "
                             "simulated second of its 40 s run, start-up included, at both rate sets",
    "replay_offline_x_realtime": "`replay_bag` on a 400 s recording with 12 000 IMU messages (30 Hz) and as many "
                                 "commands, pid mode at 30 Hz: bag seconds per second of the replay itself "
                                 "(reading, the cores, outputs.bag, summary.json; no plot)",
    "replay_bag_wall_s": "the same `rosrun dynamic_drive replay_bag` from start to exit, plot included",
    "memory_mb": "peak resident memory of each node",
    "campaign_quick_wall_s": "one `experiments --quick` (`make demo`'s campaign; lockstep, 2 jobs) from start to "
                             "exit, with the count of runs and failed runs, the mean wall time of one run and "
                             "`physics_floor_s`: what its runs' physics alone would take on its 2 CPUs (each run's "
                             "simulated s x `physics_cpu_s_per_sim_s` of its world, start, robot and speed, halved)",
    "campaign_full_wall_s": "one `experiments --full` (lockstep, 2 jobs) from start to exit (once: it takes "
                            "minutes), with the count of runs and failed runs, the mean wall time of one run "
                            "(`run_wall_s_mean`: runs x it / workers estimates a cluster's wall time) and its "
                            "`physics_floor_s`",
}


def percentile(values: List[float], q: float) -> float:
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    index = min(len(ordered) - 1, max(0, int(math.ceil(q / 100.0 * len(ordered))) - 1))
    return ordered[index]


def cpu_ticks() -> Tuple[int, int]:
    """(steal, total) clock ticks of all CPUs so far, from /proc/stat. Steal is time this VM wanted to run
    but its hypervisor ran another guest: every wall-clock figure here stretches with it."""
    with open("/proc/stat") as handle:
        ticks = [int(value) for value in handle.readline().split()[1:9]]   # user .. steal
    return ticks[7], sum(ticks)


def steal_percent(before: Tuple[int, int], after: Tuple[int, int]) -> float:
    total = after[1] - before[1]
    return 100.0 * (after[0] - before[0]) / total if total > 0 else float("nan")


def summary(values: List[float]) -> Dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values), "runs": len(values)}


class Master:
    """A roscore of its own on a free port, with a private ROS_HOME."""

    def __init__(self) -> None:
        self.port = free_port()
        self.home = tempfile.mkdtemp(prefix="dd_bench_")
        self.env = local_graph_env(self.port, self.home)
        self.proc = subprocess.Popen(["roscore", "-p", str(self.port)], env=self.env, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.time() + 30
        while time.time() < deadline:
            if subprocess.run(["rosparam", "get", "/rosdistro"], env=self.env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode == 0:
                return
            time.sleep(0.3)
        raise RuntimeError("roscore did not start")

    def node(self, *args: str) -> subprocess.Popen:
        """``rosrun dynamic_drive ARGS`` on this master."""
        return self.process("rosrun", "dynamic_drive", *args)

    def process(self, *command: str) -> subprocess.Popen:
        return subprocess.Popen(list(command), env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)

    def close(self) -> None:
        os.killpg(self.proc.pid, 2)
        self.proc.wait(timeout=20)


def node_pid(parent: subprocess.Popen, name: str) -> int:
    """The process running node ``name`` started by ``parent``, from /proc: ``parent`` itself once rosrun has
    exec'd the node, or a descendant (roslaunch's children). Never a node of the same name elsewhere on the
    machine (another bench, a leftover of an interrupted one)."""
    deadline = time.time() + 20
    while time.time() < deadline:
        candidates = node_pids(parent.pid)
        with contextlib.suppress(OSError), open("/proc/{}/cmdline".format(parent.pid), "rb") as handle:
            candidates[parent.pid] = handle.read()
        for pid, command in sorted(candidates.items()):
            if re.search(r"/{}(\x00|$)".format(re.escape(name)), command.decode(errors="replace")):
                return pid
        time.sleep(0.2)
    raise RuntimeError("node {} did not start under process {}".format(name, parent.pid))


def cpu_seconds(pid: int) -> float:
    """Time on a CPU (s) so far of the threads that process ``pid`` has now, from their schedstat (nanoseconds;
    /proc/PID/stat's utime and stime are counted in scheduler ticks). A window must not span a thread's end."""
    total_ns = 0
    for task in os.listdir("/proc/{}/task".format(pid)):
        with contextlib.suppress(OSError), open("/proc/{}/task/{}/schedstat".format(pid, task)) as handle:
            total_ns += int(handle.read().split()[0])
    return total_ns * 1e-9


def peak_rss_mb(pid: int) -> float:
    with open("/proc/{}/status".format(pid)) as handle:
        for line in handle:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def probe(master: Master, *args: str, pid: Optional[int] = None) -> Tuple[dict, float]:
    """Run bench/ros_probe.py: (its JSON result, the CPU per cent of one core that process ``pid`` used while
    the probe's load ran, between its LOAD_START and LOAD_END lines; nan without ``pid``). The probe's
    connection and warm-up are outside that window: they are start-up, not the node at its rate."""
    proc = subprocess.Popen([sys.executable, os.path.join(HERE, "ros_probe.py"), *args], env=master.env,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    timer = threading.Timer(600.0, proc.kill)
    timer.start()
    try:
        assert proc.stdout is not None
        node_cpu = (lambda: cpu_seconds(pid)) if pid is not None else None
        last, cpu = load_window_cpu(proc.stdout, node_cpu, time.perf_counter)
        proc.wait()
    finally:
        timer.cancel()
    if proc.returncode != 0:
        raise RuntimeError("ros_probe.py {} exited {}".format(" ".join(args), proc.returncode))
    return json.loads(last), cpu


def load_window_cpu(lines: Iterable[str], node_cpu: Optional[Callable[[], float]],
                    clock: Callable[[], float]) -> Tuple[str, float]:
    """Read a probe's output ``lines``: (its last line that is not a window mark, the CPU per cent of one core
    that ``node_cpu`` (CPU seconds so far) grew by between the LOAD_START and LOAD_END lines, over ``clock``'s
    seconds between them; nan without ``node_cpu`` or without both marks)."""
    start: Optional[Tuple[float, float]] = None
    cpu, last = float("nan"), ""
    for line in lines:
        line = line.strip()
        if line == LOAD_START:
            if node_cpu is not None and start is None:
                start = (node_cpu(), clock())
        elif line == LOAD_END:
            if node_cpu is not None and start is not None:
                cpu = (node_cpu() - start[0]) / (clock() - start[1]) * 100.0
        elif line:
            last = line
    return last, cpu


def measure_node(node_args: List[str], probe_args: List[str], script: Optional[str] = None
                 ) -> Tuple[dict, float, float]:
    """Start one node (``rosrun dynamic_drive NODE_ARGS``, or the Python ``script`` with NODE_ARGS as its
    arguments) on a master of its own, run the probe against it: (probe result, CPU % over the probe's load
    window, peak RSS MB)."""
    master = Master()
    node = None
    try:
        if script:
            node, name = master.process(sys.executable, script, *node_args), os.path.basename(script)
        else:
            node, name = master.node(*node_args), node_args[0]
        pid = node_pid(node, name)
        time.sleep(2.0)
        result, cpu = probe(master, *probe_args, pid=pid)
        return result, cpu, peak_rss_mb(pid)
    finally:   # the node too when the probe fails: in a session of its own, nothing else would end it
        if node is not None:
            node.terminate()
        master.close()


def bench_rospy_floor(rate: float, seconds: float) -> Dict[str, float]:
    """bench/rospy_floor.py under control2's probe: what rospy costs for control2's wiring with callbacks that
    do nothing, the part of control2_cpu_percent that no change of ours can remove."""
    _, cpu, _ = measure_node(["_rate:={}".format(rate)], ["control", str(rate), str(seconds)],
                             script=os.path.join(HERE, "rospy_floor.py"))
    return {"cpu_percent": cpu}


def bench_euler(rate: float, seconds: float) -> Dict[str, float]:
    result, cpu, rss = measure_node(["euler_angles", "_queue_size:=1000"], ["euler", str(rate), str(seconds)])
    latency = [v * 1000.0 for v in result["latency_s"]]
    return {"p50_ms": percentile(latency, 50), "p99_ms": percentile(latency, 99), "cpu_percent": cpu,
            "sent": result["sent"], "received": result["received"], "rss_mb": rss}


def bench_control(rate: float, seconds: float) -> Dict[str, float]:
    result, cpu, rss = measure_node(["control2", "_autostart:=true", "_mode:=pid", "_speed:=0.5",
                                     "_rate:={}".format(rate), "_kd:=0.0"], ["control", str(rate), str(seconds)])
    reaction = [v * 1000.0 for v in result["reaction_s"]]
    period_ms = result["period_s"] * 1000.0
    jitter = [abs(g * 1000.0 - period_ms) for g in result["gaps_s"]]
    return {"reaction_p50_ms": percentile(reaction, 50), "reaction_p99_ms": percentile(reaction, 99),
            "period_ms": period_ms, "jitter_p50_ms": percentile(jitter, 50), "jitter_p99_ms": percentile(jitter, 99),
            "cpu_percent": cpu, "rss_mb": rss}


def bench_stall(seconds: float) -> Dict[str, float]:
    """control2 (sensor_timeout 0.2 s, 50 Hz): the last euler_angles message -> the first zero Twist."""
    result, _, _ = measure_node(["control2", "_autostart:=true", "_speed:=0.5", "_sensor_timeout:=0.2"],
                                ["stall", "100", str(seconds)])
    delays = [v * 1000.0 for v in result["zero_after_s"]]
    return {"p50_ms": percentile(delays, 50), "max_ms": max(delays), "stalls": float(result["cycles"]),
            "stopped": float(len(delays))}


def python_loop_s() -> float:
    """Seconds this machine's Python takes for a fixed loop (ten million additions; best of three): a scale for
    comparing figures measured on different machines, or on one VM whose host was busier one day than another."""
    def loop() -> None:
        total = 0
        for value in range(10_000_000):
            total += value
    return min(timeit.repeat(loop, number=1, repeat=3))


def bench_core() -> Dict[str, float]:
    from dynamic_drive.control.config import ControlConfig, ControllerConfig
    from dynamic_drive.control.controller import StraightLineController
    from dynamic_drive.orientation import OrientationFilter

    core = OrientationFilter()
    q = (0.01, 0.02, math.sin(0.2), math.cos(0.2))
    clock = [0.0]

    def imu() -> None:
        clock[0] += 0.001
        core.on_imu(q[0], q[1], q[2], q[3], 0.0, clock[0])

    controller = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode="line")))
    controller.set_yaw_initial(0.0)

    def tick() -> None:
        clock[0] += 0.02
        controller.on_euler(0.0, 0.0, 0.001, clock[0])
        controller.on_odom(clock[0], 0.01, clock[0])
        controller.step(clock[0])

    timeit.timeit(imu, number=2000)   # warm-up, not counted
    return {"euler_core_us": min(timeit.repeat(imu, number=20000, repeat=5)) / 20000 * 1e6,
            "control_core_us": min(timeit.repeat(tick, number=20000, repeat=5)) / 20000 * 1e6,
            "control_core_us_at_50hz": paced_cpu_us(tick, 0.02, 300)}


def paced_cpu_us(call: Callable[[], None], period: float, calls: int) -> float:
    """Median CPU time (us, this thread's) of one ``call`` made every ``period`` s, the thread asleep between:
    as a node's timer runs it, each call starting with the caches and predictors that the sleep left it."""
    times = []
    for _ in range(calls):
        time.sleep(period)
        start = time.thread_time_ns()
        call()
        times.append((time.thread_time_ns() - start) * 1e-3)
    return statistics.median(times)


def bench_physics(seconds: float) -> float:
    from dynamic_drive.simulation.world import SimConfig, Simulation

    sim = Simulation(SimConfig(world="inspection", location="location4"))
    try:
        steps = int(seconds * sim.physics_rate)
        start = time.perf_counter()
        for k in range(steps):
            if k % 5 == 0:
                sim.set_cmd_vel(1.0, 0.02 * math.sin(k / 500.0))
            sim.step()
            if k % 5 == 0:
                sim.imu()
        return seconds / (time.perf_counter() - start)
    finally:
        sim.close()


# The settings the simulator had before it took the worlds' own (issue 25): Bullet's 240 Hz and 10 iterations.
EARLIER_PHYSICS = {"physics_rate": 240.0, "solver_iterations": 10}
# The thesis's robot on a start of each world the campaigns drive on.
PHYSICS_CASES = (("empty", "location1", "turtlebot3"), ("agriculture", "location2", "husky"),
                 ("inspection", "location3", "husky"), ("inspection", "location4", "husky"))


def physics_cpu_s_per_sim_s(world: str, location: str, robot: str, speed: float = 0.8, seconds: float = 10.0,
                            **settings: float) -> float:
    """CPU seconds of the physics alone per simulated second (Simulation.step, ``speed`` m/s commanded at the
    campaign's 25 Hz; no ROS, no sensors) for ``robot`` from ``location``'s start, at the simulator's settings
    or those ``settings`` (SimConfig fields) change."""
    from dynamic_drive.simulation.world import SimConfig, Simulation

    sim = Simulation(SimConfig(world=world, location=location, robot=robot, **settings))
    try:
        steps = int(seconds * sim.physics_rate)
        per_command = max(1, int(round(sim.physics_rate / CAMPAIGN_RATES["control_rate"])))
        start = time.process_time()
        for k in range(steps):
            if k % per_command == 0:
                sim.set_cmd_vel(speed, 0.0)
            sim.step()
        return (time.process_time() - start) / seconds
    finally:
        sim.close()


def bench_physics_cost() -> Dict[str, float]:
    """:func:`physics_cpu_s_per_sim_s` of each PHYSICS_CASES at the simulator's settings and at EARLIER_PHYSICS."""
    costs = {}
    for world, location, robot in PHYSICS_CASES:
        name = "{}_{}_{}".format(world, location, robot)
        costs[name] = physics_cpu_s_per_sim_s(world, location, robot)
        costs[name + "_earlier"] = physics_cpu_s_per_sim_s(world, location, robot, **EARLIER_PHYSICS)
    return costs


def physics_floor_s(runs: List[Dict[str, Any]], jobs: int) -> float:
    """The wall time (s) a campaign's ``runs`` (summary.json's rows) would take on ``jobs`` CPUs if the
    simulator did nothing but its physics: each run's simulated seconds at its own world's, start's, robot's and
    speed's physics cost, spread evenly; nothing else of the graph, no start-up."""
    costs: Dict[Tuple[Any, ...], float] = {}
    total = 0.0
    for run in runs:
        key = (run["world"], run["location"], run["robot"], run["speed"])
        if key not in costs:
            costs[key] = physics_cpu_s_per_sim_s(run["world"], run["location"], run["robot"], float(run["speed"]),
                                                 seconds=5.0)
        total += float(run["sim_s"]) * costs[key]
    return total / jobs


def bench_sim_with_nodes(seconds: float, rates: Dict[str, float], extra: Tuple[str, ...] = (),
                         pinned: bool = False) -> Dict[str, float]:
    """The simulator flat out with euler_angles and control2 (line mode) on the inspection world, at ``rates``
    (sim.launch args), plus the launch args ``extra``. ``pinned``: the simulator alone on the first CPU this
    process may use, roslaunch and every other process of the graph on the others (docs/simulator.md's recipe).
    CPU: every process of the launch (they are all reaped children of this one), per sim s."""
    port = free_port()
    home = tempfile.mkdtemp(prefix="dd_bench_")
    env = local_graph_env(port, home)
    prefix: List[str] = []
    if pinned:
        cpus = sorted(os.sched_getaffinity(0))
        prefix = ["taskset", "-c", ",".join(str(c) for c in cpus[1:]), "chrt", "--batch", "0"]
        extra = extra + ("sim_cpus:={}".format(cpus[0]),)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.Popen(prefix + ["roslaunch", "-p", str(port), "dynamic_drive", "sim.launch", "world:=inspection",
                                      "location:=location4", "mode:=line", "speed:=1.0", "real_time_factor:=0",
                                      "duration:={}".format(seconds)]
                            + ["{}:={:g}".format(name, rate) for name, rate in sorted(rates.items())] + list(extra),
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    rss = float("nan")
    pid = node_pid(proc, "pybullet_sim")
    output = []
    for line in proc.stdout:
        output.append(line)
        if "simulated" in line and os.path.exists("/proc/{}".format(pid)):
            rss = peak_rss_mb(pid)
    proc.wait()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    shutil.rmtree(home, ignore_errors=True)
    match = re.search(r"simulated ([0-9.]+) s in ([0-9.]+) s wall", "".join(output))
    if not match:
        raise RuntimeError("no real-time factor in the simulator's output:\n" + "".join(output[-20:]))
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    sim_seconds = float(match.group(1))
    return {"rtf": sim_seconds / float(match.group(2)), "rss_mb": rss, "cpu_s_per_sim_s": cpu / sim_seconds}


def bench_replay(seconds: float = 400.0, rate: float = 30.0) -> Dict[str, float]:
    """A 400 s recording with a 30 Hz IMU (12 000 messages) and its 30 Hz commands, replayed by replay_bag with
    control2 in pid mode at 30 Hz: bag seconds per wall second of the replay itself (reading the bag, the cores,
    outputs.bag and summary.json; ``--no-plot``), and the wall time of the whole command (Python's start, the
    plot)."""
    import io

    from dynamic_drive.replay import cli
    from dynamic_drive.replay.event_bags import write_events
    from dynamic_drive.replay.events import Event

    folder = tempfile.mkdtemp(prefix="dd_bench_")
    path = os.path.join(folder, "recording.bag")
    events = []
    yaw = 0.0
    for k in range(int(seconds * rate)):
        t = 1.0 + k / rate
        events.append(Event(t, "imu", (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2), 2.6e-7), frame="base_link"))
        events.append(Event(t, "cmd_vel", (0.5, 0.01 * math.sin(t))))
        yaw += (0.01 * math.sin(t) + 0.001) / rate
    write_events(path, events)
    flags = [path, "--mode", "pid", "--param", "rate={}".format(rate), "--no-progress"]
    args = cli.parser().parse_args(flags + ["--no-plot"])
    out = os.path.join(folder, "out")
    os.makedirs(out)
    start = time.perf_counter()
    if cli.run(args, out, io.StringIO()) != 0:
        raise RuntimeError("the replay benchmark's replay failed")
    elapsed = time.perf_counter() - start
    with open(os.path.join(out, "summary.json")) as handle:
        done = json.load(handle)
    if done["messages"]["imu"]["used"] != int(seconds * rate) or done["outputs"]["state"] < int(seconds * rate) - 1:
        raise RuntimeError("the replay benchmark did not replay every message: {}".format(done["messages"]))
    start = time.perf_counter()
    subprocess.run(["rosrun", "dynamic_drive", "replay_bag", *flags, "--out", os.path.join(folder, "command")],
                   check=True, stdout=subprocess.DEVNULL)
    command = time.perf_counter() - start
    shutil.rmtree(folder, ignore_errors=True)
    return {"x_realtime": seconds / elapsed, "command_wall_s": command}


CAMPAIGN_JOBS = 2   # experiments' default --jobs, which bench_campaign runs with


def bench_campaign(kind: str, out: str = "") -> Dict[str, float]:
    """Wall time of one ``experiments --KIND`` (once: it takes minutes), from start to exit; its results stay in
    ``out`` if given."""
    keep = bool(out)
    out = out or tempfile.mkdtemp(prefix="dd_{}_".format(kind))
    start = time.perf_counter()
    proc = subprocess.run(["rosrun", "dynamic_drive", "experiments", "--" + kind, "--out", out],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    wall = time.perf_counter() - start
    with open(os.path.join(out, "summary.json")) as handle:
        runs = json.load(handle)
    walls = [r["wall_s"] for r in runs if not r.get("error")]
    result = dict(summary([wall]), total_runs=len(runs), failed_runs=sum(1 for r in runs if r.get("error")),
                  exit_status=proc.returncode, run_wall_s_mean=statistics.fmean(walls) if walls else None,
                  physics_floor_s=physics_floor_s(runs, CAMPAIGN_JOBS))
    if not keep:
        shutil.rmtree(out, ignore_errors=True)
    return result


def repeat(fn: Callable[[], Dict[str, float]], times: int) -> Dict[str, Dict[str, float]]:
    runs = [fn() for _ in range(times)]
    return {key: summary([r[key] for r in runs]) for key in runs[0]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=10.0, help="length of each ROS load window, s")
    parser.add_argument("--no-campaign", action="store_true",
                        help="skip campaign_quick_wall_s and campaign_full_wall_s (one `experiments --quick` and "
                             "one `--full`: most of the bench's time)")
    parser.add_argument("--campaign-out", default="", help="keep the --full campaign's results in this folder")
    parser.add_argument("--render", action="store_true", help="measure nothing: rewrite docs/benchmarks.md from "
                                                              "bench/results.json")
    args = parser.parse_args()
    if args.render:
        with open(RESULTS) as handle:
            write_atomically(DOCUMENT, document(json.load(handle)))
        return
    load_before = os.getloadavg()
    loop_before = python_loop_s()
    ticks_started = cpu_ticks()
    started = time.time()
    results: Dict[str, object] = {}
    print("core ...", flush=True)
    core = repeat(bench_core, args.repeats)
    print("euler_angles at 100 Hz and 1 kHz ...", flush=True)
    e100 = repeat(lambda: bench_euler(100.0, args.seconds), args.repeats)
    e1k = repeat(lambda: bench_euler(1000.0, args.seconds), args.repeats)
    print("control2 at 50 Hz and 200 Hz ...", flush=True)
    c50 = repeat(lambda: bench_control(50.0, args.seconds), args.repeats)
    c200 = repeat(lambda: bench_control(200.0, args.seconds), args.repeats)
    floor = repeat(lambda: bench_rospy_floor(50.0, args.seconds), args.repeats)
    print("stalled sensor ...", flush=True)
    stalls = repeat(lambda: bench_stall(max(9.0, args.seconds)), args.repeats)
    print("simulator ...", flush=True)
    ticks_sim = cpu_ticks()
    physics = summary([bench_physics(20.0) for _ in range(args.repeats)])
    physics_cost = repeat(bench_physics_cost, args.repeats)
    with_nodes = repeat(lambda: bench_sim_with_nodes(40.0, NODE_DEFAULT_RATES), args.repeats)
    # The same without sim.launch's flat-out SCHED_BATCH for the nodes, and pinned (needs a second CPU).
    normal_scheduling = repeat(lambda: bench_sim_with_nodes(40.0, NODE_DEFAULT_RATES, ("batch_nodes:=false",)),
                               args.repeats)
    pinned = (repeat(lambda: bench_sim_with_nodes(40.0, NODE_DEFAULT_RATES, pinned=True), args.repeats)
              if len(os.sched_getaffinity(0)) > 1 else {"rtf": None})
    campaign_rates = repeat(lambda: bench_sim_with_nodes(40.0, CAMPAIGN_RATES), args.repeats)
    lockstep = repeat(lambda: bench_sim_with_nodes(40.0, NODE_DEFAULT_RATES, ("lockstep:=true",)), args.repeats)
    lockstep_campaign_rates = repeat(lambda: bench_sim_with_nodes(40.0, CAMPAIGN_RATES, ("lockstep:=true",)),
                                     args.repeats)
    steal = {"simulator": steal_percent(ticks_sim, cpu_ticks())}
    print("offline replay ...", flush=True)
    replays = [bench_replay() for _ in range(args.repeats)]
    replay_speed = summary([r["x_realtime"] for r in replays])
    replay_command = summary([r["command_wall_s"] for r in replays])
    results.update({
        "euler_core_us_per_msg": core["euler_core_us"], "control_core_us_per_tick": core["control_core_us"],
        "control_core_us_per_tick_at_50hz": core["control_core_us_at_50hz"],
        "euler_latency_ms_p50": {"100hz": e100["p50_ms"], "1khz": e1k["p50_ms"]},
        "euler_latency_ms_p99": {"100hz": e100["p99_ms"], "1khz": e1k["p99_ms"]},
        "euler_messages_1khz": {"sent": e1k["sent"], "received": e1k["received"]},
        "euler_cpu_percent_1khz": e1k["cpu_percent"], "euler_cpu_percent_100hz": e100["cpu_percent"],
        "control_latency_ms_p99": c50["reaction_p99_ms"], "control_latency_ms_p50": c50["reaction_p50_ms"],
        "control_period_ms": c50["period_ms"], "control2_cpu_percent": c50["cpu_percent"],
        "rospy_floor_cpu_percent": floor["cpu_percent"],
        "control2_200hz": {"jitter_p50_ms": c200["jitter_p50_ms"], "jitter_p99_ms": c200["jitter_p99_ms"],
                           "cpu_percent": c200["cpu_percent"]},
        "stall_zero_twist_ms": {"p50": stalls["p50_ms"], "max": stalls["max_ms"], "stalls": stalls["stalls"],
                                "stopped": stalls["stopped"]},
        "sim_rtf_physics_only": physics, "physics_cpu_s_per_sim_s": physics_cost,
        "sim_rtf_inspection": with_nodes["rtf"],
        "sim_rtf_inspection_normal_scheduling": normal_scheduling["rtf"],
        "sim_rtf_inspection_pinned": pinned["rtf"],
        "sim_rtf_inspection_campaign_rates": campaign_rates["rtf"],
        "sim_rtf_inspection_lockstep": {"node_rates": lockstep["rtf"],
                                        "campaign_rates": lockstep_campaign_rates["rtf"]},
        "graph_cpu_s_per_sim_s": {"node_rates": with_nodes["cpu_s_per_sim_s"],
                                  "campaign_rates": campaign_rates["cpu_s_per_sim_s"]},
        "replay_offline_x_realtime": replay_speed, "replay_bag_wall_s": replay_command,
        "memory_mb": {"euler_angles": e1k["rss_mb"], "control2": c50["rss_mb"], "pybullet_sim": with_nodes["rss_mb"]},
    })
    if args.no_campaign:
        results["campaign_quick_wall_s"] = results["campaign_full_wall_s"] = None   # not measured (--no-campaign)
    else:
        ticks_campaign = cpu_ticks()
        for kind, out in (("quick", ""), ("full", args.campaign_out)):
            print("experiments --{} (one run of the campaign) ...".format(kind), flush=True)
            results["campaign_{}_wall_s".format(kind)] = bench_campaign(kind, out)
        steal["campaign"] = steal_percent(ticks_campaign, cpu_ticks())
    steal["whole_bench"] = steal_percent(ticks_started, cpu_ticks())
    results["machine"] = {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(),
                          "python": platform.python_version(), "platform": platform.platform(),
                          "load_before": load_before, "load_after": os.getloadavg(), "steal_percent": steal,
                          "python_loop_s": {"before": loop_before, "after": python_loop_s()},
                          "repeats": args.repeats, "window_s": args.seconds, "bench_wall_s": time.time() - started,
                          "warm_up": "1 s before each ROS window and 2000 calls before core timings, not counted"}
    results["machine"]["commit"] = subprocess.run(["git", "-C", HERE, "describe", "--always", "--dirty"],
                                                  stdout=subprocess.PIPE, text=True, check=False).stdout.strip()
    write_atomically(RESULTS, json.dumps(results, indent=1))
    write_atomically(DOCUMENT, document(results))
    print(render(results))


def write_atomically(path: str, text: str) -> None:
    """``path`` appears complete or not at all (files.atomic_write)."""
    with atomic_write(path) as handle:
        handle.write(text)


def document(results: Dict[str, object]) -> str:
    """docs/benchmarks.md: what each key measures, and the figures of ``results`` (bench/results.json)."""
    machine = results["machine"]
    assert isinstance(machine, dict)
    lines = ["# Benchmarks", "",
             "Generated from [`bench/results.json`](../bench/results.json) by `python bench/run.py --render`; "
             "`make bench` measures anew on the machine it runs on and rewrites both (one `--quick` and one "
             "`--full` campaign included, most of its time; `python bench/run.py --no-campaign` skips them). "
             "Each figure is the median of {} runs (min..max); {}. Latencies go through ROS on localhost, "
             "each node in its own process on its own master; CPU is per cent of one core: the node's threads' "
             "time on a CPU (/proc/PID/task/*/schedstat) over the probe's load window, its connection and warm-up "
             "left out. "
             "`make soak` runs the same harness with 60 s load windows, without the campaigns.".format(
                 machine["repeats"], machine["warm_up"]),
             "", render(results), "", verdicts(results), "",
             "Measured at commit `{}`.".format(machine.get("commit", "unknown")), "", "| key | what it measures |",
             "|---|---|"]
    lines += ["| `{}` | {} |".format(key, meaning) for key, meaning in KEYS.items()]
    lines += ["", "`machine.steal_percent`: the share of all CPU time that the hypervisor gave to other guests "
              "during the simulator figures, the campaign and the whole bench; on a shared VM the same work runs "
              "at different speeds from one hour to the next, and steal shows only part of that.", ""]
    return "\n".join(lines)


def floor(results: Dict[str, object], key: str) -> Optional[float]:
    """What target ``key``'s floor gives, the part no change of the measured code can remove (None: no floor,
    or not measured): the physics-only real-time factor for ``sim_rtf_inspection``, a campaign's
    ``physics_floor_s``, rospy's own CPU for control2's wiring (``rospy_floor_cpu_percent``) for
    ``control2_cpu_percent`` (medians)."""
    source = {"sim_rtf_inspection": "sim_rtf_physics_only", "control2_cpu_percent": "rospy_floor_cpu_percent"}
    if key in source:
        value = results.get(source[key])
        return float(value["median"]) if isinstance(value, dict) and "median" in value else None
    value = results.get(key)
    if key.startswith("campaign_") and isinstance(value, dict) and value.get("physics_floor_s") is not None:
        return float(value["physics_floor_s"])
    return None


def verdicts(results: Dict[str, object]) -> str:
    """The targets (TARGETS) against ``results``, as a markdown table, with each one's floor."""
    lines = ["| target | measured | verdict | floor |", "|---|---|---|---|"]
    for key, (sense, bound, statistic) in TARGETS.items():
        value = results.get(key)
        lowest = floor(results, key)
        shown = "-" if lowest is None else "{:.3g}".format(lowest)
        if not isinstance(value, dict) or statistic not in value:
            lines.append("| `{}` {} {:g} | not measured | - | {} |".format(key, sense, bound, shown))
            continue
        measured = float(value[statistic])
        met = measured >= bound if sense == "at least" else measured <= bound
        lines.append("| `{}` {} {:g} ({}) | {:.3g} | {} | {} |".format(
            key, sense, bound, "every run" if statistic != "median" else "median", measured,
            "met" if met else "NOT met", shown))
    lines += ["", "Floor: the part of a figure that no change to our code around it can remove (medians): for the "
              "simulator its physics by itself at its settings, no ROS, no start-up (`sim_rtf_physics_only`; a "
              "campaign's `physics_floor_s`); for control2 rospy alone with control2's wiring "
              "(`rospy_floor_cpu_percent`). A target beyond its floor is out of reach of that code: for the "
              "simulator only cheaper physics would reach it (`physics_cpu_s_per_sim_s`: the settings it had before "
              "issue 25 cost a fraction of today's), for control2 a faster machine or a lighter client library "
              "than rospy."]
    return "\n".join(lines)


def render(results: Dict[str, object]) -> str:
    """The figures of ``results`` as a markdown table, and the machine they were measured on."""
    def cell(value: object) -> str:
        if isinstance(value, dict) and "median" in value:
            return "{:.3g} ({:.3g}..{:.3g})".format(value["median"], value["min"], value["max"])
        if isinstance(value, dict):
            return ", ".join("{} {}".format(k, cell(v)) for k, v in value.items())
        if value is None:
            return "not measured"
        return "{:.3g}".format(value) if isinstance(value, float) else str(value)

    lines = ["| figure | median (min..max) |", "|---|---|"]
    for key, value in results.items():
        if key != "machine":
            lines.append("| `{}` | {} |".format(key, cell(value)))
    m = results["machine"]
    lines.append("\n{} cores, Python {}, {}, {}; load before {:.2f}; CPU time taken by the hypervisor (steal): "
                 "{}.".format(m["cores"], m["python"], m["platform"], m["date"], m["load_before"][0],
                              ", ".join("{} {:.0f} %".format(k.replace("_", " "), v)
                                        for k, v in m["steal_percent"].items())))
    if "python_loop_s" in m:   # results measured before this scale was
        lines[-1] += (" Ten million Python additions took {before:.2f} s before the bench and {after:.2f} s after "
                      "(the machine's speed: `machine.python_loop_s`).".format(**m["python_loop_s"]))
    return "\n".join(lines)


if __name__ == "__main__":
    main()
