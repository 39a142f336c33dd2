"""What rviz shows besides the robot: the intended line, the driven path and the terrain, as plain numbers.
ROS-free (the nodes turn them into visualization_msgs/Marker and nav_msgs/Path).
"""
import math
from typing import List, Optional, Tuple

import numpy as np

Point = Tuple[float, float, float]
UNLIMITED_LINE = 100.0   # m of line drawn for a drive without a distance
MAX_TRIANGLES = 200000   # a terrain marker beyond this is thinned (rviz draws a few hundred thousand at ease)


def line_points(origin: Tuple[float, float], direction: float, length: float, z: float = 0.0) -> List[Point]:
    """The two ends (m, in the line's frame) of the line from ``origin`` along ``direction`` (rad) for
    ``length`` m (UNLIMITED_LINE when 0 or infinite); a negative length draws it backwards (reversing)."""
    if length == 0.0 or not math.isfinite(length):
        length = math.copysign(UNLIMITED_LINE, length if length else 1.0)
    x, y = origin
    return [(x, y, z), (x + length * math.cos(direction), y + length * math.sin(direction), z)]


class PathDecimator:
    """Driven positions kept at least ``spacing`` m apart (10 per metre at 0.1 m), at most ``limit`` of them
    (the oldest dropped): what ``~path`` publishes."""

    def __init__(self, spacing: float = 0.1, limit: int = 20000) -> None:
        if not spacing > 0.0:
            raise ValueError("spacing must be > 0 m")
        self.spacing = spacing
        self.limit = limit
        self.points: List[Point] = []

    def clear(self) -> None:
        self.points = []

    def add(self, x: float, y: float, z: float = 0.0) -> bool:
        """Keep (x, y, z) if it is ``spacing`` from the last kept point; True when kept. NaN/inf are refused."""
        if not all(math.isfinite(v) for v in (x, y, z)):
            return False
        if self.points:
            last = self.points[-1]
            if math.hypot(x - last[0], y - last[1]) < self.spacing:
                return False
        self.points.append((x, y, z))
        if len(self.points) > self.limit:
            del self.points[0]
        return True


def mesh_triangles(triangles: np.ndarray, limit: int = MAX_TRIANGLES) -> np.ndarray:
    """A mesh's (n, 3, 3) triangles, every k-th kept when there are more than ``limit``."""
    step = max(1, int(math.ceil(len(triangles) / float(limit))))
    return triangles[::step]


def _every(count: int, stride: int) -> np.ndarray:
    """Every ``stride``-th index of ``count``, and the last one."""
    return np.unique(np.append(np.arange(0, count, stride), count - 1))


def heightmap_triangles(xs: np.ndarray, ys: np.ndarray, heights: np.ndarray,
                        limit: int = MAX_TRIANGLES) -> np.ndarray:
    """A heightmap (heights[i, j] at xs[i], ys[j], m) as (n, 3, 3) triangles, two per cell of a grid thinned so
    that there are at most ``limit``; cells with a NaN corner are left out."""
    cells = max(1, (len(xs) - 1) * (len(ys) - 1))
    stride = max(1, int(math.ceil(math.sqrt(2.0 * cells / float(limit)))))
    ii, jj = _every(len(xs), stride), _every(len(ys), stride)
    gx, gy = np.meshgrid(xs[ii], ys[jj], indexing="ij")
    grid = np.stack([gx, gy, heights[np.ix_(ii, jj)]], axis=-1)   # (a, b, 3)
    a, b, c, d = grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]
    triangles = np.concatenate([np.stack([a, b, c], axis=-2).reshape(-1, 3, 3),
                                np.stack([a, c, d], axis=-2).reshape(-1, 3, 3)])
    return triangles[np.isfinite(triangles).all(axis=(1, 2))]


def terrain_triangles(xs: np.ndarray, ys: np.ndarray, heights: np.ndarray,
                      mesh: Optional[np.ndarray] = None) -> np.ndarray:
    """The terrain a world collides with, as triangles: its mesh where it has one, else its heightmap."""
    if mesh is not None:
        return mesh_triangles(mesh)
    return heightmap_triangles(xs, ys, heights)
