"""docs/modules.md is every module of src/dynamic_drive/ as it is now (tools/module_map.py), every module, class
and file docs/architecture.md names exists, and the package's layers hold."""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import module_map  # noqa: E402  (tools/module_map.py)

ARCHITECTURE = os.path.join(ROOT, "docs", "architecture.md")


def page(path=module_map.PAGE):
    with open(path) as handle:
        return handle.read()


def test_the_module_map_lists_every_module_with_its_docstrings_first_sentence():
    assert module_map.page_map(page()) == module_map.table(), \
        "docs/modules.md is stale: python tools/module_map.py --write"


def test_the_map_has_a_row_for_each_module_file():
    names = [dotted for dotted, _ in module_map.modules()]
    files = [os.path.relpath(os.path.join(folder, name), module_map.SOURCE)
             for folder, _, found in os.walk(module_map.SOURCE) if "__pycache__" not in folder
             for name in found if name.endswith(".py")]
    assert len(names) == len(set(names)) == len(files)
    assert "control.line_progress" in names and "nodes.control2" in names


def test_the_first_sentence_stops_at_a_full_stop_before_a_capital_not_inside_numbers(tmp_path):
    module = tmp_path / "example.py"
    module.write_text('"""Its formulas (eqs. 4.4-4.8) and GNSS. ROS-free.\n\nMore."""\n')
    assert module_map.first_sentence(str(module)) == "Its formulas (eqs. 4.4-4.8) and GNSS."


def test_every_code_name_on_the_page_outside_the_map_exists():
    """`module.Class.method`, `Class` and `module` names in the prose are there in src/dynamic_drive/."""
    prose = page(ARCHITECTURE)
    everything = []
    for folder, _, found in os.walk(module_map.SOURCE):
        for name in found:
            if name.endswith(".py"):
                with open(os.path.join(folder, name)) as handle:
                    everything.append(handle.read())
    source = "\n".join(everything)
    modules = {dotted for dotted, _ in module_map.modules()}
    checked = 0
    for name in re.findall(r"`([A-Za-z_][A-Za-z0-9_.]*)`", prose):
        if name.endswith(".py"):   # a module's file
            assert name[:-3].replace(".", "/").rpartition("/")[2] in {m.rpartition(".")[2] for m in modules}, name
            continue
        parts = name.split(".")
        known = max((k for k in range(len(parts) + 1) if ".".join(parts[:k]) in modules), default=0)
        if known == 0 and not parts[0][0].isupper():
            continue   # a topic, a parameter or a word
        for part in parts[known:]:
            assert re.search(r"(class|def) {}\b".format(part), source), "{} (in {}) is not in the code".format(
                part, name)
        checked += 1
    assert checked >= 20


# The package's layers, lowest first: a module imports only from its own layer or below, never above.
LAYERS = (
    {"geometry", "params", "geodesy", "frames", "orientation", "lockstep", "files", "markers"},
    {"control", "simulation", "teleop", "coverage"},
    {"pipeline"},
    {"replay", "campaign"},
    {"nodes"},
)


# Function-level imports kept, each for a dependency its caller does not always need (no cycle): replaying a
# robot's bags needs neither pybullet (golden's generator) nor matplotlib (replay_bag --no-plot).
LAZY_IMPORTS = {("dynamic_drive.replay.golden", "dynamic_drive.simulation.drive"),
                ("dynamic_drive.replay.golden", "dynamic_drive.simulation.world"),
                ("dynamic_drive.replay.cli", "dynamic_drive.replay.plot")}


def _layer(dotted):
    """The layer of a module named ``dynamic_drive.X...`` (None: not in a layer, e.g. the generated msg)."""
    parts = dotted.split(".")
    top = parts[1] if len(parts) > 1 else ""
    for index, names in enumerate(LAYERS):
        if top in names:
            return index
    return None


def _imports(path):
    """(line, imported dynamic_drive module, at module level) of every import of the package in a file."""
    import ast

    with open(path) as handle:
        tree = ast.parse(handle.read())
    top_level = {id(node) for node in tree.body}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("dynamic_drive."):
            found.append((node.lineno, node.module, id(node) in top_level))
        elif isinstance(node, ast.Import):
            found += [(node.lineno, alias.name, id(node) in top_level) for alias in node.names
                      if alias.name.startswith("dynamic_drive.")]
    return found


def test_no_module_imports_from_a_layer_above_its_own_nor_inside_a_function_within_the_package():
    upward, inside = [], []
    for folder, _, found in os.walk(module_map.SOURCE):
        if "__pycache__" in folder:
            continue
        for name in sorted(f for f in found if f.endswith(".py")):
            path = os.path.join(folder, name)
            relative = os.path.relpath(path, module_map.SOURCE)[:-3].replace(os.sep, ".")
            _check_imports("dynamic_drive." + relative, path, upward, inside)
    assert not upward, upward
    assert not inside, inside


def _check_imports(dotted, path, upward, inside):
    own = _layer(dotted)
    if own is None:
        return
    for line, imported, top_level in _imports(path):
        theirs = _layer(imported)
        if theirs is not None and theirs > own:
            upward.append("{}:{} imports {}".format(dotted, line, imported))
        if not top_level and theirs is not None and (dotted, imported) not in LAZY_IMPORTS:
            inside.append("{}:{} imports {} inside a function".format(dotted, line, imported))


def test_the_package_has_no_import_cycle():
    graph = {}
    for folder, _, found in os.walk(module_map.SOURCE):
        if "__pycache__" in folder:
            continue
        for name in found:
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                dotted = "dynamic_drive." + os.path.relpath(path, module_map.SOURCE)[:-3].replace(os.sep, ".")
                dotted = dotted[:-len(".__init__")] if dotted.endswith(".__init__") else dotted
                graph[dotted] = {imported for _, imported, _ in _imports(path)}
    state = {}

    def visit(module, path):
        state[module] = "open"
        for imported in sorted(graph.get(module, ())):
            if state.get(imported) == "open":
                raise AssertionError("import cycle: " + " -> ".join(path + [imported]))
            if imported in graph and imported not in state:
                visit(imported, path + [imported])
        state[module] = "done"

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])


def test_no_two_test_files_share_a_name():
    """pytest imports test files by their base name (the folders are not packages): a second test_cli.py would
    shadow the first one's helpers for whoever imports them."""
    names = [name for folder, _, found in os.walk(os.path.join(ROOT, "test")) for name in found
             if name.startswith("test_") and name.endswith(".py")]
    assert len(names) == len(set(names)), sorted(n for n in set(names) if names.count(n) > 1)
