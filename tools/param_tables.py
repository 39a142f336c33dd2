#!/usr/bin/env python3
"""Print a node's parameter table as the README and docs/ show it, from the parameters' declarations.

    source env.sh && python tools/param_tables.py control2      # or euler_angles, constant_cmd_vel, pybullet_sim

test/test_params.py fails while a table in the docs differs from this output.
"""
import importlib
import sys

from dynamic_drive import params


def table(node_type: str) -> str:
    """The markdown table of every ~parameter of ``node_type`` (dynamic_drive.nodes.NODE_TYPE.CONFIGS)."""
    module = importlib.import_module("dynamic_drive.nodes." + node_type)
    return params.markdown_table([spec for config in module.CONFIGS for spec in params.specs(config)])


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    print(table(sys.argv[1]))
