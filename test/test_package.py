"""Package smoke tests: the workspace build, generated messages and config, launch files, scripts."""
import glob
import os
import shutil
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Debian ships roslaunch-check outside PATH (it is what roslaunch_add_file_check runs).
ROSLAUNCH_CHECK = shutil.which("roslaunch-check") or "/usr/share/roslaunch/scripts/roslaunch-check"
LAUNCH_FILES = sorted(glob.glob(os.path.join(ROOT, "launch", "*.launch")))

pytestmark = pytest.mark.ros


def test_generated_messages_and_reconfigure_import():
    from dynamic_drive.cfg import Control2Config
    from dynamic_drive.msg import ControllerState, EulerAngles

    msg = EulerAngles(roll=0.1, pitch=0.2, yaw=0.3)
    assert msg._type == "dynamic_drive/EulerAngles" and "header" in msg.__slots__
    assert set(ControllerState.__slots__) >= {"mode", "phase", "yaw_error", "lateral_offset", "distance"}
    assert {p["name"] for p in Control2Config.config_description["parameters"]} >= {"speed", "gain"}


def test_reconfigure_ranges_match_the_validated_specs():
    from dynamic_drive import params
    from dynamic_drive.cfg import Control2Config
    from dynamic_drive.control.config import LIVE_PARAMS, ControllerConfig

    specs = {spec.name: spec for spec in params.specs(ControllerConfig)}
    described = {p["name"]: p for p in Control2Config.config_description["parameters"]}
    assert set(described) == set(LIVE_PARAMS)
    for name, param in described.items():
        spec = specs[name]
        assert (param["default"], param["description"]) == (spec.default, spec.description), name
        assert (param["min"], param["max"]) == (spec.minimum, spec.maximum), name


def required_args(launch_file):
    """The args a user must give (no default, no value): replay.launch's bag."""
    from xml.etree import ElementTree

    root = ElementTree.parse(launch_file).getroot()
    return [a.get("name") for a in root.findall("arg") if a.get("default") is None and a.get("value") is None]


@pytest.mark.parametrize("launch_file", LAUNCH_FILES, ids=[os.path.basename(f) for f in LAUNCH_FILES])
def test_launch_file_passes_roslaunch_check(launch_file):
    # roslaunch-check takes no arg values: a required arg is left unset, and only that is ignored (-i).
    flags = ["-i"] if required_args(launch_file) else []
    proc = subprocess.run([ROSLAUNCH_CHECK, *flags, launch_file], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=120)
    assert proc.returncode == 0 and "FAILURE" not in proc.stdout, proc.stdout


def test_every_script_is_found_by_rosrun():
    for script in sorted(os.listdir(os.path.join(ROOT, "scripts"))):
        found = subprocess.run(["catkin_find", "--first-only", "dynamic_drive", script], stdout=subprocess.PIPE,
                               text=True, timeout=60).stdout.strip()
        assert found, script
        assert os.access(os.path.join(ROOT, "scripts", script), os.X_OK), script


@pytest.mark.parametrize("launch_file", LAUNCH_FILES, ids=[os.path.basename(f) for f in LAUNCH_FILES])
def test_launch_files_give_their_nodes_one_openblas_thread(launch_file, monkeypatch):
    import roslaunch.config

    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.setattr("sys.argv", ["roslaunch"] + [name + ":=given" for name in required_args(launch_file)])
    config = roslaunch.config.load_config_default([launch_file], None)
    ours = [node for node in config.nodes if node.package == "dynamic_drive"]
    assert ours
    for node in ours:
        assert ("OPENBLAS_NUM_THREADS", "1") in node.env_args, node.name
    # optenv: a user's own setting wins
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "4")
    config = roslaunch.config.load_config_default([launch_file], None)
    assert all(("OPENBLAS_NUM_THREADS", "4") in node.env_args for node in config.nodes
               if node.package == "dynamic_drive")


def _sim_launch(monkeypatch, *args):
    """sim.launch's roslaunch config with ``args`` (NAME:=VALUE)."""
    import roslaunch.config

    monkeypatch.setattr("sys.argv", ["roslaunch"] + list(args))
    return roslaunch.config.load_config_default([os.path.join(ROOT, "launch", "sim.launch")], None)


def _sim_launch_nodes(monkeypatch, *args):
    return {node.name: node for node in _sim_launch(monkeypatch, *args).nodes}


@pytest.mark.parametrize("mode", ["thesis", "teleop"])
def test_flat_out_the_nodes_run_sched_batch_and_only_the_simulator_may_be_pinned(monkeypatch, mode):
    paced = _sim_launch_nodes(monkeypatch, "mode:=" + mode, "record:=/tmp/x.bag")
    assert len(paced) == 4 and not any(node.launch_prefix for node in paced.values())
    flat_out = _sim_launch_nodes(monkeypatch, "mode:=" + mode, "record:=/tmp/x.bag", "real_time_factor:=0")
    assert not flat_out["pybullet_sim"].launch_prefix
    assert all(node.launch_prefix == "chrt --batch 0" for name, node in flat_out.items() if name != "pybullet_sim")
    pinned = _sim_launch_nodes(monkeypatch, "mode:=" + mode, "real_time_factor:=0", "sim_cpus:=0",
                               "batch_nodes:=false")
    assert pinned["pybullet_sim"].launch_prefix == "taskset -c 0"
    assert not any(node.launch_prefix for name, node in pinned.items() if name != "pybullet_sim")
    assert _sim_launch_nodes(monkeypatch, "sim_cpus:=2,3")["pybullet_sim"].launch_prefix == "taskset -c 2,3"
    custom = _sim_launch_nodes(monkeypatch, "node_launch_prefix:=nice -n 5")
    assert custom["control2"].launch_prefix == custom["euler_angles"].launch_prefix == "nice -n 5"


