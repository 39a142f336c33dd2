"""``experiments``: the thesis's chapter 5 campaign in the simulator, through the real ROS graph.

Every run is ``sim.launch`` (use_sim_time, the simulator stepping as fast as it can) on its own ROS master
port, "Code" (``controller:=true``, a control2 mode) or "Teleop" (``controller:=false``), recorded to a bag.
The bags are then read back and summarised by :mod:`dynamic_drive.analysis`: ``summary.json``,
``summary.csv``, ``tables.md`` (printed) and PNG plots in ``--out``.
"""
import argparse
import concurrent.futures
import contextlib
import io
import json
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Set, TextIO, Tuple

from dynamic_drive.analysis import RunSummary, load_summary, plot_runs, summarise, tables_markdown, write_summary
from dynamic_drive.angles import yaw_from_quaternion
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.terrain import load_world

THESIS_SPEEDS_EMPTY = (0.11, 0.15, 0.25)
THESIS_SPEEDS_SLOPES = (0.8053, 1.0718, 1.5692)
MODES = ("teleop", "thesis", "pid", "line")
# Message rates of the campaign's runs, Hz (sim time). Each message costs the flat-out graph ~0.1 ms of CPU
# (send, wake-up, receive, in three Python nodes and rosbag record), which at the nodes' defaults (IMU,
# control and odometry 50 Hz, /clock 100 Hz) was 70 % of the campaign's time. 25 Hz is still 2.5 times the
# thesis's own rate (its euler_angles republished at 10 Hz), and /clock at the control rate still gives
# control2's timer every tick (rospy timers wake on /clock); README: the two sets compared.
CAMPAIGN_RATES = {"imu_rate": 25.0, "control_rate": 25.0, "odom_rate": 25.0, "clock_rate": 25.0}
NODE_DEFAULT_RATES = {"imu_rate": 50.0, "control_rate": 50.0, "odom_rate": 50.0, "clock_rate": 100.0}
LOCATIONS = (("empty", "location1"), ("agriculture", "location2"), ("inspection", "location3"),
             ("inspection", "location4"))


@dataclass
class RunSpec:
    world: str
    location: str
    robot: str
    mode: str
    speed: float          # signed: negative = reverse (location 3)
    repeat: int
    seed: int
    distance: float
    gain: float = 0.2
    deadband: float = 1e-5
    sweep: str = ""       # "gain" or "deadband" for the tuning sweeps

    @property
    def name(self) -> str:
        extra = "_{}_{:g}".format(self.sweep, self.sweep_value) if self.sweep else ""
        return "{}_{}_{}_{}_{:.4f}_r{}{}".format(self.world, self.location, self.robot, self.mode, abs(self.speed),
                                                self.repeat, extra)

    @property
    def sweep_value(self) -> float:
        return {"gain": self.gain, "deadband": self.deadband}.get(self.sweep, float("nan"))

    @property
    def drive_time(self) -> float:
        # plus the time lost to the drive controller's acceleration ramp
        return self.distance / abs(self.speed) + abs(self.speed) / (2.0 * ROBOTS[self.robot].max_linear_accel)


