"""Triangles of a COLLADA (.dae) file in its world frame, as Gazebo loads a collision mesh: what
tools/convert_worlds.py turns into worlds/NAME.npz (the simulator itself loads those, not COLLADA). ROS-free
(numpy; the file read by pycollada, Debian's python3-collada).

pycollada places each geometry by its ``<visual_scene>`` node tree and turns polygons into triangle fans;
:func:`read_triangles` adds what it leaves to the reader, the ``<unit meter=...>`` scale and the z-up turn of
``<up_axis>``. Anything but geometry (materials, textures, cameras, lights) is ignored. A file that is not
COLLADA, or that pycollada cannot read, raises :class:`ColladaError` naming the file.
"""
import warnings
import xml.etree.ElementTree as ElementTree
from typing import List

import collada
import numpy as np


class ColladaError(ValueError):
    """A COLLADA file that cannot be read; the message names the file and what is wrong."""


def _scene_triangles(document: collada.Collada) -> List[np.ndarray]:
    """Each placed primitive's triangles, in the file's units and up axis."""
    placed: List[np.ndarray] = []
    if document.scene is None:
        return placed
    for geometry in document.scene.objects("geometry"):
        for primitive in geometry.primitives():
            if isinstance(primitive, (collada.polylist.BoundPolylist, collada.polygons.BoundPolygons)):
                primitive = primitive.triangleset()
            if isinstance(primitive, collada.triangleset.BoundTriangleSet) and len(primitive.vertex_index):
                placed.append(np.asarray(primitive.vertex, dtype=float)[primitive.vertex_index])
    return placed


def read_triangles(path: str) -> np.ndarray:
    """Every triangle of the scene in ``path``, (n, 3, 3) vertex coordinates in m, z up, world frame (float64;
    pycollada keeps the file's numbers as float32, a few micrometres at these worlds' 100 m extents)."""
    try:
        with warnings.catch_warnings():
            # pycollada builds its transforms with numpy.matrix, which numpy flags as pending deprecation.
            warnings.simplefilter("ignore", PendingDeprecationWarning)
            document = collada.Collada(path, ignore=[collada.common.DaeUnsupportedError,
                                                     collada.common.DaeBrokenRefError])
            placed = _scene_triangles(document)
    except (OSError, ElementTree.ParseError, collada.common.DaeError, ValueError) as error:
        raise ColladaError("{}: not a readable COLLADA file ({})".format(path, error)) from None
    if document.scene is None:
        raise ColladaError("{}: no <scene> (Gazebo loads the <visual_scene> it names)".format(path))
    if not placed:
        raise ColladaError("{}: no geometry in its scene".format(path))
    triangles = np.concatenate(placed) * float(document.assetInfo.unitmeter or 1.0)
    up_axis = document.assetInfo.upaxis or collada.asset.UP_AXIS.Z_UP
    if up_axis == collada.asset.UP_AXIS.Y_UP:   # y up to z up: +90 deg about x, (x, y, z) -> (x, -z, y)
        triangles = np.stack([triangles[..., 0], -triangles[..., 2], triangles[..., 1]], axis=-1)
    elif up_axis != collada.asset.UP_AXIS.Z_UP:
        raise ColladaError("{}: up_axis {} is not supported (Z_UP or Y_UP)".format(path, up_axis))
    return triangles
