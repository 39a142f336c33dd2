"""``record_golden``: regenerate the replay test bags under test/bags/ from the simulator, deterministically.

Each bag is one :func:`dynamic_drive.replay.lockstep_run` (simulator and cores in lockstep, seeded), written
with rosbags; ``hostile.bag`` is made from :func:`dynamic_drive.replay.hostile_events`. Run it when a change
to the cores is intended, then commit the bags: the replay tests compare the cores against them.
"""
import argparse
import os
from typing import List, Optional

from dynamic_drive.nodes.bagio import write_bag
from dynamic_drive.replay import hostile_events, lockstep_run

# name -> (world, location, mode, speed m/s, seconds, seed); the parameters the replay tests use too
GOLDEN = {
    "flat_thesis": ("empty", "location1", "thesis", 0.5, 15.0, 1),
    "inspection_line": ("inspection", "location4", "line", 1.0718, 15.0, 2),
    "flat_teleop": ("empty", "location1", None, 0.5, 15.0, 3),
}


def default_dir() -> str:
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "test", "bags"))


def main(argv: Optional[List[str]] = None) -> None:
    """Entry point of ``rosrun dynamic_drive record_golden``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=default_dir(), help="folder (default: the package's test/bags)")
    parser.add_argument("--only", default="", help="comma-separated names: " + ", ".join(list(GOLDEN) + ["hostile"]))
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    wanted = set(args.only.split(",")) if args.only else set(GOLDEN) | {"hostile"}
    for name, (world, location, mode, speed, seconds, seed) in GOLDEN.items():
        if name in wanted:
            events = lockstep_run(world, location, mode, speed, seconds, seed)
            path = os.path.join(args.out, name + ".bag")
            print("{}: {} messages -> {}".format(name, write_bag(path, events), path))
    if "hostile" in wanted:
        path = os.path.join(args.out, "hostile.bag")
        print("hostile: {} messages -> {}".format(write_bag(path, hostile_events()), path))