def campaign(kind: str, robot: str, seed: int) -> List[RunSpec]:
    """The runs of --quick, --full, --sweeps or --all (full and sweeps)."""
    runs: List[RunSpec] = []

    def add(world: str, location: str, speeds: Sequence[float], repeats: int, modes: Sequence[str],
            robot_name: str = robot) -> None:
        loc = load_world(world).locations[location]
        for speed in speeds:
            for repeat in range(repeats):
                for mode in modes:
                    runs.append(RunSpec(world, location, robot_name, mode, loc.sign * speed, repeat,
                                        seed + repeat, loc.distance))

    if kind == "quick":
        add("empty", "location1", (0.25,), 1, MODES)
        for world, location in LOCATIONS[1:]:
            add(world, location, (1.0718,), 1, MODES)
    elif kind in ("full", "all"):
        add("empty", "location1", THESIS_SPEEDS_EMPTY, 3, ("thesis", "teleop"))
        add("empty", "location1", THESIS_SPEEDS_EMPTY, 1, ("pid", "line"))
        for world, location in LOCATIONS[1:]:
            add(world, location, THESIS_SPEEDS_SLOPES, 2, ("thesis", "teleop"))
            add(world, location, (1.0718,), 1, ("pid", "line"))
        for world, location in LOCATIONS[2:]:
            add(world, location, (1.0718,), 1, MODES, robot_name="tracked")
    if kind in ("sweeps", "all"):
        loc = load_world("empty").locations["location1"]
        for gain in (0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7):      # thesis Fig 5.4
            runs.append(RunSpec("empty", "location1", robot, "thesis", 0.25, 0, seed, loc.distance, gain=gain,
                                sweep="gain"))
        for exponent in range(2, 10):                               # thesis Fig 5.5: 1e-2 .. 1e-9
            runs.append(RunSpec("empty", "location1", robot, "thesis", 0.25, 0, seed, loc.distance,
                                deadband=10.0 ** -exponent, sweep="deadband"))
    return runs


def _rates_text(rates: Dict[str, float]) -> str:
    return ("IMU {imu_rate:g} Hz, control {control_rate:g} Hz, odometry {odom_rate:g} Hz, "
            "/clock {clock_rate:g} Hz".format(**rates))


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


def _running(pid: int) -> bool:
    """Whether process ``pid`` exists and has not exited (a zombie has)."""
    fields = _stat_fields(pid)
    return fields is not None and fields[0] != b"Z"


def read_bag(path: str) -> Tuple[List[Tuple[float, float, float, float]], Optional[Tuple[float, float, float]]]:
    """Ground-truth samples (t, x, y, yaw) and the start pose (x, y, yaw) of a run's bag."""
    import rosbag  # ROS's own reader: the bags are written by rosbag record

    samples = []
    start = None
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(["/odometry/ground_truth", "/pybullet_sim/start_pose"]):
            q = msg.pose.pose.orientation if topic == "/odometry/ground_truth" else msg.pose.orientation
            p = msg.pose.pose.position if topic == "/odometry/ground_truth" else msg.pose.position
            yaw = yaw_from_quaternion(q.x, q.y, q.z, q.w)
            if topic == "/pybullet_sim/start_pose":
                start = (p.x, p.y, yaw)
            else:
                samples.append((msg.header.stamp.to_sec(), p.x, p.y, yaw))
    return samples, start


