#!/usr/bin/env python3
"""Convert Clearpath's Gazebo worlds (COLLADA) into the triangle meshes the simulator loads: worlds/NAME.npz.

    source env.sh && python tools/convert_worlds.py [--source ../shared/reference/cpr_gazebo_417815e]

Each world is every collision mesh that Gazebo loaded for it, at the origin, unrotated, scale 1 (what the
source's launch, world and URDF files say; see its README):

- inspection: cpr_inspection_gazebo's URDF mesh ``meshes/inspection_world.dae`` and the ``water_table`` model's
  finer collision mesh of the same terrain, ``models/water_table/meshes/inspection_world.dae``; the robot rests
  on whichever is higher.
- agriculture: cpr_agriculture_gazebo's ``meshes/agriculture_world.dae`` whole (ground, barn, solar panels,
  fences and the rest).

Written per world: the triangles (unique vertices in m, float64, and int32 indices), a height map of the
highest surface at RASTER_CELL m for plots, map-edge checks and slope statistics, and the SHA-256 of each
source file. Clearpath's BSD-3 license is copied beside them (worlds/LICENSE.clearpath.txt). Run it again only
if the sources change; the files are committed, because users do not have the sources.
"""
import argparse
import hashlib
import os
import shutil
import sys
from typing import Dict, List, Tuple

import numpy as np

from dynamic_drive.files import atomic_path
from dynamic_drive.simulation.collada import read_triangles
from dynamic_drive.simulation.heightmap import rasterize

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
RASTER_CELL = 0.5   # m
WORLDS: Dict[str, List[str]] = {
    "inspection": ["cpr_inspection_gazebo/meshes/inspection_world.dae",
                   "cpr_inspection_gazebo/models/water_table/meshes/inspection_world.dae"],
    "agriculture": ["cpr_agriculture_gazebo/meshes/agriculture_world.dae"],
}
LICENSE = "cpr_inspection_gazebo/docs/LICENSE.txt"


def unique_vertices(triangles: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(vertices (m, 3), indices (n, 3)) of (n, 3, 3) triangles, each distinct vertex once."""
    vertices, inverse = np.unique(triangles.reshape(-1, 3), axis=0, return_inverse=True)
    return vertices, inverse.reshape(-1, 3).astype(np.int32)


def convert(source: str, name: str, out_dir: str) -> str:
    """Write ``out_dir/NAME.npz`` from the world's source meshes; returns its path."""
    files = [os.path.join(source, relative) for relative in WORLDS[name]]
    triangles = np.concatenate([read_triangles(path) for path in files])
    vertices, indices = unique_vertices(triangles)
    xs, ys, heights = rasterize(triangles, RASTER_CELL)
    digests = []
    for path in files:
        with open(path, "rb") as handle:
            digests.append(hashlib.sha256(handle.read()).hexdigest())
    path = os.path.join(out_dir, name + ".npz")
    with atomic_path(path) as partial:
        np.savez_compressed(partial, vertices=vertices, indices=indices, raster_x0=xs[0], raster_y0=ys[0],
                            raster_cell=RASTER_CELL, raster=heights.astype(np.float32),
                            sources=np.array(WORLDS[name]), sha256=np.array(digests))
    return path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", default=os.path.join(ROOT, "..", "shared", "reference", "cpr_gazebo_417815e"),
                        help="cpr_gazebo at commit 417815e (default: ../shared/reference/cpr_gazebo_417815e)")
    parser.add_argument("--out", default=os.path.join(ROOT, "worlds"))
    args = parser.parse_args()
    if not os.path.isdir(args.source):
        print("{}: no such folder (the sources of Clearpath's worlds)".format(args.source), file=sys.stderr)
        return 2
    for name in WORLDS:
        print(convert(args.source, name, args.out))
    shutil.copyfile(os.path.join(args.source, LICENSE), os.path.join(args.out, "LICENSE.clearpath.txt"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
