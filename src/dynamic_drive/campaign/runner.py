"""Runs a campaign's runs: each as ``sim.launch`` under its own roslaunch, master, ROS_HOME and bag, supervised
(started, its log kept, stopped when the simulator has ended it or its time is up, cleaned up), then judged by
:func:`~dynamic_drive.campaign.judging.judge` into a :class:`~dynamic_drive.campaign.results.RunSummary`.
"""
import contextlib
import io
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
from typing import Dict, List, Optional, TextIO

from dynamic_drive.campaign.graph import free_port, local_graph_env, node_pids, running
from dynamic_drive.campaign.grid import CAMPAIGN_RATES, POSE_SOURCES, RunSpec
from dynamic_drive.campaign.judging import judge
from dynamic_drive.campaign.results import RunSummary
from dynamic_drive.control.states import DISTANCE_REACHED
from dynamic_drive.control.tilt import TiltConfig
from dynamic_drive.simulation.robots import ROBOTS, tilt_limits
from dynamic_drive.teleop import TELEOP


def own_guard_limits(robot: str) -> Dict[str, float]:
    """The tip-over guard limits a run of ``robot`` is given (launch args, rad): its own (robots.tilt_limits)
    where they are not control2's defaults (control.tilt.TiltConfig: the Husky's, to their two decimals); none
    for a robot that has no margin nose down (the Turtlebot on flat ground: its pitch limit would be 0)."""
    roll, pitch = tilt_limits(ROBOTS[robot])
    defaults = TiltConfig()
    if roll <= 0.0 or pitch <= 0.0 or (round(roll, 2), round(pitch, 2)) == (defaults.max_roll, defaults.max_pitch):
        return {}
    return {"max_roll": roll, "max_pitch": pitch}


