"""The Bullet engine (simulation.bullet_physics) keeps the descriptions' mass properties: each robot's centre of
mass where its description puts it, and base_link's pose, not the inertia's principal axes, as the base's."""
import math

import pytest

from dynamic_drive.campaign.calibration import quiet_config
from dynamic_drive.orientation import euler_from_quaternion
from dynamic_drive.simulation.robots import ROBOTS, chassis_com
from dynamic_drive.simulation.world import Simulation


@pytest.mark.parametrize("robot", sorted(ROBOTS))
def test_the_centre_of_mass_is_the_descriptions_and_the_base_stands_level(robot):
    sim = Simulation(quiet_config(world="empty", robot=robot))
    try:
        # pybullet's URDF_MERGE_FIXED_LINKS would put it at base_link's origin (the Husky's is 8.5 cm right of it)
        assert sim.physics.com_in_base == pytest.approx(chassis_com(ROBOTS[robot]), abs=1e-6)
        # pybullet turns the base's frame onto the principal axes of its inertia (the Husky's off-diagonal ixz):
        # at rest on level ground base_link itself is level, and so is the IMU on it.
        roll, pitch, _ = euler_from_quaternion(*sim.orientation())
        assert abs(roll) < 2e-3 and abs(pitch) < 2e-3, (roll, pitch)
        sim.step(int(0.5 * sim.physics_rate))
        reading = sim.imu()
        assert math.hypot(*reading.linear_acceleration[:2]) < 0.05
    finally:
        sim.close()
