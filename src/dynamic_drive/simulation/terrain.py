"""Terrain worlds: a triangle mesh (Clearpath's worlds, converted by tools/convert_worlds.py) or a heightmap
made from a few named features, in a YAML file with start poses. ROS-free.

World frame: REP-103 ENU-like (x east, y north, z up), m. A mesh world file (``worlds/NAME.yaml``) says::

    name: inspection
    mesh: inspection.npz    # beside the YAML: triangles and a height map of the highest surface
    locations: ...

and a heightmap world file says::

    name: inspection
    size: [64.0, 48.0]      # x, y extent, m
    center: [-4.0, -18.0]   # world x, y of the middle of the map, m
    cell: 0.1               # m; must be smaller than the wheel radius (Husky: 0.165 m)
    features:               # summed; every height in m
      - {type: plane, grade_x: 0.0, grade_y: 0.02}
      - {type: hill, x: 10, y: -20, sigma_x: 6, sigma_y: 4, height: 2.5}
      - {type: ridge, x0: 0, y0: 0, angle: 0.3, sigma: 3, height: 1.0}   # infinite gaussian ridge
      - {type: ramp, x0: 0, y0: 0, angle: 0, start: 30, end: 40, rise: 3}  # smooth step along a heading
      - {type: roughness, amplitude: 0.03, wavelength: 1.5, seed: 7}   # smooth seeded noise
    locations:
      location3: {x: 16.0, y: -10.46, yaw: 0.0, distance: 41.0, direction: reverse}

``distance`` is the run length of the thesis's experiment there and ``direction`` whether it drove forward or in
reverse (the thesis drove location 3 in reverse: x decreases while yaw stays near 0, Tables 4 and 8).
"""
import math
import os
import zipfile
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import yaml

from dynamic_drive.simulation.heightmap import heights_under

FEATURE_TYPES = ("plane", "hill", "ridge", "ramp", "roughness")


class WorldFileError(ValueError):
    """A world file (YAML or mesh) that is missing or cannot be read; the message names the file."""


@dataclass(frozen=True)
class Mesh:
    """A static triangle mesh in the world frame: what the simulator collides a mesh world with."""

    vertices: np.ndarray   # (m, 3), m
    indices: np.ndarray    # (n, 3) into vertices
    source: str            # the .npz file it came from

    @property
    def triangles(self) -> np.ndarray:
        """(n, 3, 3) vertex coordinates, m."""
        return self.vertices[self.indices]