class Runner:
    """Runs RunSpecs as roslaunch processes, each with its own master, ROS_HOME and bag."""

    def __init__(self, out_dir: str, rtf: float, keep_logs: bool = False,
                 rates: Optional[Dict[str, float]] = None, lockstep: bool = True,
                 physics_engine: str = "bullet") -> None:
        self.out_dir = out_dir
        self.bag_dir = os.path.join(out_dir, "bags")
        self.log_dir = os.path.join(out_dir, "logs")
        os.makedirs(self.bag_dir, exist_ok=True)
        os.makedirs(self.log_dir, exist_ok=True)
        self.rtf = rtf
        self.rates = dict(CAMPAIGN_RATES if rates is None else rates)
        self.keep_logs = keep_logs
        self.lockstep = lockstep   # the simulator and the driving node in lockstep (dynamic_drive.lockstep)
        self.physics_engine = physics_engine   # simulation.engines.ENGINES
        self.processes: Dict[str, subprocess.Popen] = {}
        self.cleanups: List[threading.Thread] = []
        self.lock = threading.Lock()
        self.interrupted = False

    def launch_args(self, spec: RunSpec, bag: str, trajectory: str, sim_duration: float) -> List[str]:
        """sim.launch's NAME:=VALUE args for a run."""
        # A cell of the thesis's grid is driven until the simulator ends it where the thesis's operator stopped
        # by hand (grid.THESIS_READ_MARGIN past its final, along the start line); elsewhere control2 stops at
        # `distance` on its own odometry (a path length: a zig-zag covers it before the robot is as far along).
        control_distance = 0.0 if spec.start is not None else spec.distance
        args = ["world:=" + spec.world, "location:=" + spec.location, "robot:=" + spec.robot,
                "mode:=" + spec.driver, "speed:={:.6f}".format(spec.speed), "seed:={}".format(spec.seed),
                "distance:={:.3f}".format(control_distance), "end_distance:={:.3f}".format(spec.distance),
                "duration:={:.3f}".format(sim_duration), "real_time_factor:={:g}".format(self.rtf),
                "record:=" + bag, "lockstep:={}".format("true" if self.lockstep else "false"),
                "trajectory_file:=" + trajectory, "physics_engine:=" + self.physics_engine]
        if control_distance and spec.driver != TELEOP:
            # control2 stops at its odometry's distance, often a little short of end_distance along the line: the
            # simulator ends the run there too, rather than simulate a robot at rest until `duration`.
            args.append("end_on_stop:=" + DISTANCE_REACHED)
        if spec.speed_policy:
            args.append("speed_policy:=" + spec.speed_policy)
        args += ["{}:={:.3f}".format(name, value) for name, value in own_guard_limits(spec.robot).items()]
        if spec.start is not None:
            args.append("start_pose:={:.6f},{:.6f},{:.6f}".format(*spec.start))
        args += ["{}:={:g}".format(name, value) for name, value in sorted(spec.params.items())]
        args += ["{}:={}".format(name, value) for name, value in sorted(POSE_SOURCES.get(spec.pose_source, {}).items())]
        return args + ["{}:={:g}".format(name, rate) for name, rate in sorted(self.rates.items())]

    def run(self, spec: RunSpec) -> RunSummary:
        summary = RunSummary(spec.world, spec.location, spec.robot, spec.driver, spec.speed, spec.repeat,
                             spec.seed, sweep=spec.sweep, sweep_value=spec.sweep_value, pose_source=spec.pose_source,
                             speed_policy=spec.speed_policy)
        if self.interrupted:
            summary.error = "not run (interrupted)"
            return summary
        bag = os.path.join(self.bag_dir, spec.name + ".bag")
        trajectory = os.path.join(self.bag_dir, spec.name + ".trajectory.csv")
        summary.bag = os.path.relpath(bag, self.out_dir)
        for stale in (bag, bag + ".active", trajectory):
            if os.path.exists(stale):
                os.remove(stale)
        port = free_port()
        ros_home = tempfile.mkdtemp(prefix="dd_run_")
        env = local_graph_env(port, ros_home)
        # The simulator ends the run 2 s after the robot is `distance` along its start line or control2 has ended
        # its drive at that distance (Teleop drives on); `duration` only caps a run that does neither.
        sim_duration = 2.0 * spec.drive_time + 20.0
        args = ["roslaunch", "-p", str(port), "dynamic_drive", "sim.launch"] + self.launch_args(spec, bag, trajectory,
                                                                                               sim_duration)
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
        reader = threading.Thread(target=self._copy_log, args=(proc, log, sim_ended), daemon=True)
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
            self._finish_bag(bag)
            if not os.path.exists(bag):
                summary.error = summary.error or "no bag written (see {})".format(log_path)
                return summary
            judge(spec, summary, bag, trajectory)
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
    def _copy_log(proc: subprocess.Popen, log: TextIO, sim_ended: threading.Event) -> None:
        """roslaunch's output into the run's log; flags the simulator's exit (it is the run's required node), so
        that the other nodes are stopped at once (how the run ended is the trajectory file's to say)."""
        try:
            assert proc.stdout is not None   # started with stdout=PIPE
            for line in io.TextIOWrapper(proc.stdout, errors="replace"):
                log.write(line)
                if "pybullet_sim: simulated" in line or "REQUIRED process [pybullet_sim" in line:
                    sim_ended.set()   # its closing log line, or roslaunch's word that it died
        except ValueError:   # the log was closed: a node outlived roslaunch and still holds the pipe
            pass

    @staticmethod
    def _wait(proc: subprocess.Popen, deadline: float, sim_ended: threading.Event) -> None:
        """Wait until roslaunch exits, or its bag recorder once the run is over; TimeoutExpired after ``deadline``.

        Once the simulator has ended the run, every node is sent SIGINT at once: roslaunch would wait for the
        simulator's own exit and then stop the nodes one after another, a large share of a short run.
        rosbag record closes its bag on SIGINT as it does when roslaunch stops it; once it has
        exited the bag is complete, and the rest (the other nodes' rospy shutdown, roslaunch stopping its
        master and server) need not hold up the job's next run: see _clean_up.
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
            elif not any(running(pid) for pid in recorder):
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


def run_on_worker(spec: RunSpec, out_dir: str, rtf: float, keep_logs: bool, rates: Dict[str, float],
                  lockstep: bool, physics_engine: str) -> RunSummary:
    """One run as a task of a Dask worker (``experiments --scheduler``): a Runner of its own on the worker's
    machine, its private master as every run has; the bag and log stay there, under ``out_dir``."""
    runner = Runner(out_dir, rtf, keep_logs, rates, lockstep=lockstep, physics_engine=physics_engine)
    try:
        return runner.run(spec)
    finally:
        runner.finish()
