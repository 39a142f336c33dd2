"""Triangles of a COLLADA (.dae) file in its world frame, as Gazebo loads a collision mesh. ROS-free (numpy).

Reads what Blender's COLLADA exporter writes, which is what Clearpath's worlds are: ``<library_geometries>``
with ``<triangles>``, ``<polylist>`` or ``<polygons>`` (fans for polygons of more than three vertices), placed
by the ``<node>`` tree of the ``<visual_scene>`` (``<matrix>``, ``<translate>``, ``<rotate>``, ``<scale>``,
nested nodes), scaled by ``<unit meter=...>`` and turned to z up from ``<up_axis>``. Anything else in a
file (materials, textures, cameras, lights) is ignored. A file that is not COLLADA, or a geometry it cannot
read, raises :class:`ColladaError` naming the file.
"""
import math
import xml.etree.ElementTree as ElementTree
from typing import Dict, List, Optional, Tuple

import numpy as np

_NS = "{http://www.collada.org/2005/11/COLLADASchema}"


class ColladaError(ValueError):
    """A COLLADA file that cannot be read; the message names the file and what is wrong."""


def _floats(text: Optional[str]) -> np.ndarray:
    return np.array((text or "").split(), dtype=float)


def _ints(element: Optional[ElementTree.Element]) -> np.ndarray:
    return np.array(((element.text if element is not None else None) or "").split(), dtype=int)


def _node_transform(node: ElementTree.Element) -> np.ndarray:
    """The 4x4 transform of a ``<node>``: its transform elements composed in document order."""
    result = np.eye(4)
    for child in node:
        tag = child.tag[len(_NS):]
        values = _floats(child.text)
        step = np.eye(4)
        if tag == "matrix":
            step = values.reshape(4, 4)
        elif tag == "translate":
            step[:3, 3] = values
        elif tag == "scale":
            step = np.diag([values[0], values[1], values[2], 1.0])
        elif tag == "rotate":
            axis, angle = values[:3], math.radians(values[3])
            axis = axis / (np.linalg.norm(axis) or 1.0)
            x, y, z = axis
            c, s, t = math.cos(angle), math.sin(angle), 1.0 - math.cos(angle)
            step[:3, :3] = [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
                            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
                            [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]
        else:
            continue
        result = result @ step
    return result


def _geometry_triangles(path: str, geometry: ElementTree.Element) -> np.ndarray:
    """(n, 3, 3) triangles of one ``<geometry>`` in its own frame."""
    mesh = geometry.find(_NS + "mesh")
    if mesh is None:
        return np.zeros((0, 3, 3))
    sources = {}
    for source in mesh.findall(_NS + "source"):
        array = source.find(_NS + "float_array")
        accessor = source.find(_NS + "technique_common/" + _NS + "accessor")
        stride = int(accessor.get("stride", "3")) if accessor is not None else 3
        if array is not None:
            sources["#" + source.get("id", "")] = _floats(array.text).reshape(-1, stride)
    vertices = mesh.find(_NS + "vertices")
    if vertices is None:
        raise ColladaError("{}: geometry {} has no <vertices>".format(path, geometry.get("id")))
    positions_url = next((i.get("source") for i in vertices.findall(_NS + "input") if i.get("semantic") == "POSITION"),
                         None)
    if positions_url not in sources:
        raise ColladaError("{}: geometry {}: no POSITION source".format(path, geometry.get("id")))
    positions = sources[positions_url][:, :3]
    found: List[np.ndarray] = []
    for primitive in mesh:
        kind = primitive.tag[len(_NS):]
        if kind not in ("triangles", "polylist", "polygons"):
            continue
        inputs = primitive.findall(_NS + "input")
        offset = next((int(i.get("offset", "0")) for i in inputs if i.get("semantic") == "VERTEX"), None)
        if offset is None:
            raise ColladaError("{}: geometry {}: a {} without VERTEX input".format(path, geometry.get("id"), kind))
        width = 1 + max(int(i.get("offset", "0")) for i in inputs)
        if kind == "polygons":
            polygons = [_ints(p).reshape(-1, width)[:, offset] for p in primitive.findall(_NS + "p")]
        else:
            indices = _ints(primitive.find(_NS + "p")).reshape(-1, width)[:, offset]
            if kind == "triangles":
                found.append(positions[indices.reshape(-1, 3)])
                continue
            counts = _ints(primitive.find(_NS + "vcount"))
            starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
            polygons = [indices[start:start + count] for start, count in zip(starts, counts)]
        fans = [(polygon[0], polygon[k], polygon[k + 1]) for polygon in polygons for k in range(1, len(polygon) - 1)]
        if fans:
            found.append(positions[np.array(fans)])
    return np.concatenate(found) if found else np.zeros((0, 3, 3))


def read_triangles(path: str) -> np.ndarray:
    """Every triangle of the scene in ``path``, (n, 3, 3) vertex coordinates in m, z up, world frame."""
    try:
        root = ElementTree.parse(path).getroot()
    except (OSError, ElementTree.ParseError) as error:
        raise ColladaError("{}: not a readable COLLADA file ({})".format(path, error)) from None
    if root.tag != _NS + "COLLADA":
        raise ColladaError("{}: not a COLLADA 1.4 file (root element {})".format(path, root.tag))
    unit = root.find(_NS + "asset/" + _NS + "unit")
    scale = float(unit.get("meter", "1")) if unit is not None else 1.0
    up_axis = root.findtext(_NS + "asset/" + _NS + "up_axis", "Z_UP").strip()
    geometries: Dict[str, np.ndarray] = {"#" + g.get("id", ""): _geometry_triangles(path, g)
                                         for g in root.iter(_NS + "geometry")}
    placed: List[np.ndarray] = []

    def visit(node: ElementTree.Element, parent: np.ndarray) -> None:
        transform = parent @ _node_transform(node)
        for instance in node.findall(_NS + "instance_geometry"):
            triangles = geometries.get(instance.get("url", ""))
            if triangles is None:
                raise ColladaError("{}: node {} uses unknown geometry {}".format(path, node.get("name"),
                                                                              instance.get("url")))
            flat = triangles.reshape(-1, 3)
            moved = flat @ transform[:3, :3].T + transform[:3, 3]
            placed.append(moved.reshape(-1, 3, 3))
        for child in node.findall(_NS + "node"):
            visit(child, transform)

    scenes = list(root.iter(_NS + "visual_scene"))
    if not scenes:
        raise ColladaError("{}: no <visual_scene>".format(path))
    for top in scenes[0].findall(_NS + "node"):
        visit(top, np.eye(4))
    if not placed:
        raise ColladaError("{}: no geometry in its scene".format(path))
    triangles = np.concatenate(placed) * scale
    if up_axis == "Y_UP":      # y up to z up: a rotation of +90 deg about x, (x, y, z) -> (x, -z, y)
        triangles = np.stack([triangles[..., 0], -triangles[..., 2], triangles[..., 1]], axis=-1)
    elif up_axis != "Z_UP":
        raise ColladaError("{}: up_axis {} is not supported (Z_UP or Y_UP)".format(path, up_axis))
    return triangles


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
