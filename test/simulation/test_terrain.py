"""The worlds (simulation.terrain)."""


from dynamic_drive.simulation.drive import TrackDisturbance
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.sensors import ImuNoise
from dynamic_drive.simulation.terrain import available_worlds, load_world

QUIET = dict(disturbance=TrackDisturbance(0.0, 0.0, 0.0), imu_model="custom", imu_noise=ImuNoise(0, 0, 0, 0, 0, 0, 0))


def test_every_world_loads_and_a_heightmap_has_cells_smaller_than_the_wheels():
    for name in available_worlds():
        terrain = load_world(name)
        assert terrain.locations, name
        # A mesh world collides with its triangles (its heightmap is for plots), the flat world is a plane; the
        # heightfields are for the Husky and the tracked robot (the Turtlebot's 33 mm wheels run on the plane).
        if terrain.mesh is None and not terrain.is_flat:
            assert terrain.cell < min(ROBOTS["husky"].wheel_radius, ROBOTS["tracked"].wheel_radius), name
        for loc in terrain.locations.values():
            assert terrain.xs[0] < loc.x < terrain.xs[-1] and terrain.ys[0] < loc.y < terrain.ys[-1]
