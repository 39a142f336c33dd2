"""Height maps of triangle meshes: the highest surface above each point, as a ray cast straight down meets it.
ROS-free (numpy)."""
import math
from typing import Optional, Tuple

import numpy as np


def heights_under(triangles: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The highest surface of ``triangles`` above each (x, y) of ``points`` (m; NaN where there is none): what
    a ray cast straight down from above meets. Exact (barycentric), for checks: O(points x triangles)."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    heights = np.full(len(points), np.nan)
    for index, (px, py) in enumerate(points):
        v0 = b[:, :2] - a[:, :2]
        v1 = c[:, :2] - a[:, :2]
        v2 = np.array([px, py]) - a[:, :2]
        denominator = v0[:, 0] * v1[:, 1] - v1[:, 0] * v0[:, 1]
        valid = np.abs(denominator) > 1e-12
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (v2[:, 0] * v1[:, 1] - v1[:, 0] * v2[:, 1]) / denominator
            v = (v0[:, 0] * v2[:, 1] - v2[:, 0] * v0[:, 1]) / denominator
            inside = valid & (u >= -1e-9) & (v >= -1e-9) & (u + v <= 1.0 + 1e-9)
        if inside.any():
            z = a[inside, 2] + u[inside] * (b[inside, 2] - a[inside, 2]) + v[inside] * (c[inside, 2] - a[inside, 2])
            heights[index] = z.max()
    return heights


def rasterize(triangles: np.ndarray, cell: float, bounds: Optional[Tuple[float, float, float, float]] = None
              ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A height map of the highest surface: (xs, ys, heights[len(xs), len(ys)]) at ``cell`` m spacing over
    ``bounds`` (x0, y0, x1, y1; default: the triangles' extent); NaN where no triangle lies."""
    if bounds is None:
        bounds = (triangles[..., 0].min(), triangles[..., 1].min(), triangles[..., 0].max(), triangles[..., 1].max())
    x0, y0, x1, y1 = bounds
    xs = x0 + cell * np.arange(int(math.floor((x1 - x0) / cell)) + 1)
    ys = y0 + cell * np.arange(int(math.floor((y1 - y0) / cell)) + 1)
    heights = np.full((len(xs), len(ys)), -np.inf)
    for a, b, c in triangles:
        lo = np.minimum(np.minimum(a, b), c)
        hi = np.maximum(np.maximum(a, b), c)
        i0, i1 = int(math.ceil((lo[0] - x0) / cell)), int(math.floor((hi[0] - x0) / cell))
        j0, j1 = int(math.ceil((lo[1] - y0) / cell)), int(math.floor((hi[1] - y0) / cell))
        i0, j0 = max(i0, 0), max(j0, 0)
        i1, j1 = min(i1, len(xs) - 1), min(j1, len(ys) - 1)
        if i1 < i0 or j1 < j0:
            continue
        gx, gy = np.meshgrid(xs[i0:i1 + 1], ys[j0:j1 + 1], indexing="ij")
        v0, v1 = b[:2] - a[:2], c[:2] - a[:2]
        denominator = v0[0] * v1[1] - v1[0] * v0[1]
        if abs(denominator) < 1e-12:
            continue   # seen edge-on from above: a vertical wall, no top surface of its own
        px, py = gx - a[0], gy - a[1]
        u = (px * v1[1] - v1[0] * py) / denominator
        v = (v0[0] * py - px * v0[1]) / denominator
        inside = (u >= -1e-9) & (v >= -1e-9) & (u + v <= 1.0 + 1e-9)
        z = np.where(inside, a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]), -np.inf)
        block = heights[i0:i1 + 1, j0:j1 + 1]
        np.maximum(block, z, out=block)
    heights[np.isneginf(heights)] = np.nan
    return xs, ys, heights