def test_the_launch_prefixes_exist_here():
    for tool in ("chrt", "taskset"):
        assert shutil.which(tool), tool
    subprocess.run(["chrt", "--batch", "0", "true"], check=True, timeout=10)


def test_control_launch_starts_from_an_install_space(tmp_path):
    """catkin_make install into a temporary prefix, then control.launch from there: what a robot's
    `catkin_make install` gives (scripts, launch, config and the generated messages all installed)."""
    import socket

    workspace = tmp_path / "ws"
    (workspace / "src").mkdir(parents=True)
    (workspace / "src" / "dynamic_drive").symlink_to(ROOT)
    prefix = tmp_path / "install"
    # Built as on a robot: the system's ROS only, not this clone's devel space.
    workspace_vars = ("CMAKE_PREFIX_PATH", "ROS_PACKAGE_PATH", "PYTHONPATH", "PKG_CONFIG_PATH", "LD_LIBRARY_PATH")
    clean = {key: value for key, value in os.environ.items() if key not in workspace_vars}
    build = subprocess.run(["catkin_make", "-C", str(workspace), "install", "-DCATKIN_ENABLE_TESTING=OFF",
                            "-DCMAKE_INSTALL_PREFIX=" + str(prefix), "-DPYTHON_EXECUTABLE=" + shutil.which("python")],
                           cwd=str(workspace), env=clean, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=900)
    assert build.returncode == 0, build.stdout[-4000:]
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    # Only the install space: no devel space, no source tree on the package path.
    script = (". {prefix}/setup.sh; export ROS_MASTER_URI=http://127.0.0.1:{port}; "
              "test \"$(rospack find dynamic_drive)\" = {prefix}/share/dynamic_drive || exit 3; "
              "roslaunch -p {port} dynamic_drive control.launch & launch=$!; "
              "for i in $(seq 150); do rosservice list 2>/dev/null | grep -q /control2/enable && "
              "rostopic list 2>/dev/null | grep -q /euler_angles && break; sleep 0.2; done; "
              "rosservice list; kill -INT $launch; wait $launch").format(prefix=prefix, port=port)
    env = dict(clean, ROS_HOME=str(tmp_path / "ros_home"), ROS_LOG_DIR=str(tmp_path / "log"))
    run = subprocess.run(["bash", "-c", script], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         timeout=180)
    assert "/control2/enable" in run.stdout and "/euler_angles/reset" in run.stdout, run.stdout[-4000:]


def test_setup_py_installs_every_python_package():
    # A subpackage missing from setup.py works in the devel space and is absent from an install space.
    import ast

    with open(os.path.join(ROOT, "setup.py")) as setup_py:
        tree = ast.parse(setup_py.read())
    listed = next(ast.literal_eval(keyword.value) for keyword in ast.walk(tree)
                  if isinstance(keyword, ast.keyword) and keyword.arg == "packages")
    source = os.path.join(ROOT, "src")
    found = [os.path.relpath(os.path.dirname(init), source).replace(os.sep, ".")
             for init in glob.glob(os.path.join(source, "dynamic_drive", "**", "__init__.py"), recursive=True)]
    assert sorted(listed) == sorted(found)


@pytest.mark.parametrize("pose_source, odom, source", [("odom", "odometry/filtered", "odom"),
                                                       ("gnss", "odometry/filtered", "gnss"),
                                                       ("ground_truth", "odometry/ground_truth", "odom")])
def test_sim_launch_feeds_control2_the_pose_a_robot_has_unless_ground_truth_is_asked(monkeypatch, pose_source, odom,
                                                                                     source):
    config = _sim_launch(monkeypatch, "mode:=line", "pose_source:=" + pose_source, "gnss_tilt_correction:=false",
                         "gnss:=float")
    control2 = next(node for node in config.nodes if node.name == "control2")
    remaps = dict(control2.remap_args)
    assert remaps["odom"] == odom and remaps["fix"] == "navsat/fix"
    params = {name: p.value for name, p in config.params.items()}
    assert params["/control2/pose_source"] == source
    assert params["/control2/gnss_tilt_correction"] is False   # the campaign's untilted runs reach the node
    assert params["/pybullet_sim/gnss"] == "float"
    wanted = params["/pybullet_sim/wait_for_subscribers"]
    assert (odom + ":1") in wanted and ("odometry/ground_truth" in wanted) == (pose_source == "ground_truth")


@pytest.mark.parametrize("physics_engine, speed_policy", [("bullet", "constant"), ("ode", "terrain")])
def test_sim_launch_passes_the_physics_engine_and_the_speed_policy_on(monkeypatch, physics_engine, speed_policy):
    config = _sim_launch(monkeypatch, "mode:=line", "physics_engine:=" + physics_engine,
                         "speed_policy:=" + speed_policy)
    params = {name: p.value for name, p in config.params.items()}
    assert params["/pybullet_sim/physics_engine"] == physics_engine
    assert params["/control2/speed_policy"] == speed_policy

