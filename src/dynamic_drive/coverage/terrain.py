"""The ground under a field, for the planner: heights on a regular grid (m, the field's frame), read from a
height grid file (``.npz`` with ``xs``, ``ys``, ``heights``: heights[i, j] at x = xs[i], y = ys[j]) or taken
from a simulator world's heightmap. Its slope decides the swaths' direction and spacing, and ground steeper
than the robot can hold becomes a hole."""
import bisect
import math
from typing import List, Tuple

import numpy as np
from shapely.geometry import Polygon, box
from shapely.ops import unary_union


class TerrainError(ValueError):
    """A height grid that cannot be used (its name and why)."""


class HeightGrid:
    """Bilinear heights and their gradient over a regular grid; outside it, the edge's heights (flat beyond)."""

    def __init__(self, xs: np.ndarray, ys: np.ndarray, heights: np.ndarray) -> None:
        xs, ys, heights = np.asarray(xs, float), np.asarray(ys, float), np.asarray(heights, float)
        if xs.ndim != 1 or ys.ndim != 1 or len(xs) < 2 or len(ys) < 2 or heights.shape != (len(xs), len(ys)):
            raise TerrainError("a height grid needs xs (n), ys (m) and heights (n, m), n, m >= 2; got {}, {}, {}"
                               .format(xs.shape, ys.shape, heights.shape))
        if not (np.all(np.diff(xs) > 0) and np.all(np.diff(ys) > 0)):
            raise TerrainError("a height grid's xs and ys must increase")
        if not np.all(np.isfinite(heights)):
            raise TerrainError("a height grid's heights must be finite ({} are not)".format(
                int(np.sum(~np.isfinite(heights)))))
        self.xs, self.ys, self.heights = xs, ys, heights
        self._xs, self._ys, self._h = xs.tolist(), ys.tolist(), heights.tolist()   # the scalar path's

    @staticmethod
    def load(path: str) -> "HeightGrid":
        """A ``.npz`` height grid file (TerrainError naming what is missing or wrong)."""
        try:
            with np.load(path) as data:
                return HeightGrid(data["xs"], data["ys"], data["heights"])
        except (OSError, KeyError, ValueError) as error:
            raise TerrainError("{}: not a height grid file ({})".format(path, error)) from None

    @staticmethod
    def flat() -> "HeightGrid":
        """Level ground everywhere."""
        return HeightGrid(np.array([-1e6, 1e6]), np.array([-1e6, 1e6]), np.zeros((2, 2)))

    def height(self, x: float, y: float) -> float:
        """Height (m) at (x, y) (one point, in plain Python: numpy's per-call cost is many times its arithmetic)."""
        xs, ys, h = self._xs, self._ys, self._h
        x, y = min(max(x, xs[0]), xs[-1]), min(max(y, ys[0]), ys[-1])
        i = min(max(bisect.bisect_left(xs, x) - 1, 0), len(xs) - 2)
        j = min(max(bisect.bisect_left(ys, y) - 1, 0), len(ys) - 2)
        tx = (x - xs[i]) / (xs[i + 1] - xs[i])
        ty = (y - ys[j]) / (ys[j + 1] - ys[j])
        low = h[i][j] * (1 - tx) + h[i + 1][j] * tx
        high = h[i][j + 1] * (1 - tx) + h[i + 1][j + 1] * tx
        return low * (1 - ty) + high * ty

    def _interpolate(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        xs, ys, h = self.xs, self.ys, self.heights
        x, y = np.clip(x, xs[0], xs[-1]), np.clip(y, ys[0], ys[-1])
        i = np.clip(np.searchsorted(xs, x) - 1, 0, len(xs) - 2)
        j = np.clip(np.searchsorted(ys, y) - 1, 0, len(ys) - 2)
        tx = (x - xs[i]) / (xs[i + 1] - xs[i])
        ty = (y - ys[j]) / (ys[j + 1] - ys[j])
        low = h[i, j] * (1 - tx) + h[i + 1, j] * tx
        high = h[i, j + 1] * (1 - tx) + h[i + 1, j + 1] * tx
        return low * (1 - ty) + high * ty

    def heights_at(self, points: np.ndarray) -> np.ndarray:
        """Heights (m) at an (n, 2) array of points."""
        return self._interpolate(points[:, 0], points[:, 1])

    def gradients_at(self, points: np.ndarray, step: float = 0.25) -> Tuple[np.ndarray, np.ndarray]:
        """(dz/dx, dz/dy) at an (n, 2) array of points, as :meth:`gradient`."""
        x, y = points[:, 0], points[:, 1]
        return ((self._interpolate(x + step, y) - self._interpolate(x - step, y)) / (2 * step),
                (self._interpolate(x, y + step) - self._interpolate(x, y - step)) / (2 * step))

    def gradient(self, x: float, y: float, step: float = 0.25) -> Tuple[float, float]:
        """(dz/dx, dz/dy) at (x, y), by central differences ``step`` m either side."""
        return ((self.height(x + step, y) - self.height(x - step, y)) / (2 * step),
                (self.height(x, y + step) - self.height(x, y - step)) / (2 * step))


def roll_and_pitch(gradient: Tuple[float, float], heading: float) -> Tuple[float, float]:
    """A robot's |roll| and pitch (rad, nose up positive) standing on ground of ``gradient`` (dz/dx, dz/dy) headed
    ``heading`` (rad, REP-103)."""
    gx, gy = gradient
    along = gx * math.cos(heading) + gy * math.sin(heading)
    across = -gx * math.sin(heading) + gy * math.cos(heading)
    return abs(math.atan(across)), math.atan(along)


def too_steep(grid: HeightGrid, region: Polygon, max_slope: float, cell: float) -> Polygon:
    """The parts of ``region`` whose slope exceeds ``max_slope`` (rad), as a union of ``cell``-sized squares
    (checked at each square's centre): ground a robot cannot stand on at every heading, so cannot turn on."""
    if cell <= 0.0:
        raise ValueError("cell must be > 0")
    x0, y0, x1, y1 = region.bounds
    limit = math.tan(max_slope)
    squares: List[Polygon] = []
    for x in np.arange(x0, x1, cell):
        for y in np.arange(y0, y1, cell):
            gx, gy = grid.gradient(x + cell / 2, y + cell / 2, step=cell / 2)
            if math.hypot(gx, gy) > limit:
                squares.append(box(x, y, x + cell, y + cell))
    return unary_union(squares).intersection(region) if squares else Polygon()