def grid_mesh(xs: np.ndarray, ys: np.ndarray, heights: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """A height grid (heights[i, j] at xs[i], ys[j], m) as (vertices, indices): two triangles per cell,
    counter-clockwise seen from above (normals up)."""
    nx, ny = heights.shape
    grid_x, grid_y = np.meshgrid(xs, ys, indexing="ij")
    vertices = np.stack([grid_x, grid_y, heights], axis=-1).reshape(-1, 3)
    index = np.arange(nx * ny).reshape(nx, ny)
    v00, v10, v01, v11 = index[:-1, :-1], index[1:, :-1], index[:-1, 1:], index[1:, 1:]
    lower = np.stack([v00, v10, v11], axis=-1).reshape(-1, 3)
    upper = np.stack([v00, v11, v01], axis=-1).reshape(-1, 3)
    return vertices, np.concatenate([lower, upper])


@dataclass
class Location:
    """A named start pose (m, rad) and the thesis's run from it."""

    name: str
    x: float
    y: float
    yaw: float
    distance: float
    direction: str = "forward"   # or "reverse"

    @property
    def sign(self) -> float:
        """+1 forward, -1 reverse: multiply the speed by it."""
        return -1.0 if self.direction == "reverse" else 1.0


@dataclass(frozen=True)
class WorldPhysics:
    """The physics block of the Gazebo world a world stands for: ODE's step (s), quick-solver iterations and its
    successive over-relaxation factor. Defaults: SDF's (Gazebo's empty.world)."""

    step_size: float = 0.001
    iterations: int = 50
    sor: float = 1.3


@dataclass
class Terrain:
    """A heightmap on a regular grid. ``heights[i, j]`` is the height at x = xs[i], y = ys[j] (m). A mesh world
    also has its ``mesh``: then the heightmap is the mesh's highest surface sampled for plots and map-edge checks
    (NaN where the mesh is not), and heights are taken from the triangles themselves."""

    name: str
    xs: np.ndarray
    ys: np.ndarray
    heights: np.ndarray
    cell: float
    locations: Dict[str, Location] = field(default_factory=dict)
    description: str = ""
    mesh: Optional[Mesh] = None
    physics: WorldPhysics = WorldPhysics()

    @property
    def is_flat(self) -> bool:
        """Every height the same (the empty world)."""
        return self.mesh is None and float(np.ptp(self.heights)) == 0.0

    @property
    def center(self) -> Tuple[float, float]:
        return float((self.xs[0] + self.xs[-1]) / 2.0), float((self.ys[0] + self.ys[-1]) / 2.0)

    def contains(self, x: float, y: float) -> bool:
        """Whether world (x, y) (m) is over the map (for a mesh world: over a cell the mesh covers)."""
        if not (self.xs[0] <= x <= self.xs[-1] and self.ys[0] <= y <= self.ys[-1]):
            return False
        if self.mesh is None:
            return True
        i, j = int(round((x - self.xs[0]) / self.cell)), int(round((y - self.ys[0]) / self.cell))
        return bool(np.isfinite(self.heights[i, j]))

    def height_at(self, x: float, y: float) -> float:
        """Height (m) at world (x, y): of a mesh world's highest surface there (NaN off the mesh), else bilinear
        in the heightmap, clamped at the map's edge."""
        if self.mesh is not None:
            return float(heights_under(self.mesh.triangles, np.array([[x, y]]))[0])
        fx = float(np.clip((x - self.xs[0]) / self.cell, 0.0, len(self.xs) - 1.000001))
        fy = float(np.clip((y - self.ys[0]) / self.cell, 0.0, len(self.ys) - 1.000001))
        i, j = int(fx), int(fy)
        tx, ty = fx - i, fy - j
        h = self.heights
        low = h[i, j] * (1 - tx) + h[i + 1, j] * tx
        high = h[i, j + 1] * (1 - tx) + h[i + 1, j + 1] * tx
        return float(low * (1 - ty) + high * ty)

    def gradient_at(self, x: float, y: float) -> Tuple[float, float]:
        """(dz/dx, dz/dy) at (x, y) by central differences over one cell."""
        d = self.cell
        return ((self.height_at(x + d, y) - self.height_at(x - d, y)) / (2 * d),
                (self.height_at(x, y + d) - self.height_at(x, y - d)) / (2 * d))

    def run_statistics(self, location: Location, samples: int = 400) -> Dict[str, float]:
        """Grades along the straight run from ``location``: max/mean |grade| along it and across it (percent)."""
        heading = location.yaw if location.sign > 0 else location.yaw + math.pi
        cx, cy = math.cos(heading), math.sin(heading)
        along, across = [], []
        for k in range(samples + 1):
            s = location.distance * k / samples
            gx, gy = self.gradient_at(location.x + s * cx, location.y + s * cy)
            along.append(abs(gx * cx + gy * cy))
            across.append(abs(-gx * cy + gy * cx))
        end_x, end_y = location.x + location.distance * cx, location.y + location.distance * cy
        return {
            "max_grade_pct": 100.0 * max(along), "mean_grade_pct": 100.0 * float(np.mean(along)),
            "max_cross_slope_pct": 100.0 * max(across), "mean_cross_slope_pct": 100.0 * float(np.mean(across)),
            "rise_m": self.height_at(end_x, end_y) - self.height_at(location.x, location.y),
        }


def _feature(kind: str, spec: Dict[str, Any], gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    if kind == "plane":
        return spec.get("grade_x", 0.0) * gx + spec.get("grade_y", 0.0) * gy + spec.get("z", 0.0)
    if kind == "hill":
        return spec["height"] * np.exp(-0.5 * (((gx - spec["x"]) / spec["sigma_x"]) ** 2
                                               + ((gy - spec["y"]) / spec["sigma_y"]) ** 2))
    if kind in ("ridge", "ramp"):
        angle = spec.get("angle", 0.0)
        along = (gx - spec.get("x0", 0.0)) * math.cos(angle) + (gy - spec.get("y0", 0.0)) * math.sin(angle)
        if kind == "ridge":
            across = -(gx - spec.get("x0", 0.0)) * math.sin(angle) + (gy - spec.get("y0", 0.0)) * math.cos(angle)
            return spec["height"] * np.exp(-0.5 * (across / spec["sigma"]) ** 2)
        # smoothstep from 0 at `start` to `rise` at `end` (m along the heading)
        t = np.clip((along - spec["start"]) / (spec["end"] - spec["start"]), 0.0, 1.0)
        return spec["rise"] * t * t * (3.0 - 2.0 * t)
    if kind == "roughness":
        # Sum of seeded random plane waves: smooth, isotropic, no grid artefacts, the same waves on every machine
        # (numpy's cosine, chosen by CPU, may differ in the heights' last bits: docs/pose_sources.md on geodesy).
        rng = np.random.RandomState(spec.get("seed", 0))
        total = np.zeros_like(gx)
        waves = int(spec.get("waves", 24))
        for _ in range(waves):
            theta = rng.uniform(0, 2 * math.pi)
            k = 2 * math.pi / (spec["wavelength"] * rng.uniform(0.7, 1.4))
            phase = rng.uniform(0, 2 * math.pi)
            total += np.cos(k * (gx * math.cos(theta) + gy * math.sin(theta)) + phase)
        return spec["amplitude"] * total * math.sqrt(2.0 / waves)
    raise ValueError("unknown terrain feature type {!r}; known: {}".format(kind, ", ".join(FEATURE_TYPES)))


def build_terrain(spec: Dict[str, Any]) -> Terrain:
    """Make the heightmap described by a world spec (the parsed YAML)."""
    size_x, size_y = (float(v) for v in spec["size"])
    cx, cy = (float(v) for v in spec.get("center", (0.0, 0.0)))
    cell = float(spec.get("cell", 0.1))
    nx, ny = round(size_x / cell) + 1, round(size_y / cell) + 1
    xs = cx - size_x / 2.0 + cell * np.arange(nx)
    ys = cy - size_y / 2.0 + cell * np.arange(ny)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    heights = np.zeros((nx, ny))
    for feature in spec.get("features", []):
        feature = dict(feature)
        heights += _feature(feature.pop("type"), feature, gx, gy)
    return Terrain(str(spec.get("name", "world")), xs, ys, heights, cell, _locations(spec),
                   str(spec.get("description", "")), physics=_world_physics(spec))


def _locations(spec: Dict[str, Any]) -> Dict[str, Location]:
    return {name: Location(name, float(p["x"]), float(p["y"]), float(p.get("yaw", 0.0)),
                           float(p.get("distance", 50.0)), str(p.get("direction", "forward")))
            for name, p in (spec.get("locations") or {}).items()}


def _world_physics(spec: Dict[str, Any]) -> WorldPhysics:
    """The world's ``physics: {step_size: s, iterations: n, sor: w}`` (SDF's defaults where absent); ValueError if
    bad."""
    block = spec.get("physics") or {}
    physics = WorldPhysics(float(block.get("step_size", WorldPhysics.step_size)),
                           int(block.get("iterations", WorldPhysics.iterations)),
                           float(block.get("sor", WorldPhysics.sor)))
    if not (1e-4 <= physics.step_size <= 0.02) or not 1 <= physics.iterations <= 1000 or not 0.0 < physics.sor < 2.0:
        raise ValueError("physics {}: step_size must be in [0.0001, 0.02] s, iterations in [1, 1000] and sor in "
                         "(0, 2)".format(block))
    return physics


def worlds_dir() -> str:
    """The package's worlds/ folder (source tree or installed share/)."""
    here = os.path.dirname(os.path.abspath(__file__))
    for candidate in (os.path.join(here, "..", "..", "..", "worlds"), os.path.join(here, "..", "..", "worlds")):
        if os.path.isdir(candidate):
            return os.path.normpath(candidate)
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path("dynamic_drive"), "worlds")
    except Exception as error:
        raise FileNotFoundError("cannot find the dynamic_drive worlds/ folder") from error


def _load_mesh(spec: Dict[str, Any], folder: str) -> Terrain:
    path = os.path.join(folder, str(spec["mesh"]))
    try:
        with np.load(path) as data:
            vertices, indices = np.asarray(data["vertices"], dtype=float), np.asarray(data["indices"])
            raster = np.asarray(data["raster"], dtype=float)
            x0, y0, cell = float(data["raster_x0"]), float(data["raster_y0"]), float(data["raster_cell"])
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError) as error:   # missing, not an npz,
        # truncated, or a key missing
        raise WorldFileError("{}: not a readable world mesh ({}: {})".format(path, type(error).__name__,
                                                                          error)) from None
    if (vertices.ndim != 2 or vertices.shape[1] != 3 or indices.ndim != 2 or indices.shape[1] != 3
            or not len(indices) or indices.min() < 0 or indices.max() >= len(vertices)
            or not np.isfinite(vertices).all()):
        raise WorldFileError("{}: not a triangle mesh (vertices {}, indices {})".format(path, vertices.shape,
                                                                                       indices.shape))
    xs = x0 + cell * np.arange(raster.shape[0])
    ys = y0 + cell * np.arange(raster.shape[1])
    return Terrain(str(spec.get("name", "world")), xs, ys, raster, cell, _locations(spec),
                   str(spec.get("description", "")), Mesh(vertices, indices.astype(np.int64), path),
                   _world_physics(spec))


