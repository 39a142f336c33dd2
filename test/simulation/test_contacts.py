"""The wheels' contacts (simulation.world): Coulomb friction that holds below mu x N and slides above it, as
Gazebo's ODE contacts do, and a skid-steer that still turns."""
import math

import pytest

from dynamic_drive.campaign.calibration import (
    RIDE_SPEEDS,
    cross_slope_drift,
    cross_slope_slide,
    drift_at_rest,
    flat_turn_rate,
    quiet_config,
    ride_roughness,
)
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.terrain import build_terrain
from dynamic_drive.simulation.world import Simulation


@pytest.mark.parametrize("engine, world, location", [
    ("bullet", "agriculture", "location2"), ("bullet", "inspection", "location3"),
    ("bullet", "inspection", "location4"),
    # ODE at the inspection world's SOR 0.5 and 50 iterations lets the Husky creep there (docs/physics.md)
    ("ode", "agriculture", "location2"), ("ode", "empty", "")])
def test_the_husky_at_rest_on_the_thesiss_start_poses_holds(engine, world, location):
    # The slip-proportional tyre force this replaced let it creep 4.4 cm (location 2) and 7.7 cm (location 4)
    # in 10 s; Coulomb friction below mu x N holds it, and the start is the table's pose.
    sim = Simulation(quiet_config(world=world, location=location, physics_engine=engine))
    try:
        (x, y, _), _ = sim.pose()
        loc = sim.location
        assert math.hypot(x - loc.x, y - loc.y) <= 0.01 and abs(sim.yaw() - loc.yaw) <= 1e-3
        moved, turned = drift_at_rest(sim, 10.0)
        assert moved <= 1e-3 and turned <= 1e-4
    finally:
        sim.close()


def slope(grade, size=12.0, start_x=0.0):
    return build_terrain({"name": "slope", "size": [size, size], "cell": 0.1,
                          "features": [{"type": "plane", "grade_x": grade}],
                          "locations": {"middle": {"x": start_x, "y": 0.0}}})


@pytest.mark.parametrize("engine", ("bullet", "ode"))
@pytest.mark.parametrize("robot, holds, slides", [("husky", 0.85, 1.15), ("turtlebot3", 0.07, 0.15),
                                                  ("tracked", 0.85, 1.15)])
def test_a_slope_steeper_than_the_friction_allows_slides_and_one_below_holds(robot, holds, slides, engine):
    # Facing up a plane with the brakes on: Coulomb friction holds while the grade (tan of the slope) is below
    # mu (Husky 1.0, Turtlebot 0.1; the tracks' 1.48 against the ground's 1.0: the lower, 1.0), and the robot
    # slides down once it is above (the tracked robot before it tips, at 61 degrees).
    for grade, slid in ((holds, False), (slides, True)):
        sim = Simulation(quiet_config(world="slope", robot=robot, physics_engine=engine), terrain=slope(grade))
        try:
            moved, _ = drift_at_rest(sim, 2.0)
            assert (moved > 0.05) == slid, "{} on a {:.0%} grade moved {:.4f} m".format(robot, grade, moved)
        finally:
            sim.close()


def test_the_skid_steer_turns_for_the_thesiss_commands():
    husky = ROBOTS["husky"]
    # The thesis's turn, gain 0.2 x speed, at its Husky speeds (1.5692 m/s is driven at the Husky's 1.0 m/s
    # limit): the robot turns that way, at its slowest speed within 20 % of the command. What it achieves against
    # wheel_separation_multiplier 1.875's intent (about the commanded rate) is reported in docs/physics.md.
    for speed in (0.8053, 1.0718, 1.5692):
        for sign in (1.0, -1.0):
            command = sign * 0.2 * speed
            assert flat_turn_rate("husky", speed, command) / command > 0.5, (speed, command)
    command = 0.2 * 0.8053
    assert flat_turn_rate("husky", 0.8053, command) / command == pytest.approx(1.0, abs=0.2)
    assert husky.wheel_separation_multiplier == 1.875


@pytest.mark.parametrize("mesh_cell", (0.0, 1.0))
@pytest.mark.parametrize("engine", ("bullet", "ode"))
def test_driven_straight_across_a_slope_coulomb_holds_the_husky_in_bullet_and_odes_turning_pyramid_does_not(
        engine, mesh_cell):
    # Location 4's 22 % cross slope without its relief, as a heightfield and as a triangle mesh. Rolling straight,
    # no wheel slides along its axle, so Coulomb friction (mu 1 against a 0.22 sideways share of the load) holds
    # the Husky on its line in Bullet; ODE's second friction direction, normal x fdir1 unnormalised, loses its
    # length twice a wheel revolution and gravity takes the robot downhill, here its right, by centimetres
    # (docs/physics.md).
    along, left, _ = cross_slope_drift(engine, seconds=8.0, mesh_cell=mesh_cell)
    assert along > 7.5, along
    if engine == "bullet":
        assert abs(left) < 0.005, left
    else:
        assert left < -0.02, left


