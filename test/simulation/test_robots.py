"""The robot models (simulation.robots): the shipped URDFs and the chassis spheres."""
import os

import pytest

from dynamic_drive.simulation.drive import TrackDisturbance
from dynamic_drive.simulation.robots import ROBOTS, chassis_spheres, urdf_dir, urdf_text
from dynamic_drive.simulation.sensors import ImuNoise

QUIET = dict(disturbance=TrackDisturbance(0.0, 0.0, 0.0), imu_model="custom", imu_noise=ImuNoise(0, 0, 0, 0, 0, 0, 0))


def test_shipped_urdfs_are_generated_from_the_specs():
    for name, spec in ROBOTS.items():
        with open(os.path.join(urdf_dir(), name + ".urdf")) as handle:
            assert handle.read() == urdf_text(spec), "run python -m dynamic_drive.simulation.robots"
    husky = ROBOTS["husky"]
    assert (husky.chassis_mass, husky.wheel_radius, husky.wheel_separation) == (46.034, 0.1651, 0.5708)
    assert ROBOTS["tracked"].total_mass == pytest.approx(875.0)


@pytest.mark.parametrize("robot", sorted(ROBOTS))
def test_chassis_spheres_fill_the_box_without_gaps(robot):
    spec = ROBOTS[robot]
    spheres = chassis_spheres(spec)
    assert "<box" not in urdf_text(spec).split("</visual>")[-1]
    half = [size / 2.0 for size in spec.chassis_size]
    centre = (spec.chassis_offset_x, 0.0, spec.chassis_offset_z)
    for axis in range(3):
        coords = sorted({s[axis] for s in spheres})
        radius = spheres[0][3]
        # inside the box, reaching its faces, neighbours touching or overlapping
        assert coords[0] - radius == pytest.approx(centre[axis] - half[axis])
        assert coords[-1] + radius == pytest.approx(centre[axis] + half[axis])
        assert all(b - a <= 2.0 * radius + 1e-9 for a, b in zip(coords, coords[1:]))
    assert len(spheres) == len({s[:3] for s in spheres}) and "<box" not in urdf_text(spec).split("</visual>")[-1]