def load_world(name_or_path: str) -> Terrain:
    """Load ``worlds/NAME.yaml`` (or a path to a world YAML); WorldFileError names a missing or bad file."""
    path = name_or_path if name_or_path.endswith(".yaml") else os.path.join(worlds_dir(), name_or_path + ".yaml")
    try:
        with open(path) as handle:
            spec = yaml.safe_load(handle)
    except (OSError, yaml.YAMLError) as error:
        raise WorldFileError("{}: cannot read the world file ({})".format(path, error)) from None
    if not isinstance(spec, dict):
        raise WorldFileError("{}: not a world description (a YAML mapping)".format(path))
    try:
        if "mesh" in spec:
            return _load_mesh(spec, os.path.dirname(os.path.abspath(path)))
        return build_terrain(spec)
    except WorldFileError:
        raise
    except (KeyError, TypeError, ValueError) as error:
        raise WorldFileError("{}: bad world description ({}: {})".format(path, type(error).__name__, error)) from None


def available_worlds() -> List[str]:
    return sorted(f[:-5] for f in os.listdir(worlds_dir()) if f.endswith(".yaml"))


def main(argv: Optional[List[str]] = None) -> None:
    """``python -m dynamic_drive.simulation.terrain``: slope statistics of every world's runs (docs/simulator.md)."""
    del argv
    print("| world | location | run | max grade % | mean grade % | max cross-slope % | mean cross-slope % | rise m |")
    print("|---|---|---|---|---|---|---|---|")
    for name in available_worlds():
        terrain = load_world(name)
        for loc in terrain.locations.values():
            s = terrain.run_statistics(loc)
            print("| {} | {} | {:.0f} m {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:+.2f} |".format(
                name, loc.name, loc.distance, loc.direction, s["max_grade_pct"], s["mean_grade_pct"],
                s["max_cross_slope_pct"], s["mean_cross_slope_pct"], s["rise_m"]))


if __name__ == "__main__":
    main()