def test_on_a_cross_slope_the_husky_holds_in_bullet_at_every_speed_and_slides_in_bursts_in_ode():
    # The premise of line mode's roll feed-forward, one heading at any speed: the heading that cancels the
    # Husky's sideways slide (slide / speed) does not grow when it slows in Bullet, where there is no slide to
    # cancel; in ODE it does, because Gazebo's second friction direction leaves a rolling wheel without sideways
    # grip twice a revolution and a slower wheel slides longer each time (docs/physics.md).
    crab = {engine: [-cross_slope_slide(engine, speed) / speed for speed in (0.2, 1.0)] for engine in ("bullet", "ode")}
    assert max(abs(value) for value in crab["bullet"]) < 0.001, crab
    assert crab["ode"][0] > 2.0 * crab["ode"][1] > 0.0, crab


# The bound a real Husky's ride stays under outdoors (issue 41: a 2015 recording at 0.3-1.0 m/s read 0.62 / 0.31 /
# 0.68 m/s^2), and base_link's climb rate on a plane: on round wheels a flat plane gives the IMU's noise alone.
RIDE_ACCELERATION_SD = 1.0   # m/s^2, each axis
RIDE_CLIMB_SD = 0.01         # m/s


@pytest.mark.parametrize("speed", RIDE_SPEEDS)
@pytest.mark.parametrize("robot, engine", [("husky", "bullet"), ("husky", "ode"), ("tracked", "bullet"),
                                           ("tracked", "ode")])
def test_on_a_flat_plane_the_robot_rolls_without_bouncing(robot, engine, speed):
    # Bullet's URDF importer makes a cylinder a 32-sided prism unless asked for its implicit cylinder: rolling
    # on it, the Husky bounced on the prism's edges at 1.2-6 m/s^2 (z) while ODE's round cylinder read the
    # IMU's noise (docs/physics.md, "Contact model").
    accelerations, climb = ride_roughness(robot, speed, physics_engine=engine)
    assert max(accelerations) <= RIDE_ACCELERATION_SD and climb <= RIDE_CLIMB_SD, (accelerations, climb)


@pytest.mark.parametrize("engine", ("bullet", "ode"))
def test_the_tracked_robot_climbs_30_degrees_straight_up_with_little_slip(engine):
    # A slope mower's climb (the LV400 Pro is rated to 56 degrees): up a 30 degree plane at 0.5 m/s the belts
    # hold the ground (mu 1 against a 0.58 share of the weight along it), so the robot goes as far as its
    # tracks turn, within 10 % (longitudinal slip = 1 - distance / track travel).
    climb = slope(math.tan(math.radians(30.0)), size=16.0, start_x=-3.0)
    sim = Simulation(quiet_config(world="slope", robot="tracked", physics_engine=engine), terrain=climb)
    try:
        drive_for = int(round(2.0 * sim.physics_rate))
        for _ in range(drive_for):
            sim.set_cmd_vel(0.5, 0.0)
            sim.step()
        start, travel = sim.position(), 0.0
        for _ in range(3 * drive_for):
            sim.set_cmd_vel(0.5, 0.0)
            sim.step()
            travel += sum(sim.wheel_speeds()) / 2.0 * sim.robot.wheel_radius * sim.dt
        distance = math.dist(start, sim.position())
        assert travel > 2.9 and 1.0 - distance / travel <= 0.10, (distance, travel)
        assert sim.position()[2] - start[2] > 1.4   # it climbed: 3 m along a 30 degree plane is 1.5 m up
    finally:
        sim.close()


@pytest.mark.parametrize("engine, low, high", [
    # Bullet aligns each contact's first friction direction with its slip: a belt sliding sideways in the turn
    # loses some of its grip along the track, and the robot turns at about its command.
    ("bullet", 0.9, 1.3),
    # ODE's pyramid keeps the belt's direction first: its grip along the track is whole while it slides
    # sideways, so the belts turn the robot as their speeds say, wheel_separation_multiplier (1.5) times the
    # command.
    ("ode", 1.45, 1.55)])
def test_the_tracked_robot_turns_on_flat_ground_at_a_stated_share_of_its_command(engine, low, high):
    for linear, angular in ((0.0, 0.5), (0.5, 0.1), (1.0, -0.3)):
        ratio = flat_turn_rate("tracked", linear, angular, physics_engine=engine) / angular
        assert low <= ratio <= high, (linear, angular, ratio)
