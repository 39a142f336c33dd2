#!/usr/bin/env python3
"""The nodes' parameter tables as the README and docs/ show them, from the parameters' declarations.

    source env.sh && python tools/param_tables.py NODE      # print one: euler_angles, control2, ...
    source env.sh && python tools/param_tables.py --write   # rewrite the tables in README.md and docs/

test/test_params.py fails while a table in the docs differs from this output.
"""
import importlib
import os
import re
import sys

from dynamic_drive import params
from dynamic_drive.files import atomic_write

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Where each node's table is kept, in the order the tables stand in that file.
TABLE_FILES = {"README.md": ("euler_angles", "control2"),
               "docs/modes.md": ("control2_modes", "control2_pivot"),
               "docs/simulator.md": ("simulation_only", "pybullet_sim", "constant_cmd_vel"),
               "docs/replay.md": ("replay_bag_tolerances",),
               "docs/pose_sources.md": ("control2_gnss",),
               "docs/reliability.md": ("control2_tilt",), "docs/speed_policy.md": ("control2_terrain",),
               "docs/coverage.md": ("coverage",)}
# Parameters the robot's nodes take only under the simulator: in one table of their own, not the nodes'.
SIMULATION_ONLY = (("dynamic_drive.nodes.common", "PublishConfig"),
                   ("dynamic_drive.lockstep", "LockstepConfig"))
# control2's GNSS pose source parameters: in docs/pose_sources.md, not the README's control2 table.
CONTROL2_GNSS = (("dynamic_drive.control.gnss_pose", "GnssPoseConfig"), ("dynamic_drive.frames", "MountConfig"),
                 ("dynamic_drive.control.slip", "SlipConfig"))
# control2's tip-over guard: in docs/reliability.md.
CONTROL2_TILT = (("dynamic_drive.control.tilt", "TiltConfig"),)
# control2's turn in place (a PIVOT drive): in docs/modes.md, after the modes' gains.
CONTROL2_PIVOT = (("dynamic_drive.control.config", "PivotConfig"),)
# control2's speed policy: in docs/speed_policy.md.
CONTROL2_TERRAIN = (("dynamic_drive.control.speed_policy", "SpeedPolicyConfig"),)
# control2's parameters of one mode (their meaning begins "thesis mode:", "pid and line modes:", ...): in
# docs/modes.md, beside the laws they tune; the README's control2 table keeps what every mode uses.
MODE_PREFIX = re.compile(r"^(thesis|pid|line|listing)( and (thesis|pid|line|listing))? modes?: ")
# Tables of what is not a node: name -> (module, config class) pairs.
OTHER_TABLES = {"replay_bag_tolerances": (("dynamic_drive.replay.compare", "Tolerances"),),
                "simulation_only": SIMULATION_ONLY, "control2_gnss": CONTROL2_GNSS, "control2_tilt": CONTROL2_TILT,
                "control2_terrain": CONTROL2_TERRAIN, "control2_pivot": CONTROL2_PIVOT,
                "control2_modes": ()}
TABLE = re.compile(r"\| parameter \| default \| allowed \| meaning \|\n\|---\|---\|---\|---\|\n(?:\|.*\|\n?)+")


def table(node_type: str) -> str:
    """The markdown table of every ~parameter of ``node_type`` (dynamic_drive.nodes.NODE_TYPE.CONFIGS), but those
    the robot's nodes take only under the simulator (SIMULATION_ONLY: their own table)."""
    if node_type == "control2_modes":   # every mode's gains, and the drive's parameters that only some modes use
        return params.markdown_table([spec for spec in params.specs(_config("dynamic_drive.control.config",
                                                                            "ControllerConfig"))
                                      if MODE_PREFIX.match(spec.description)])
    if node_type in OTHER_TABLES:
        configs = [_config(module, name) for module, name in OTHER_TABLES[node_type]]
    else:
        simulation_only = {_config(module, name) for module, name in SIMULATION_ONLY}
        elsewhere = ({_config(module, name) for module, name in CONTROL2_GNSS + CONTROL2_TILT + CONTROL2_TERRAIN
                      + CONTROL2_PIVOT}
                     if node_type == "control2" else set())
        configs = [c for c in importlib.import_module("dynamic_drive.nodes." + node_type).CONFIGS
                   if (c not in simulation_only or node_type == "pybullet_sim") and c not in elsewhere]
    specs = [spec for config in configs for spec in params.specs(config)]
    if node_type == "control2":
        specs = [spec for spec in specs if not MODE_PREFIX.match(spec.description)]
    return params.markdown_table(specs)


def _config(module: str, name: str) -> type:
    return getattr(importlib.import_module(module), name)


def write() -> None:
    """Replace each file's parameter tables, in order, by the declarations' (the file is rewritten whole)."""
    for relative, nodes in TABLE_FILES.items():
        path = os.path.join(ROOT, relative)
        with open(path) as handle:
            text = handle.read()
        blocks = list(TABLE.finditer(text))
        if len(blocks) != len(nodes):
            sys.exit("{}: {} parameter tables, expected {} ({})".format(relative, len(blocks), len(nodes),
                                                                        ", ".join(nodes)))
        for block, node in reversed(list(zip(blocks, nodes))):
            text = text[:block.start()] + table(node) + "\n" + text[block.end():]
        with atomic_write(path) as handle:
            handle.write(text)


if __name__ == "__main__":
    if sys.argv[1:] == ["--write"]:
        write()
    elif len(sys.argv) == 2:
        print(table(sys.argv[1]))
    else:
        sys.exit(__doc__)
