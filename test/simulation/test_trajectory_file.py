"""The simulator's trajectory file (simulation.trajectory_file): what the simulator writes the campaign reads back
exactly."""
import math

import pytest

from dynamic_drive.simulation.trajectory_file import (
    LEFT_TERRAIN,
    RUN_ENDINGS,
    read_run_ending,
    read_trajectory,
    write_trajectory,
)


def test_a_trajectory_reads_back_bit_for_bit(tmp_path):
    path = str(tmp_path / "run.trajectory.csv")
    samples = [(0.04, 1.0 / 3.0, -2.0 / 7.0, math.pi / 3.0), (0.08, 1e-17, 123456.789012345, -3.14159)]
    write_trajectory(path, (-23.0724, -27.4949, 0.029483), samples, LEFT_TERRAIN)
    assert read_trajectory(path) == (samples, (-23.0724, -27.4949, 0.029483))


@pytest.mark.parametrize("ending", RUN_ENDINGS)
def test_the_file_says_how_the_run_ended_and_numpy_reads_it_with_comments_skipped(tmp_path, ending):
    import numpy

    path = str(tmp_path / "run.trajectory.csv")
    write_trajectory(path, (1.0, 2.0, 0.5), [(0.02, 1.5, 2.0, 0.5)], ending)
    assert read_run_ending(path) == ending
    rows = numpy.genfromtxt(path, delimiter=",", names=True, comments="#")
    assert list(rows["x"]) == [1.0, 1.5]


def test_an_unknown_ending_is_refused_and_writes_nothing(tmp_path):
    path = tmp_path / "run.trajectory.csv"
    with pytest.raises(ValueError, match="unknown run ending 'crashed'"):
        write_trajectory(str(path), (1.0, 2.0, 0.5), [], "crashed")
    assert not path.exists()


def test_a_file_without_an_ending_says_none(tmp_path):
    path = tmp_path / "run.trajectory.csv"
    path.write_text("t,x,y,yaw\nnan,1.0,2.0,0.5\n")
    assert read_run_ending(str(path)) is None


def test_a_file_that_is_not_a_trajectory_is_refused(tmp_path):
    path = tmp_path / "other.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a trajectory file"):
        read_trajectory(str(path))
