#!/usr/bin/env python3
"""Screenshots of rviz and of the pybullet window, each with the simulator running, on a virtual X display.

    source env.sh && python tools/screenshots.py            # writes docs/img/rviz.png and docs/img/pybullet.png

test/nodes/test_screenshots.py takes the same screenshots into a temporary folder and checks what is drawn.
Needs Xvfb and scrot (make setup installs them).
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from typing import Dict, List, Sequence

from dynamic_drive.campaign.graph import free_port, local_graph_env
from dynamic_drive.files import atomic_path

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# One run for both: the Husky on Clearpath's inspection slopes in line mode (thesis location 4).
SCENE = ["world:=inspection", "location:=location4", "mode:=line", "speed:=0.8"]
VIEWS: Dict[str, List[str]] = {"rviz": ["rviz:=true"], "pybullet": ["gui:=true"]}
SETTLE_S = 25.0   # wall s from launch to the screenshot: rviz and the window start, the robot drives a while


def free_display() -> int:
    """An X display number no server holds."""
    for number in range(90, 200):
        if not os.path.exists("/tmp/.X{}-lock".format(number)) and not os.path.exists(
                "/tmp/.X11-unix/X{}".format(number)):
            return number
    raise RuntimeError("no free X display between :90 and :199")


def screenshot(view: str, path: str, settle: float = SETTLE_S, extra: Sequence[str] = ()) -> None:
    """Launch sim.launch with ``view``'s args on a private master and a virtual display, wait ``settle`` s,
    and save the screen as PNG ``path``. Raises RuntimeError when a part does not start."""
    display = ":{}".format(free_display())
    home = tempfile.mkdtemp(prefix="dd_shot_")
    port = free_port()
    env = dict(local_graph_env(port, home), DISPLAY=display)
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    launch = None
    try:
        time.sleep(1.5)
        if xvfb.poll() is not None:
            raise RuntimeError("Xvfb did not start on " + display)
        with open(os.path.join(home, "launch.log"), "w") as log:
            launch = subprocess.Popen(["roslaunch", "-p", str(port), "dynamic_drive", "sim.launch", *SCENE,
                                       *VIEWS[view], *extra], env=env, stdout=log, stderr=subprocess.STDOUT,
                                      start_new_session=True)
            time.sleep(settle)
            if launch.poll() is not None:
                with open(os.path.join(home, "launch.log")) as read:
                    raise RuntimeError("sim.launch ended early:\n" + read.read()[-3000:])
            with atomic_path(path) as partial:
                subprocess.run(["scrot", "--overwrite", partial], env=env, check=True, timeout=30)
    finally:
        if launch is not None and launch.poll() is None:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
                launch.wait()
        xvfb.terminate()
        xvfb.wait(timeout=10)
        shutil.rmtree(home, ignore_errors=True)


def main() -> None:
    out = os.path.join(ROOT, "docs", "img")
    os.makedirs(out, exist_ok=True)
    for view in sys.argv[1:] or list(VIEWS):
        path = os.path.join(out, view + ".png")
        screenshot(view, path)
        print(path)


if __name__ == "__main__":
    main()
