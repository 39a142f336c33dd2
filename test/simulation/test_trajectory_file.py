"""The simulator's trajectory file (simulation.trajectory_file): what the simulator writes the campaign reads back
exactly."""
import math

import pytest

from dynamic_drive.simulation.trajectory_file import read_trajectory, write_trajectory


def test_a_trajectory_reads_back_bit_for_bit(tmp_path):
    path = str(tmp_path / "run.trajectory.csv")
    samples = [(0.04, 1.0 / 3.0, -2.0 / 7.0, math.pi / 3.0), (0.08, 1e-17, 123456.789012345, -3.14159)]
    write_trajectory(path, (-23.0724, -27.4949, 0.029483), samples)
    assert read_trajectory(path) == (samples, (-23.0724, -27.4949, 0.029483))


def test_a_file_that_is_not_a_trajectory_is_refused(tmp_path):
    path = tmp_path / "other.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a trajectory file"):
        read_trajectory(str(path))