class Runner:
    """Runs RunSpecs as roslaunch processes, each with its own master, ROS_HOME and bag."""

    def __init__(self, out_dir: str, rtf: float, keep_logs: bool = False,
                 rates: Optional[Dict[str, float]] = None) -> None:
        self.out_dir = out_dir
        self.bag_dir = os.path.join(out_dir, "bags")
        self.log_dir = os.path.join(out_dir, "logs")
        os.makedirs(self.bag_dir, exist_ok=True)
        os.makedirs(self.log_dir, exist_ok=True)
        self.rtf = rtf
        self.rates = dict(CAMPAIGN_RATES if rates is None else rates)
        self.keep_logs = keep_logs
        self.processes = {}
        self.cleanups: List[threading.Thread] = []
        self.lock = threading.Lock()
        self.interrupted = False

    def run(self, spec: RunSpec) -> RunSummary:
        summary = RunSummary(spec.world, spec.location, spec.robot, spec.mode, spec.speed, spec.repeat, spec.seed,
                             sweep=spec.sweep, sweep_value=spec.sweep_value)
        if self.interrupted:
            summary.error = "not run (interrupted)"
            return summary
        bag = os.path.join(self.bag_dir, spec.name + ".bag")
        summary.bag = os.path.relpath(bag, self.out_dir)
        for stale in (bag, bag + ".active"):
            if os.path.exists(stale):
                os.remove(stale)
        port = free_port()
        ros_home = tempfile.mkdtemp(prefix="dd_run_")
        env = local_graph_env(port, ros_home)
        code = spec.mode != "teleop"
        # The simulator ends the run 2 s after the robot is `distance` along its start line (control2 stops it
        # there in Code runs; Teleop drives on); `duration` only caps a run that never gets there.
        sim_duration = 2.0 * spec.drive_time + 20.0
        args = ["roslaunch", "-p", str(port), "dynamic_drive", "sim.launch",
                "world:=" + spec.world, "location:=" + spec.location, "robot:=" + spec.robot,
                "controller:=" + ("true" if code else "false"), "speed:={:.6f}".format(spec.speed),
                "mode:=" + (spec.mode if code else "thesis"), "gain:={:g}".format(spec.gain),
                "deadband:={:g}".format(spec.deadband), "seed:={}".format(spec.seed),
                "distance:={:.3f}".format(spec.distance),
                "end_distance:={:.3f}".format(spec.distance),
                "duration:={:.3f}".format(sim_duration), "real_time_factor:={:g}".format(self.rtf),
                "record:=" + bag] + ["{}:={:g}".format(name, rate) for name, rate in sorted(self.rates.items())]
        log_path = os.path.join(self.log_dir, spec.name + ".log")
        started = time.monotonic()
        # Generous: the simulator runs several times faster than real time even on a loaded machine.
        wall_limit = 60.0 + sim_duration * (1.0 / self.rtf if self.rtf > 0 else 0.5)
        analysed = threading.Event()   # the log may be deleted (successful run) only once the bag is read
        log = open(log_path, "w")   # noqa: SIM115 -- closed by _clean_up, which may outlive this call
        try:
            proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                                    start_new_session=True)
        except OSError as error:
            summary.error = "could not start roslaunch: {}".format(error)
            log.close()
            shutil.rmtree(ros_home, ignore_errors=True)
            return summary
        sim_ended = threading.Event()
        sim_errors: List[str] = []
        reader = threading.Thread(target=self._copy_log, args=(proc, log, sim_ended, sim_errors), daemon=True)
        reader.start()
        with self.lock:
            self.processes[spec.name] = proc
        try:
            self._wait(proc, started + wall_limit, sim_ended)
        except subprocess.TimeoutExpired:
            summary.error = "timed out after {:.0f} s wall (see {})".format(wall_limit, log_path)
            self._stop(proc)
        # roslaunch may still be stopping its master: let it finish while this job starts the next run.
        cleanup = threading.Thread(target=self._clean_up, args=(spec.name, proc, reader, log, ros_home, summary,
                                                                analysed))
        cleanup.start()
        with self.lock:
            self.cleanups.append(cleanup)
        try:
            summary.wall_s = time.monotonic() - started
            if self.interrupted and not summary.error:
                summary.error = "interrupted"
            if sim_errors and not summary.error:
                summary.error = sim_errors[0]
            self._finish_bag(bag)
            if not os.path.exists(bag):
                summary.error = summary.error or "no bag written (see {})".format(log_path)
                return summary
            samples, start = read_bag(bag)
            if start is None:
                summary.error = summary.error or "bag has no start pose"
                return summary
            summarise(summary, samples, start)
            return summary
        except Exception as error:   # one failed run must not stop the campaign
            summary.error = summary.error or "{}: {}".format(type(error).__name__, error)
            return summary
        finally:
            analysed.set()

    def _clean_up(self, name: str, proc: subprocess.Popen, reader: threading.Thread, log: TextIO, ros_home: str,
                  summary: RunSummary, analysed: threading.Event) -> None:
        """After a run: reap roslaunch (stopping it if it hangs), close and maybe delete the log, drop ROS_HOME."""
        try:
            proc.wait(timeout=20.0)
        except subprocess.TimeoutExpired:
            self._stop(proc)
        with self.lock:
            self.processes.pop(name, None)
        reader.join(timeout=5.0)
        log.close()
        shutil.rmtree(ros_home, ignore_errors=True)
        analysed.wait()
        if not summary.error and not self.keep_logs and os.path.exists(log.name):
            os.remove(log.name)

    def finish(self) -> None:
        """Wait for every run's clean-up (roslaunch exits, logs closed)."""
        with self.lock:
            cleanups, self.cleanups = self.cleanups, []
        for cleanup in cleanups:
            cleanup.join()

    @staticmethod
    def _copy_log(proc: subprocess.Popen, log: TextIO, sim_ended: threading.Event, sim_errors: List[str]) -> None:
        """roslaunch's output into the run's log; flags the simulator's exit (it is the run's required node)
        and collects the errors that spoil the run (the robot left the map) into ``sim_errors``."""
        try:
            for line in io.TextIOWrapper(proc.stdout, errors="replace"):
                log.write(line)
                if "pybullet_sim: the robot left the" in line:
                    sim_errors.append(line.split("pybullet_sim: ", 1)[1].strip())
                if "pybullet_sim: simulated" in line or "REQUIRED process [pybullet_sim" in line:
                    sim_ended.set()   # its closing log line, or roslaunch's word that it died
        except ValueError:   # the log was closed: a node outlived roslaunch and still holds the pipe
            pass

    @staticmethod
    def _wait(proc: subprocess.Popen, deadline: float, sim_ended: threading.Event) -> None:
        """Wait until roslaunch exits, or its bag recorder once the run is over; TimeoutExpired after ``deadline``.

        Once the simulator has ended the run, every node is sent SIGINT at once: roslaunch would wait for the
        simulator's own exit and then stop the nodes one after another (measured: 2.2 s per run, a fifth of
        a short run). rosbag record closes its bag on SIGINT as it does when roslaunch stops it; once it has
        exited the bag is complete, and the rest (the other nodes' rospy shutdown, roslaunch stopping its
        master and server, ~0.7 s more) need not hold up the job's next run: see _clean_up.
        """
        recorder: Optional[List[int]] = None
        while True:
            try:
                proc.wait(timeout=0.02)
                return
            except subprocess.TimeoutExpired:
                if time.monotonic() > deadline:
                    raise
            if not sim_ended.is_set():
                continue
            if recorder is None:
                nodes = node_pids(proc.pid)
                for pid in nodes:
                    with contextlib.suppress(ProcessLookupError):
                        os.kill(pid, signal.SIGINT)
                recorder = [pid for pid, command in nodes.items() if b"rosbag/record" in command]
            elif not any(_running(pid) for pid in recorder):
                return

    @staticmethod
    def _stop(proc: subprocess.Popen) -> None:
        """SIGINT the run's process group (rosbag closes its bag), then escalate."""
        for sig, wait in ((signal.SIGINT, 15.0), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
            if proc.poll() is not None:
                return
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                return
            try:
                proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue

    @staticmethod
    def _finish_bag(bag: str) -> None:
        """A bag left ``.active`` by an interrupted recorder is reindexed so rosbag tools read it."""
        active = bag + ".active"
        if os.path.exists(active) and not os.path.exists(bag):
            subprocess.run(["rosbag", "reindex", "--output-dir", os.path.dirname(active), active],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
            os.replace(active, bag)
            orig = bag + ".orig.active"
            if os.path.exists(orig):
                os.remove(orig)

    def interrupt(self) -> None:
        self.interrupted = True
        with self.lock:
            running = list(self.processes.values())
        for proc in running:
            self._stop(proc)


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of ``rosrun dynamic_drive experiments``."""
    parser = argparse.ArgumentParser(description="Reproduce the thesis's chapter 5 experiments in the simulator.")
    grid = parser.add_mutually_exclusive_group()
    grid.add_argument("--quick", action="store_const", dest="kind", const="quick",
                      help="one speed per location, every mode vs Teleop, one repeat (the default)")
    grid.add_argument("--full", action="store_const", dest="kind", const="full",
                      help="the thesis's grid (Tables 2-9), every mode and the tracked robot: 74 runs")
    grid.add_argument("--sweeps", action="store_const", dest="kind", const="sweeps",
                      help="the gain (Fig 5.4) and deadband (Fig 5.5) sweeps: 16 runs")
    grid.add_argument("--all", action="store_const", dest="kind", const="all",
                      help="--full and --sweeps together")
    grid.add_argument("--report", metavar="DIR",
                      help="run nothing: rewrite DIR's tables and plots from its summary.json (after changing the "
                           "analysis)")
    parser.add_argument("--out", default="results", help="output folder (default: results/)")
    parser.add_argument("--jobs", type=int, default=2, help="runs in parallel, each on its own master (default 2)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--robot", default="husky", choices=("husky", "tracked"))
    parser.add_argument("--real-time-factor", type=float, default=0.0, help="simulator pace; 0 = flat out")
    parser.add_argument("--only", default="", help="comma-separated locations to run (e.g. location1,location4)")
    parser.add_argument("--node-rates", action="store_true",
                        help="run at the nodes' default message rates ({}) instead of the campaign's ({})".format(
                            _rates_text(NODE_DEFAULT_RATES), _rates_text(CAMPAIGN_RATES)))
    parser.add_argument("--keep-logs", action="store_true", help="keep roslaunch logs of successful runs")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be >= 1")
    if args.report:
        return report(os.path.abspath(args.report))
    specs = campaign(args.kind or "quick", args.robot, args.seed)
    if args.only:
        wanted = set(args.only.split(","))
        specs = [s for s in specs if s.location in wanted]
    out_dir = os.path.abspath(args.out)
    rates = NODE_DEFAULT_RATES if args.node_rates else CAMPAIGN_RATES
    runner = Runner(out_dir, args.real_time_factor, args.keep_logs, rates)
    results: List[Optional[RunSummary]] = [None] * len(specs)
    started = time.monotonic()
    from tqdm import tqdm

    previous_sigint = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, lambda *_: runner.interrupt())
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool, \
                tqdm(total=len(specs), unit="run", desc="campaign", file=sys.stderr) as bar:
            futures = {pool.submit(runner.run, spec): i for i, spec in enumerate(specs)}
            for future in concurrent.futures.as_completed(futures):
                index = futures[future]
                results[index] = future.result()
                if results[index].error:
                    tqdm.write("run {} failed: {}".format(specs[index].name, results[index].error), file=sys.stderr)
                bar.update(1)
        runner.finish()
    finally:
        signal.signal(signal.SIGINT, previous_sigint)
    runs = [r for r in results if r is not None]
    write_summary(runs, out_dir)
    wall = time.monotonic() - started
    with open(os.path.join(out_dir, "campaign.json"), "w") as handle:
        json.dump({"kind": args.kind or "quick", "seed": args.seed, "robot": args.robot, "jobs": args.jobs,
                   "rates": rates, "only": args.only, "runs": len(runs), "failed": sum(1 for r in runs if r.error),
                   "wall_s": wall, "date": time.strftime("%Y-%m-%d %H:%M:%S")}, handle, indent=1)
    report(out_dir, runs)
    print("{} runs ({} failed) in {:.0f} s wall (to the last bag read); summary, tables and plots in {}".format(
        len(runs), sum(1 for r in runs if r.error), wall, out_dir))
    return 1 if runner.interrupted or any(r.error for r in runs) else 0


def report(out_dir: str, runs: Optional[List[RunSummary]] = None) -> int:
    """``tables.md`` (printed) and the plots of the campaign in ``out_dir``, of ``runs`` (default: its
    summary.json)."""
    runs = load_summary(out_dir) if runs is None else runs
    header = "Campaign results"
    config_path = os.path.join(out_dir, "campaign.json")
    if os.path.exists(config_path):
        with open(config_path) as handle:
            config = json.load(handle)
        header += " ({}, seed {}; {}; {} runs in {:.0f} s wall, {} jobs, {})".format(
            config["kind"], config["seed"], _rates_text(config["rates"]), config["runs"], config["wall_s"],
            config["jobs"], config["date"])
    tables = tables_markdown(runs)
    with open(os.path.join(out_dir, "tables.md"), "w") as handle:
        handle.write("# {}\n\n{}".format(header, tables))
    plot_runs(runs, out_dir, load_world)
    print(tables)
    return 0


if __name__ == "__main__":
    sys.exit(main())
