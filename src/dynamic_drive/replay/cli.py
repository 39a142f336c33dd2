"""``replay_bag``: run a robot's recording through euler_angles' and control2's cores offline and show what they
would have done. No master needed.

    rosrun dynamic_drive replay_bag BAG [BAG ...] [--imu TOPIC] [--odom TOPIC] [--cmd TOPIC] [--mode MODE]
        [--param NAME=VALUE ...] [--start S] [--duration S] [--out DIR] [--compare DIR]

DIR gets outputs.bag (euler_angles, yaw_initial, cmd_vel, control2/state), summary.json and replay.png, written
in a temporary folder beside it and moved into place complete. Exit status: 0 done (and the same as --compare's
run within the tolerances), 1 different beyond them, 2 bad input (the message names it).
"""
import argparse
import dataclasses
import json
import math
import os
import shutil
import sys
import tempfile
import time
from typing import IO, Any, Callable, Dict, List, Optional

from dynamic_drive import params
from dynamic_drive.control.config import CONTROL_MODES
from dynamic_drive.replay.compare import Tolerances, compare_outputs
from dynamic_drive.replay.event_bags import EventWriter, read_events
from dynamic_drive.replay.events import Event
from dynamic_drive.replay.offline import BagReplay, ReplayConfig
from dynamic_drive.replay.robot_inputs import FLAGS, BagError, InputBag, open_inputs

OUTPUT_KINDS = ("euler", "yaw_initial", "state", "cmd_vel")
BAD_INPUT, DIFFERENT, NO_IMU_USED = 2, 1, 3


