"""Reading COLLADA (simulation.collada), and Clearpath's worlds as loaded against their source meshes."""
import os

import numpy as np
import pybullet
import pytest

from dynamic_drive.simulation.collada import ColladaError, read_triangles
from dynamic_drive.simulation.heightmap import heights_under, rasterize
from dynamic_drive.simulation.terrain import WorldFileError, load_world
from dynamic_drive.simulation.world import SimConfig, Simulation

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# Clearpath's worlds at the commit the thesis ran (shared/ beside the clone; users do not have it).
SOURCE = os.environ.get("DYNAMIC_DRIVE_CPR_SOURCE",
                        os.path.join(ROOT, "..", "shared", "reference", "cpr_gazebo_417815e"))
SOURCES = {"inspection": ["cpr_inspection_gazebo/meshes/inspection_world.dae",
                          "cpr_inspection_gazebo/models/water_table/meshes/inspection_world.dae"],
           "agriculture": ["cpr_agriculture_gazebo/meshes/agriculture_world.dae"]}

SQUARE = """<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimetre" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 100 0 0 100 100 50 0 100 50</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/><vcount>4</vcount><p>0 1 2 3</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node name="outer"><translate>1000 0 0</translate>
      <node name="inner"><rotate>0 0 1 90</rotate><instance_geometry url="#g"/></node></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"""


def test_polygons_nodes_and_units_are_read_as_gazebo_places_them(tmp_path):
    path = tmp_path / "square.dae"
    path.write_text(SQUARE)
    triangles = read_triangles(str(path))
    assert triangles.shape == (2, 3, 3)   # one quad, fanned
    # 1 m square rising 0.5 m along its y, turned 90 deg about z, then moved 10 m along x (units: cm)
    # pycollada keeps the file's numbers as float32: a micrometre is what that leaves of these.
    assert heights_under(triangles, np.array([[9.5, 0.5]]))[0] == pytest.approx(0.25 + 0.0 * 0.5, abs=1e-6)
    assert heights_under(triangles, np.array([[9.1, 0.5]]))[0] == pytest.approx(0.45, abs=1e-6)
    assert np.isnan(heights_under(triangles, np.array([[0.5, 0.5]]))[0])
    heights = rasterize(triangles, 0.25)[2]
    assert heights.shape == (5, 5) and np.nanmax(heights) == pytest.approx(0.5)


@pytest.mark.parametrize("text", ["not xml", "<?xml version='1.0'?><robot/>"])
def test_a_file_that_is_not_collada_is_named(tmp_path, text):
    path = tmp_path / "bad.dae"
    path.write_text(text)
    with pytest.raises(ColladaError, match=r"bad\.dae"):
        read_triangles(str(path))


@pytest.mark.parametrize("content", [None, b"PK\x03\x04 truncated"])
def test_a_missing_or_corrupt_world_mesh_is_named(tmp_path, content):
    (tmp_path / "w.yaml").write_text("name: w\nmesh: w.npz\nlocations: {}\n")
    if content is not None:
        (tmp_path / "w.npz").write_bytes(content)
    with pytest.raises(WorldFileError, match=r"w\.npz"):
        load_world(str(tmp_path / "w.yaml"))


@pytest.mark.skipif(not os.path.isdir(SOURCE), reason="Clearpath's source meshes are not beside the clone")
@pytest.mark.parametrize("world", sorted(SOURCES))
def test_the_loaded_world_is_the_source_meshes_along_every_path(world):
    """Ray casts down onto the world pybullet loaded agree with the source COLLADA within 1 cm, every 0.25 m
    along every location's run (and across it, a metre either side)."""
    source = np.concatenate([read_triangles(os.path.join(SOURCE, relative)) for relative in SOURCES[world]])
    terrain = load_world(world)
    sim = Simulation(SimConfig(world=world, location=next(iter(terrain.locations))))
    try:
        pybullet.removeBody(sim.physics.robot_id, physicsClientId=sim.physics.cid)   # rays must meet the ground only
        for location in terrain.locations.values():
            heading = location.yaw if location.sign > 0 else location.yaw + np.pi
            s = np.arange(0.0, location.distance + 0.01, 0.25)
            points = np.concatenate([np.c_[location.x + s * np.cos(heading) - side * np.sin(heading),
                                           location.y + s * np.sin(heading) + side * np.cos(heading)]
                                     for side in (-1.0, 0.0, 1.0)])
            hits = pybullet.rayTestBatch([(x, y, 100.0) for x, y in points], [(x, y, -100.0) for x, y in points],
                                         physicsClientId=sim.physics.cid)
            loaded = np.array([hit[3][2] if hit[0] == sim.physics.terrain_id else np.nan for hit in hits])
            expected = heights_under(source, points)
            assert np.isfinite(expected).all() and np.isfinite(loaded).all(), location.name
            worst = float(np.abs(loaded - expected).max())
            assert worst < 0.01, "{} {}: {:.4f} m".format(world, location.name, worst)
    finally:
        sim.close()
