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

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Where each node's table is kept, in the order the tables stand in that file.
TABLE_FILES = {"README.md": ("euler_angles", "control2"), "docs/simulator.md": ("pybullet_sim", "constant_cmd_vel"),
               "docs/replay.md": ("replay_bag_tolerances",)}
# Tables of what is not a node: name -> (module, its config classes).
OTHER_TABLES = {"replay_bag_tolerances": ("dynamic_drive.replay.compare", ("Tolerances",))}
TABLE = re.compile(r"\| parameter \| default \| allowed \| meaning \|\n\|---\|---\|---\|---\|\n(?:\|.*\|\n?)+")


def table(node_type: str) -> str:
    """The markdown table of every ~parameter of ``node_type`` (dynamic_drive.nodes.NODE_TYPE.CONFIGS)."""
    if node_type in OTHER_TABLES:
        name, classes = OTHER_TABLES[node_type]
        module = importlib.import_module(name)
        configs = [getattr(module, c) for c in classes]
    else:
        configs = list(importlib.import_module("dynamic_drive.nodes." + node_type).CONFIGS)
    return params.markdown_table([spec for config in configs for spec in params.specs(config)])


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
        with open(path + ".partial", "w") as handle:
            handle.write(text)
        os.replace(path + ".partial", path)


if __name__ == "__main__":
    if sys.argv[1:] == ["--write"]:
        write()
    elif len(sys.argv) == 2:
        print(table(sys.argv[1]))
    else:
        sys.exit(__doc__)
