"""Parameters (params): the declaration mechanism, and that every other place a parameter appears (launch-file
arg defaults, cfg/*.cfg, config/*.yaml, the README's and docs' tables) agrees with its one declaration."""
import glob
import importlib
import os
import re
import sys
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import pytest
import yaml

from dynamic_drive import params
from dynamic_drive.params import ParameterError, group, param

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import param_tables  # noqa: E402  (tools/param_tables.py)

NODES = ("euler_angles", "control2", "constant_cmd_vel", "pybullet_sim", "coverage")
# Where a node's parameter table is kept: the README for the nodes a robot runs, docs/ for the simulator's.
TABLE_FILES = {node: path for path, nodes in param_tables.TABLE_FILES.items() for node in nodes}
# Launch-file defaults that differ from the node's own, on purpose; each must still be inside the range.
INTENTIONAL = {
    ("sim.launch", "sensor_timeout"): "flat out at 20x real time, 0.2 s of sim time is 10 ms of wall time",
    ("sim.launch", "sync_topics"): "the simulator follows euler_angles so that it never outruns the nodes",
}


@dataclass(frozen=True)
class Inner:
    noise: float = param(0.1, "noise, m", 0.0, 1.0)


@dataclass(frozen=True)
class Outer:
    gain: float = param(0.2, "a gain", 0.0, 5.0, min_exclusive=True)
    mode: str = param("a", "a mode", choices=("a", "b"))
    count: int = param(3, "a count", 1, 10)
    on: bool = param(True, "a switch | with a bar")
    inner: Inner = group(Inner, prefix="imu_")
    note: str = "not a parameter"


def test_specs_come_from_the_fields_in_order_with_groups_prefixed():
    names = [(spec.name, spec.kind, spec.default) for spec in params.specs(Outer)]
    assert names == [("gain", float, 0.2), ("mode", str, "a"), ("count", int, 3), ("on", bool, True),
                     ("imu_noise", float, 0.1)]


def test_load_validates_every_value_and_names_the_bad_one():
    config = params.load(Outer, {"gain": "4e-1", "imu_noise": 0.5, "unknown": 1})
    assert (config.gain, config.inner.noise, config.note) == (0.4, 0.5, "not a parameter")
    assert params.load(Outer, {}) == Outer()
    for raw, fragment in (({"gain": 0.0}, "~gain = 0.0: too small; allowed: (0.0, 5.0]"),
                          ({"mode": "c"}, "~mode = 'c': unknown value"), ({"count": 2.5}, "not an integer"),
                          ({"on": 1}, "not a boolean"), ({"imu_noise": 2.0}, "~imu_noise = 2.0: too large")):
        with pytest.raises(ParameterError, match=re.escape(fragment)):
            params.load(Outer, raw)


def test_replace_validates_and_leaves_the_original_alone():
    config = Outer()
    changed = params.replace(config, gain=1.0)
    assert (changed.gain, config.gain) == (1.0, 0.2)
    with pytest.raises(ParameterError, match="too large"):
        params.replace(config, gain=6.0)
    with pytest.raises(ParameterError, match="unknown parameter"):
        params.replace(config, noise=0.2)   # a group's parameter goes by its prefixed name


def test_replace_reaches_a_groups_parameters_by_their_prefixed_names_and_validates_them():
    config = Outer()
    changed = params.replace(config, imu_noise=0.2, gain=1.0)
    assert (changed.inner.noise, changed.gain, config.inner.noise) == (0.2, 1.0, 0.1)
    with pytest.raises(ParameterError, match="imu_noise"):
        params.replace(config, imu_noise=2.0)


def test_flat_values_name_every_parameter_as_the_node_does():
    assert params.flat_values(Outer()) == {"gain": 0.2, "mode": "a", "count": 3, "on": True, "imu_noise": 0.1}


def test_markdown_table_escapes_bars_and_writes_booleans_as_ros_does():
    table = params.markdown_table(params.specs(Outer))
    assert "| `~on` | `true` | true or false | a switch \\| with a bar |" in table
    assert "| `~gain` | `0.2` | (0.0, 5.0] | a gain |" in table


