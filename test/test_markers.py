"""What rviz shows besides the robot (markers): the line, the decimated path, the terrain's triangles."""
import math

import numpy as np
import pytest

from dynamic_drive.markers import (
    UNLIMITED_LINE,
    PathDecimator,
    heightmap_triangles,
    line_points,
    mesh_triangles,
)


def test_the_line_runs_from_its_start_for_the_drives_distance_and_backwards_in_reverse():
    assert line_points((1.0, 2.0), 0.0, 10.0, 0.5) == [(1.0, 2.0, 0.5), (11.0, 2.0, 0.5)]
    end = line_points((0.0, 0.0), math.pi / 2, -4.0)[1]
    assert end[:2] == pytest.approx((0.0, -4.0))
    assert line_points((0.0, 0.0), 0.0, 0.0)[1][0] == UNLIMITED_LINE
    assert line_points((0.0, 0.0), 0.0, math.inf)[1][0] == UNLIMITED_LINE


def test_the_path_keeps_at_most_ten_poses_per_metre_and_refuses_nan():
    path = PathDecimator(0.1, limit=1000)
    for k in range(1001):
        path.add(k * 0.01, 0.0)        # 10 m in 1 cm steps
    assert 90 <= len(path.points) <= 101   # at most one every 10 cm (rounding skips a few)
    assert all(b[0] - a[0] >= 0.1 - 1e-12 for a, b in zip(path.points, path.points[1:]))
    assert not path.add(float("nan"), 0.0) and not path.add(20.0, float("inf"))
    small = PathDecimator(1.0, limit=3)
    for k in range(5):
        small.add(float(k), 0.0)
    assert [p[0] for p in small.points] == [2.0, 3.0, 4.0]   # the oldest dropped
    with pytest.raises(ValueError):
        PathDecimator(0.0)


def test_a_heightmap_becomes_two_triangles_a_cell_at_its_heights_without_nan_cells():
    xs, ys = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0])
    heights = np.array([[0.0, 1.0], [2.0, 3.0], [4.0, np.nan]])
    triangles = heightmap_triangles(xs, ys, heights)
    assert triangles.shape == (2, 3, 3)    # the cell with a NaN corner is left out
    corners = {tuple(v) for t in triangles for v in t}
    assert corners == {(0.0, 0.0, 0.0), (1.0, 0.0, 2.0), (1.0, 1.0, 3.0), (0.0, 1.0, 1.0)}


def test_big_terrains_are_thinned_to_the_limit():
    xs = ys = np.linspace(0.0, 100.0, 501)
    heights = np.zeros((501, 501))
    assert len(heightmap_triangles(xs, ys, heights, limit=10000)) <= 10000
    triangles = np.zeros((25000, 3, 3))
    assert len(mesh_triangles(triangles, limit=10000)) <= 10000
