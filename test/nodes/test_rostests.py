"""Runs every test/*.test with rostest (each spawns its own master on a free port) as a pytest case."""
import glob
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TEST_FILES = sorted(glob.glob(os.path.join(HERE, "*.test")))


@pytest.mark.ros
@pytest.mark.parametrize("test_file", TEST_FILES, ids=[os.path.basename(f) for f in TEST_FILES])
def test_rostest(test_file, tmp_path):
    env = dict(os.environ, ROS_HOME=str(tmp_path / "ros_home"), ROS_LOG_DIR=str(tmp_path / "log"))
    env.pop("ROS_MASTER_URI_OVERRIDE", None)
    proc = subprocess.run(["rostest", "dynamic_drive", os.path.basename(test_file)],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, timeout=600,
                          text=True)
    assert proc.returncode == 0, proc.stdout[-6000:]
    assert "SUMMARY" in proc.stdout and "* RESULT: SUCCESS" in proc.stdout, proc.stdout[-6000:]