def node_specs(node_type: str) -> Dict[str, params.ParamSpec]:
    module = importlib.import_module("dynamic_drive.nodes." + node_type)
    return {spec.name: spec for config in module.CONFIGS for spec in params.specs(config)}


ARG = re.compile(r"^\$\(arg (\w+)\)$")


def launch_bindings(path: str, renames: Optional[Dict[str, str]] = None) -> List[Tuple[str, str, str]]:
    """(top file's arg, node type, parameter) for every ``<param>`` of a dynamic_drive node, following
    ``<include>`` args. ``renames`` maps an included file's args to the top file's ("": a literal or not
    passed, so that file's own test checks its default); the arg is "" for a literal value."""
    root = ElementTree.parse(path).getroot()
    bindings = []
    for node in root.iter("node"):
        if node.get("pkg") != "dynamic_drive":
            continue
        for child in node.findall("param"):
            match = ARG.match(child.get("value", ""))
            if match:
                arg = match.group(1) if renames is None else renames.get(match.group(1), "")
                bindings.append((arg, node.get("type"), child.get("name")))
            else:
                bindings.append(("", node.get("type"), child.get("name")))   # a literal: name and range only
    for include in root.iter("include"):
        inner = include.get("file").replace("$(find dynamic_drive)", ROOT)
        inner_renames = {}
        for child in include.findall("arg"):
            match = ARG.match(child.get("value", ""))
            outer = "" if not match else match.group(1) if renames is None else renames.get(match.group(1), "")
            inner_renames[child.get("name")] = outer
        bindings.extend(launch_bindings(inner, inner_renames))
    return bindings


@pytest.mark.ros
@pytest.mark.parametrize("launch_file", sorted(glob.glob(os.path.join(ROOT, "launch", "*.launch"))),
                         ids=os.path.basename)
def test_launch_arg_defaults_equal_the_declared_defaults(launch_file):
    from roslaunch.loader import convert_value

    name = os.path.basename(launch_file)
    root = ElementTree.parse(launch_file).getroot()
    defaults = {arg.get("name"): arg.get("default") for arg in root.findall("arg")}
    checked = 0
    for arg, node_type, parameter in launch_bindings(launch_file):
        specs = node_specs(node_type)
        assert parameter in specs, "{}: {} sets ~{}, which it does not declare".format(name, node_type, parameter)
        default = defaults.get(arg)
        if default is None or default.startswith("$("):
            continue   # a literal, an include's own arg, or a computed default
        spec = specs[parameter]
        value = spec.check(convert_value(default, "auto") if spec.kind is not str else default)
        if (name, arg) in INTENTIONAL:
            assert value != spec.default, "{} arg {} no longer overrides ~{}: drop it from INTENTIONAL".format(
                name, arg, parameter)
        else:
            assert value == spec.default, "{} arg {} = {!r}, but {}'s ~{} defaults to {!r}".format(
                name, arg, default, node_type, parameter, spec.default)
        checked += 1
    assert checked >= 5   # the parser found the file's bindings


@pytest.mark.ros
@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(ROOT, "config", "*.yaml"))), ids=os.path.basename)
def test_config_yaml_values_equal_the_declared_defaults(path):
    node_type = os.path.splitext(os.path.basename(path))[0]   # config/NODE.yaml
    specs = node_specs(node_type)
    with open(path) as handle:
        values = yaml.safe_load(handle)
    assert values
    for key, value in values.items():
        assert key in specs, "{}: ~{} is not a parameter of {}".format(path, key, node_type)
        assert specs[key].check(value) == specs[key].default, "{}: {} = {!r}".format(path, key, value)


@pytest.mark.ros
@pytest.mark.parametrize("node_type", list(NODES) + list(param_tables.OTHER_TABLES))
def test_parameter_tables_in_the_docs_are_the_declarations(node_type):
    table = param_tables.table(node_type)
    with open(os.path.join(ROOT, TABLE_FILES[node_type])) as handle:
        text = handle.read()
    assert table in text, "{}'s table in {} is stale: python tools/param_tables.py --write".format(
        node_type, TABLE_FILES[node_type])
