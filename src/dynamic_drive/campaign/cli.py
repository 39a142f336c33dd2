"""``experiments``: the thesis's chapter 5 campaign in the simulator, through the real ROS graph.

Every run is ``sim.launch`` (use_sim_time, the simulator stepping as fast as it can) on its own ROS master
port, driven by Teleop (a constant cmd_vel) or a control2 mode, recorded to a bag. The bags are then read back
and summarised: ``summary.json``, ``summary.csv``, ``campaign.json``, ``tables.md`` (printed) and PNG plots
in ``--out``.
"""
import argparse
import concurrent.futures
import json
import os
import platform
import signal
import subprocess
import sys
import time
from typing import Callable, Dict, List, Optional, Tuple

from dynamic_drive.campaign import montecarlo
from dynamic_drive.campaign.grid import CAMPAIGN_RATES, NODE_DEFAULT_RATES, POSE_SOURCES, RunSpec, grid, rates_text
from dynamic_drive.campaign.montecarlo import with_seeds
from dynamic_drive.campaign.report import write_report
from dynamic_drive.campaign.results import RunSummary, write_summary
from dynamic_drive.campaign.runner import Runner, run_on_worker
from dynamic_drive.control.speed_policy import SPEED_POLICIES
from dynamic_drive.files import atomic_write
from dynamic_drive.simulation.engines import ENGINES
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.terrain import load_world
from dynamic_drive.simulation.world import SimConfig
from dynamic_drive.teleop import DRIVERS


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of ``rosrun dynamic_drive experiments``."""
    parser = argparse.ArgumentParser(description="Reproduce the thesis's chapter 5 experiments in the simulator.")
    kinds = parser.add_mutually_exclusive_group()
    kinds.add_argument("--quick", action="store_const", dest="kind", const="quick",
                       help="one speed per location, every mode vs Teleop, one repeat (the default)")
    kinds.add_argument("--full", action="store_const", dest="kind", const="full",
                       help="the thesis's speeds and repeats (Tables 2-9) with the thesis mode and Teleop, our other "
                            "modes at one speed, and the tracked robot: 61 runs")
    kinds.add_argument("--thesis", action="store_const", dest="kind", const="thesis",
                       help="the thesis's grid exactly (each column's start pose, Code = listing, Teleop), plus our "
                            "modes on the same cells, and validation.md against Tables 6-9: 69 runs")
    kinds.add_argument("--poses", action="store_const", dest="kind", const="poses",
                       help="line mode with each pose source ({}) on locations 2-4: 18 runs".format(
                           ", ".join(POSE_SOURCES)))
    kinds.add_argument("--speed-policies", action="store_const", dest="kind", const="policies",
                       help="line mode on RTK with each speed policy ({}) on locations 2-4: accuracy against time "
                            "to finish, speed_policies.md: 6 runs".format(", ".join(SPEED_POLICIES)))
    kinds.add_argument("--sweeps", action="store_const", dest="kind", const="sweeps",
                       help="the gain (Fig 5.4) and deadband (Fig 5.5) sweeps in listing and thesis mode: 32 runs")
    kinds.add_argument("--all", action="store_const", dest="kind", const="all",
                       help="--full, --thesis, --poses, --speed-policies and --sweeps together")
    kinds.add_argument("--report", metavar="DIR",
                       help="run nothing: rewrite DIR's tables and plots from its summary.json (after changing the "
                            "analysis)")
    parser.add_argument("--out", default="results", help="output folder (default: results/)")
    parser.add_argument("--jobs", type=int, default=2, help="runs in parallel, each on its own master (default 2)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--robot", default="", choices=("",) + tuple(ROBOTS),
                        help="every run's robot (default: the thesis's, the Turtlebot on location 1, else the Husky)")
    parser.add_argument("--real-time-factor", type=float, default=0.0, help="simulator pace; 0 = flat out")
    parser.add_argument("--only", default="", help="comma-separated locations to run (e.g. location1,location4)")
    parser.add_argument("--drivers", default="", help="comma-separated drivers to run (e.g. teleop,listing)")
    parser.add_argument("--node-rates", action="store_true",
                        help="run at the nodes' default message rates ({}) instead of the campaign's ({})".format(
                            rates_text(NODE_DEFAULT_RATES), rates_text(CAMPAIGN_RATES)))
    parser.add_argument("--keep-logs", action="store_true", help="keep roslaunch logs of successful runs")
    parser.add_argument("--seeds", type=int, default=1, metavar="N",
                        help="run every cell with N seeds (IMU and traction noise, start-pose jitter of the thesis's "
                             "spread) and add mean, sd and 95%% intervals: montecarlo.md, distributions.png")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="send the runs as tasks to this Dask distributed scheduler (e.g. tcp://host:8786); "
                             "bags and logs stay on the workers")
    parser.add_argument("--physics-engine", default="bullet", choices=ENGINES,
                        help="the simulator's physics engine (default bullet; ode: Gazebo's, docs/physics.md)")
    parser.add_argument("--free-running", action="store_true",
                        help="the simulator flat out without the lockstep handshake (faster; the same seed no longer "
                             "gives the same run, so every repeat of a cell runs)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be >= 1")
    if args.seeds < 1:
        parser.error("--seeds must be >= 1")
    if args.report:
        print(write_report(os.path.abspath(args.report)))
        return 0
    specs = grid(args.kind or "quick", args.robot, args.seed, lockstep=not args.free_running)
    if args.only:
        wanted = set(args.only.split(","))
        specs = [s for s in specs if s.location in wanted]
    if args.drivers:
        drivers = set(args.drivers.split(","))
        unknown = drivers - set(DRIVERS)
        if unknown:
            parser.error("--drivers: unknown {}; known: {}".format(", ".join(sorted(unknown)), ", ".join(DRIVERS)))
        specs = [s for s in specs if s.driver in drivers]
    if args.seeds > 1:
        specs = with_seeds(specs, args.seeds, args.seed, _start_of)
    out_dir = os.path.abspath(args.out)
    commit = _commit()   # of the code the runs start with (a commit made while they run is not theirs)
    rates = NODE_DEFAULT_RATES if args.node_rates else CAMPAIGN_RATES
    runner = Runner(out_dir, args.real_time_factor, args.keep_logs, rates, lockstep=not args.free_running,
                    physics_engine=args.physics_engine)
    results: List[Optional[RunSummary]] = [None] * len(specs)
    started = time.monotonic()
    from tqdm import tqdm

    previous_sigint = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, lambda *_: runner.interrupt())
    try:
        with tqdm(total=len(specs), unit="run", desc="campaign", file=sys.stderr) as bar:
            def done(index: int, result: RunSummary) -> None:
                results[index] = result
                if result.error:
                    tqdm.write("run {} failed: {}".format(specs[index].name, result.error), file=sys.stderr)
                bar.update(1)
            if args.scheduler:
                _run_on_cluster(args.scheduler, specs, runner, done)
            else:
                with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
                    futures = {pool.submit(runner.run, spec): i for i, spec in enumerate(specs)}
                    for future in concurrent.futures.as_completed(futures):
                        done(futures[future], future.result())
        runner.finish()
    finally:
        signal.signal(signal.SIGINT, previous_sigint)
    runs = [r for r in results if r is not None]
    write_summary(runs, out_dir)
    wall = time.monotonic() - started
    with atomic_write(os.path.join(out_dir, "campaign.json")) as handle:
        json.dump({"kind": args.kind or "quick", "seed": args.seed, "robot": args.robot, "jobs": args.jobs,
                   "rates": rates, "lockstep": not args.free_running, "seeds": args.seeds,
                   "scheduler": args.scheduler or "", "only": args.only, "drivers": args.drivers,
                   "commit": commit, "physics_engine": args.physics_engine,
                   "physics": _campaign_physics(specs, args.physics_engine), "runs": len(runs),
                   "failed": sum(1 for r in runs if r.error),
                   "wall_s": wall, "date": time.strftime("%Y-%m-%d %H:%M:%S"),
                   "command": " ".join(["experiments"] + (sys.argv[1:] if argv is None else list(argv))),
                   "host": _host()}, handle, indent=1)
    print(write_report(out_dir, runs))
    if args.seeds > 1:
        montecarlo.write(runs, out_dir)
    print("{} runs ({} failed) in {:.0f} s wall (to the last bag read); summary, tables and plots in {}".format(
        len(runs), sum(1 for r in runs if r.error), wall, out_dir))
    return 1 if runner.interrupted or any(r.error for r in runs) else 0




def _commit() -> str:
    """The package's git commit (with "+changes" if its tree differs), or "" outside a clone."""
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return ""
    if head.returncode != 0:
        return ""
    return head.stdout.strip() + ("+changes" if dirty.stdout.strip() else "")


