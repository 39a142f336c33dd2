"""The ODE physics (simulation.ode_physics, ode_api, physics): ODE 0.16's structures, Gazebo's contact parameters
and contact selection, the robot it builds, and what it refuses."""
import ctypes
import math
import re

import numpy as np
import pytest

from dynamic_drive.simulation import ode_api
from dynamic_drive.simulation.engines import make_physics
from dynamic_drive.simulation.ode_physics import contact_surface, heightmap_mesh, kept_contacts
from dynamic_drive.simulation.physics import GROUND, Surface
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.terrain import build_terrain, load_world
from dynamic_drive.simulation.world import SimConfig, Simulation


def test_the_structures_have_ode_0_16s_double_precision_layout():
    # ode/contact.h: int mode and 14 dReal (rho, rho2, rhoN and bounce were added after the ODE python3-pyode's
    # constants are from); dContactGeom: two dVector3, depth, two geoms, two ints; dContact adds fdir1.
    assert ctypes.sizeof(ode_api.SurfaceParameters) == 8 + 14 * 8
    assert ctypes.sizeof(ode_api.ContactGeom) == 2 * 32 + 8 + 2 * 8 + 2 * 4
    assert ctypes.sizeof(ode_api.Contact) == 120 + 96 + 32
    assert ode_api.SurfaceParameters.soft_erp.offset == 8 + 7 * 8


def test_a_contact_takes_the_lower_friction_and_the_springs_in_series_as_gazebo_does():
    dt = 0.001
    wheel = ROBOTS["husky"]
    mu, mu2, erp, cfm = contact_surface(Surface(1.0, 1.0, wheel.wheel_kp, wheel.wheel_kd), GROUND, dt)
    kp = 1.0 / (1.0 / 1e7 + 1.0 / 1e12)   # husky_description's wheel and SDF's ground, in series
    kd = 1.0 + 1.0
    assert (mu, mu2) == (1.0, 1.0)
    assert erp == pytest.approx(dt * kp / (dt * kp + kd), rel=1e-12)
    assert cfm == pytest.approx(1.0 / (dt * kp + kd), rel=1e-12)
    turtlebot = ROBOTS["turtlebot3"]
    assert contact_surface(Surface(turtlebot.friction, 0.2, 5e5, 10.0), GROUND, dt)[:2] == (0.1, 0.2)


def test_a_pair_keeps_its_first_nineteen_contacts_and_the_deepest_of_the_rest():
    depths = [0.001] * 25
    depths[22] = 0.01
    depths[24] = 0.005
    assert kept_contacts(depths) == list(range(19)) + [22]
    assert kept_contacts([0.002, 0.001]) == [0, 1]
    shallow = [0.001] * 19 + [0.003] + [0.002] * 5   # none of the rest deeper than the twentieth: it stays
    assert kept_contacts(shallow) == list(range(20))


def test_a_heightmap_becomes_two_upward_triangles_per_cell():
    terrain = build_terrain({"name": "bump", "size": [2.0, 1.0], "cell": 0.5,
                             "features": [{"type": "plane", "grade_x": 0.3}], "locations": {}})
    vertices, indices = heightmap_mesh(terrain)
    nx, ny = terrain.heights.shape
    assert len(indices) == 2 * (nx - 1) * (ny - 1)
    a, b, c = (vertices[indices[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    assert (normals[:, 2] > 0.0).all()
    assert np.allclose(vertices[:, 2], 0.3 * vertices[:, 0] + terrain.heights[0, 0] - 0.3 * terrain.xs[0])


def test_the_robot_lands_on_the_tables_start_pose_and_reads_the_same_ground_as_bullet():
    terrain = load_world("inspection")
    sim = Simulation(SimConfig(world="inspection", location="location3", physics_engine="ode"), terrain=terrain)
    try:
        (x, y, _), _ = sim.pose()
        assert math.hypot(x - sim.location.x, y - sim.location.y) <= 0.01
        assert abs(sim.yaw() - sim.location.yaw) <= 1e-3
        points = [(sim.location.x, sim.location.y), (7.3, -23.3)]
        assert sim.physics.ground_heights(points, True) == pytest.approx(
            [terrain.height_at(px, py) for px, py in points], abs=1e-4)
    finally:
        sim.close()


def test_ode_refuses_the_window_and_an_unknown_engine_by_name():
    terrain, robot = load_world("empty"), ROBOTS["husky"]
    with pytest.raises(ValueError, match="~gui"):
        make_physics("ode", terrain, robot, 1.0, 0.001, 50, 0.005, gui=True)
    with pytest.raises(ValueError, match=re.escape("~physics_engine = 'gazebo'")):
        make_physics("gazebo", terrain, robot, 1.0, 0.001, 50, 0.005, gui=False)


def test_a_missing_libode_is_an_error_that_says_what_to_install(monkeypatch):
    monkeypatch.setattr(ode_api, "_LIBRARY", None)
    monkeypatch.setattr(ode_api.ctypes.util, "find_library", lambda name: "libode-not-here.so.8")
    with pytest.raises(ode_api.OdeUnavailableError, match="apt-get install libode8"):
        ode_api.library()


@pytest.mark.parametrize("robot, world, location, rate", [("husky", "agriculture", "location2", 2000.0)])
def test_a_robot_its_contacts_cannot_carry_is_refused_not_sunk(robot, world, location, rate):
    # ODE caps how fast a contact pushes back at max_vel (0.01 m/s): at rest that bounds its force by
    # max_vel (dt kp + kd), which the Husky's wheels (kp 1e7) exceed at 2000 Hz. (The tracked robot's belts have
    # SDF's default surface, kp 1e12: they carry its 875 kg at any rate.)
    with pytest.raises(ValueError, match=r"sank .* into the ground at rest"):
        Simulation(SimConfig(world=world, location=location, robot=robot, physics_engine="ode", physics_rate=rate))


def run_on_location4(steps=400):
    sim = Simulation(SimConfig(world="inspection", location="location4", robot="husky", physics_engine="ode"))
    try:
        sim.set_cmd_vel(0.8, 0.05)
        sim.step(steps)
        return sim.pose()
    finally:
        sim.close()


def test_a_simulation_is_the_same_whichever_simulations_ran_before_it_in_the_process():
    # ODE's quick step draws from one process-wide generator: without each world restarting it, a second run
    # of the same simulation in the same process diverges from the first.
    first = run_on_location4()
    second = run_on_location4()
    assert second == first