class Progress:
    """A progress bar on a terminal (nothing elsewhere), redrawn at most ten times a second."""

    def __init__(self, total: float, stream: IO[str], enabled: bool, width: int = 30) -> None:
        self.total = max(total, 1e-9)
        self.stream = stream
        self.enabled = enabled
        self.width = width
        self._drawn = 0.0

    def update(self, done: float, force: bool = False) -> None:
        now = time.monotonic()
        if not self.enabled or (not force and now - self._drawn < 0.1):
            return
        self._drawn = now
        fraction = min(1.0, max(0.0, done / self.total))
        filled = int(round(fraction * self.width))
        self.stream.write("\r[{}{}] {:3.0f}% {:.1f}/{:.1f} s".format("#" * filled, "." * (self.width - filled),
                                                                     100 * fraction, done, self.total))
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.update(self.total, force=True)
            self.stream.write("\n")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="replay_bag", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bags", nargs="+", metavar="BAG", help="ROS 1 .bag files or ROS 2 bags (folder, .db3, .mcap)")
    p.add_argument("--imu", help="sensor_msgs/Imu topic (default: the bag's only one)")
    p.add_argument("--odom", help="nav_msgs/Odometry topic (default: the bag's only one, if any)")
    p.add_argument("--cmd", help="geometry_msgs/Twist(Stamped) topic of the commands the base received: "
                                 "euler_angles' stand-still hold watches it (default: the bag's only one, if any)")
    p.add_argument("--e-stop", dest="e_stop", help="std_msgs/Bool e-stop topic (default: the bag's only one, if any)")
    p.add_argument("--gnss", help="sensor_msgs/NavSatFix topic, for --param pose_source=gnss (default: the bag's only "
                                  "one, if any)")
    p.add_argument("--mode", choices=CONTROL_MODES, help="control2's ~mode (default: its ~mode's default)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="an euler_angles or control2 ~parameter, repeatable (e.g. gain=0.25, deadband=1e-4)")
    p.add_argument("--start", type=float, default=0.0, metavar="S", help="skip the bags' first S seconds")
    p.add_argument("--duration", type=float, default=float("inf"), metavar="S", help="replay S seconds only")
    p.add_argument("--out", metavar="DIR", help="output folder (default: replay_<first bag's name>)")
    p.add_argument("--compare", metavar="DIR",
                   help="another replay's folder (or a bag with recorded outputs): report how they differ, exit 1 "
                        "beyond the tolerances")
    p.add_argument("--tolerance", action="append", default=[], metavar="NAME=VALUE",
                   help="a --compare tolerance, repeatable: " + ", ".join(
                       "{} ({:g})".format(s.name, s.default) for s in params.specs(Tolerances)))
    p.add_argument("--no-plot", action="store_true", help="skip replay.png")
    p.add_argument("--no-progress", action="store_true", help="no progress bar even on a terminal")
    return p


def default_out(bag: str) -> str:
    name = os.path.basename(os.path.normpath(bag))
    for suffix in (".bag", ".db3", ".mcap"):
        if name.endswith(suffix):
            name = name[:-len(suffix)]
    return "replay_" + name


def load_outputs(path: str) -> List[Event]:
    """The outputs of another replay's folder (its outputs.bag) or of a bag the nodes' outputs were recorded
    in. Raises BagError."""
    bag = os.path.join(path, "outputs.bag") if os.path.isdir(path) else path
    if not os.path.isfile(bag):
        raise BagError("{}: no outputs.bag to compare with".format(path))
    try:
        return read_events(bag, OUTPUT_KINDS)
    except Exception as error:
        raise BagError("{}: not a readable ROS 1 bag of outputs: {}".format(bag, error)) from error


def replay_inputs(bag: InputBag, config: ReplayConfig, emit: Callable[[Event], None], start: float = 0.0,
                  duration: float = math.inf, progress: Optional[Callable[[float], None]] = None) -> BagReplay:
    """Replay ``bag``'s inputs from ``start`` s for ``duration`` s through the cores, every output to ``emit``;
    ``progress`` is told the seconds done. Raises BagError."""
    replay = BagReplay(config, emit, bag.frames)
    begin = bag.start_ns + int(round(start * 1e9))
    for message in bag.messages(start, duration):
        replay.feed(message)
        if progress is not None:
            progress((message.time_ns - begin) / 1e9)
    replay.finish()
    for kind, count in bag.undecodable.items():
        replay.count_dropped(kind, "undecodable", count, fed=False)
    return replay


def run(args: argparse.Namespace, out_dir: str, log: IO[str]) -> int:
    """The replay into ``out_dir`` (a fresh folder). Returns the exit status."""
    config = ReplayConfig()
    if args.mode:
        config = dataclasses.replace(config, controller=params.replace(config.controller, mode=args.mode))
    config = config.with_params(args.param)
    tolerances = params.assign([Tolerances()], args.tolerance)[0]
    other = load_outputs(args.compare) if args.compare else None
    chosen = {kind: getattr(args, kind) for kind in FLAGS}
    bag = open_inputs(args.bags, chosen)
    try:
        if config.control.mode == "line" and config.control.pose_source == "odom" and "odom" not in bag.topics:
            raise BagError("{}: line mode needs odometry and the bag has no nav_msgs/Odometry topic".format(
                ", ".join(args.bags)))
        if config.control.pose_source == "gnss" and "gnss" not in bag.topics:
            raise BagError("{}: pose_source gnss needs fixes and the bag has no sensor_msgs/NavSatFix topic".format(
                ", ".join(args.bags)))
        window = min(args.duration, max(0.0, bag.end - bag.start - args.start))
        print("replay_bag: {} ({:.1f} s from {:.1f} s), topics {}, control2 mode {}".format(
            ", ".join(args.bags), window, args.start, ", ".join("{} {}".format(k, t) for k, t in bag.topics.items()),
            config.control.mode), file=log)
        writer = EventWriter(os.path.join(out_dir, "outputs.bag"), mode=config.control.mode)
        mine: List[Event] = []

        def emit_and_keep(event: Event) -> None:
            writer.write(event)
            mine.append(event)
        emit = writer.write if other is None else emit_and_keep

        progress = Progress(window, sys.stderr, sys.stderr.isatty() and not args.no_progress)
        try:
            replay = replay_inputs(bag, config, emit, args.start, args.duration, progress.update)
        except BaseException:
            writer.abort()
            raise
        writer.close()
        progress.close()
        summary: Dict[str, Any] = {"bags": list(args.bags), "ros2": bag.ros2,
                                   "topics": bag.topics, "start": args.start}
        summary.update(replay.summary())
        status = 0
        if other is not None:
            differences = compare_outputs(other, mine, tolerances)
            print(differences.report(tolerances), file=log)
            problems = differences.beyond(tolerances)
            summary["comparison"] = {"with": args.compare, "same": not problems,
                                     "problems": problems, "max_error": differences.max_error,
                                     "phase_mismatches": differences.phase_mismatches,
                                     "missing": dict(differences.missing), "compared": dict(differences.compared)}
            status = DIFFERENT if problems else 0
        with open(os.path.join(out_dir, "summary.json"), "w") as handle:
            json.dump(summary, handle, indent=1, sort_keys=True)
        if not args.no_plot:
            from dynamic_drive.replay.plot import render
            render(replay.series, os.path.join(out_dir, "replay.png"),
                   "{}: control2 {} mode (open loop)".format(os.path.basename(args.bags[0]), config.control.mode))
        messages = summary["messages"]
        print("read {}; outputs {}".format(
            ", ".join("{} {} ({} dropped)".format(k, m["read"], m["read"] - m["used"]) for k, m in messages.items()),
            ", ".join("{} {}".format(k, n) for k, n in summary["outputs"].items())), file=log)
        for note in replay.mount_notes():
            print("replay_bag: " + note, file=sys.stderr)
        imu = messages.get("imu", {"used": 0, "dropped": {}})
        if not imu["used"]:
            reasons = ", ".join("{} {}".format(n, r) for r, n in imu["dropped"].items()) or "none in the window"
            print("replay_bag: no IMU message was used (dropped: {}): the replay has no attitude".format(reasons),
                  file=sys.stderr)
            return NO_IMU_USED
        return status
    finally:
        bag.close()


def move_into_place(partial: str, out_dir: str) -> None:
    """Replace ``out_dir`` (if any) by the complete ``partial`` folder."""
    old = None
    if os.path.exists(out_dir):
        old = out_dir + ".old-" + str(os.getpid())
        os.rename(out_dir, old)
    os.rename(partial, out_dir)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of ``rosrun dynamic_drive replay_bag``; returns the exit status."""
    args = parser().parse_args(argv)
    out_dir = os.path.abspath(args.out or default_out(args.bags[0]))
    parent = os.path.dirname(out_dir)
    try:
        os.makedirs(parent, exist_ok=True)
        partial = tempfile.mkdtemp(dir=parent, prefix="." + os.path.basename(out_dir) + ".partial-")
    except OSError as error:
        print("replay_bag: cannot write {}: {}".format(out_dir, error), file=sys.stderr)
        return BAD_INPUT
    try:
        status = run(args, partial, sys.stdout)
    except (BagError, params.ParameterError) as error:
        shutil.rmtree(partial, ignore_errors=True)
        print("replay_bag: " + str(error), file=sys.stderr)
        return BAD_INPUT
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
    move_into_place(partial, out_dir)
    print("replay_bag: wrote {}".format(out_dir))
    return status