def _host() -> str:
    """The machine a campaign ran on, as its provenance names it: name, CPUs, operating system, Python."""
    return "{}, {} CPUs, {} {}, Python {}".format(platform.node(), os.cpu_count(), platform.system(),
                                                   platform.release(), platform.python_version())


def _campaign_physics(specs: List[RunSpec], engine: str) -> Dict[str, Dict[str, float]]:
    """Each world's physics as the simulator runs it in ``engine``: its step (s) and solver settings (Bullet's
    iterations; ODE's quick-step iterations and SOR, the Gazebo world's)."""
    physics = {world: load_world(world).physics for world in sorted({spec.world for spec in specs})}
    if engine == "ode":
        return {world: {"step_size": p.step_size, "ode_iterations": p.iterations, "ode_sor": p.sor}
                for world, p in physics.items()}
    return {world: {"step_size": p.step_size, "solver_iterations": SimConfig().solver_iterations,
                    "gazebo_ode_iterations": p.iterations} for world, p in physics.items()}


def _start_of(spec: RunSpec) -> Tuple[float, float, float]:
    """The start pose a spec runs from: its own, else its location's."""
    if spec.start is not None:
        return spec.start
    loc = load_world(spec.world).locations[spec.location]
    return loc.x, loc.y, loc.yaw


def _run_on_cluster(address: str, specs: List[RunSpec], runner: Runner,
                    done: Callable[[int, RunSummary], None]) -> None:
    """The runs as tasks of a Dask distributed cluster (``--scheduler``), each a Runner of its own on a worker."""
    from distributed import Client, as_completed

    with Client(address, timeout=30) as client:
        futures = {client.submit(run_on_worker, spec, runner.out_dir, runner.rtf, runner.keep_logs, runner.rates,
                                 runner.lockstep, runner.physics_engine, pure=False,
                                 key="{}-{}".format(spec.name, index)): index
                   for index, spec in enumerate(specs)}
        for future in as_completed(futures):
            done(futures[future], future.result())


if __name__ == "__main__":
    sys.exit(main())
