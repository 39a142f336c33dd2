"""The pybullet world (simulation.world): terrain, robot, drive and IMU together."""
import math

import pybullet
import pytest

from dynamic_drive.orientation import euler_from_quaternion
from dynamic_drive.simulation.drive import TrackDisturbance
from dynamic_drive.simulation.robots import ROBOTS, chassis_spheres
from dynamic_drive.simulation.sensors import GRAVITY, ImuNoise
from dynamic_drive.simulation.terrain import build_terrain
from dynamic_drive.simulation.world import SimConfig, Simulation

QUIET = dict(disturbance=TrackDisturbance(0.0, 0.0, 0.0), imu_model="custom", imu_noise=ImuNoise(0, 0, 0, 0, 0, 0, 0))


def drive(sim, linear, angular, seconds):
    for _ in range(int(seconds * sim.physics_rate)):
        sim.set_cmd_vel(linear, angular)
        sim.step()


@pytest.fixture
def flat():
    sim = Simulation(SimConfig(world="empty", **QUIET))
    yield sim
    sim.close()


@pytest.mark.parametrize("robot", sorted(ROBOTS))
def test_a_crest_between_the_tracks_high_centres_the_robot(robot):
    # A ridge along the robot's axis, narrower than its track and 0.15 m higher than its belly's clearance: the
    # belly lands on it and the wheels hang. Without the chassis' collision spheres the robot would sit on its
    # wheels, base_link one radius up.
    spec = ROBOTS[robot]
    clearance = spec.wheel_radius + min(z - radius for _, _, z, radius in chassis_spheres(spec))
    ridge = build_terrain({"name": "ridge", "size": [6.0, 6.0], "cell": 0.05,
                           "features": [{"type": "ridge", "angle": 0.0, "sigma": 0.08, "height": clearance + 0.15}],
                           "locations": {"middle": {"x": 0.0, "y": 0.0}}})
    sim = Simulation(SimConfig(world="ridge", robot=robot, **QUIET), terrain=ridge)
    try:
        drive(sim, 0.0, 0.0, 1.0)
        assert sim.position()[2] > spec.wheel_radius + 0.1
    finally:
        sim.close()


def test_driving_off_a_heightfield_is_noticed_but_a_plane_has_no_edge():
    small = build_terrain({"name": "small", "size": [8.0, 8.0], "cell": 0.1,
                           "features": [{"type": "plane", "grade_x": 0.02}],
                           "locations": {"middle": {"x": 0.0, "y": 0.0}}})
    assert small.contains(3.9, -3.9) and not small.contains(4.1, 0.0)
    sim = Simulation(SimConfig(world="small", **QUIET), terrain=small)
    try:
        assert sim.on_terrain()
        assert not sim.on_terrain((4.1, 0.0, 0.0))   # a position the caller has is the one looked at
        drive(sim, 1.0, 0.0, 3.0)
        assert sim.on_terrain() and sim.position()[0] == pytest.approx(3.0, abs=0.2)
        drive(sim, 1.0, 0.0, 1.5)
        assert not sim.on_terrain()
    finally:
        sim.close()
    flat = Simulation(SimConfig(world="empty", **QUIET))
    try:
        x0 = flat.position()[0]
        pybullet.resetBasePositionAndOrientation(flat.physics.robot_id, (flat.terrain.xs[-1] + 5.0, 0.0, 0.3),
                                                 (0, 0, 0, 1),
                                                 physicsClientId=flat.physics.cid)
        assert flat.position()[0] > x0 and flat.on_terrain()
    finally:
        flat.close()


def test_heightfield_surface_is_where_the_map_says_despite_bullet_centring():
    sim = Simulation(SimConfig(world="synthetic_inspection", location="location3", **QUIET))
    try:
        terrain = sim.terrain
        for x, y in ((12.0, -10.46), (-24.0, -10.0), (0.0, -27.5), (-30.0, -8.0), (20.3, -1.7)):   # not under the robot
            hit = pybullet.rayTest([x, y, 50.0], [x, y, -50.0], physicsClientId=sim.physics.cid)[0]
            assert hit[0] == sim.physics.terrain_id
            assert hit[3][2] == pytest.approx(terrain.height_at(x, y), abs=0.02)
    finally:
        sim.close()


def test_headless_heightfield_gets_no_render_mesh_but_still_collides():
    # A visual mesh of the whole map cost 0.4-0.7 s of every headless start; only the GUI draws the terrain.
    sim = Simulation(SimConfig(world="synthetic_agriculture", **QUIET))
    try:
        visuals = pybullet.getVisualShapeData(sim.physics.terrain_id, physicsClientId=sim.physics.cid)
        assert [v[2] for v in visuals] == [pybullet.GEOM_SPHERE]
        x, y = 40.0, 95.0   # far from the start pose: the ray must meet the ground, not the robot
        hit = pybullet.rayTest([x, y, 50.0], [x, y, -50.0], physicsClientId=sim.physics.cid)[0]
        assert hit[0] == sim.physics.terrain_id and hit[3][2] == pytest.approx(sim.terrain.height_at(x, y), abs=0.02)
    finally:
        sim.close()


def test_start_pose_sits_on_the_ground():
    for world, location in (("empty", "location1"), ("inspection", "location3"), ("inspection", "location4"),
                            ("agriculture", "location2"), ("synthetic_inspection", "location4")):
        sim = Simulation(SimConfig(world=world, location=location, **QUIET))
        try:
            x, y, z = sim.position()
            loc = sim.location
            assert (x, y) == pytest.approx((loc.x, loc.y), abs=0.05)
            # base_link is at the axle height: one wheel radius above the ground, give or take the slope.
            assert z - sim.terrain.height_at(x, y) == pytest.approx(ROBOTS["husky"].wheel_radius, abs=0.05)
            assert sim.yaw() == pytest.approx(loc.yaw, abs=0.01)
        finally:
            sim.close()


def test_one_metre_per_second_on_flat_ground(flat):
    drive(flat, 1.0, 0.0, 2.0)             # accelerate (3 m/s^2 limit)
    x0 = flat.position()[0]
    drive(flat, 1.0, 0.0, 5.0)
    assert (flat.position()[0] - x0) / 5.0 == pytest.approx(1.0, abs=0.03)
    assert abs(flat.position()[1]) < 0.05


def test_speed_limit_and_cmd_vel_timeout(flat):
    drive(flat, 3.0, 0.0, 3.0)
    assert math.hypot(*flat.velocity()[0][:2]) == pytest.approx(1.0, abs=0.03)   # Husky default limit
    flat.set_cmd_vel(1.0, 0.0)
    flat.step(int(1.5 * flat.physics_rate))               # no new command: stops after the 0.25 s timeout
    assert math.hypot(*flat.velocity()[0][:2]) < 0.02


@pytest.mark.parametrize("robot", ["husky", "tracked"])
@pytest.mark.parametrize("linear, angular", [(0.0, 0.5), (0.5, 0.1), (0.5, -0.02)])
def test_skid_steering_turns_in_the_commanded_direction(robot, linear, angular):
    sim = Simulation(SimConfig(world="empty", robot=robot, **QUIET))
    try:
        drive(sim, linear, angular, 2.0)
        yaw0 = sim.yaw()
        drive(sim, linear, angular, 3.0)
        achieved = math.atan2(math.sin(sim.yaw() - yaw0), math.cos(sim.yaw() - yaw0)) / 3.0
        # Between a skid that halves the turn and no sideways slip at all, where the wheels' speed difference
        # (wheel_separation_multiplier times a plain diff drive's) turns the robot by the multiplier (measured
        # ratios: docs/physics.md).
        assert 0.5 <= achieved / angular <= 1.05 * ROBOTS[robot].wheel_separation_multiplier
    finally:
        sim.close()


def test_imu_at_rest_reads_gravity_and_level(flat):
    flat.step(48)
    flat.imu()
    flat.step(5)
    reading = flat.imu()
    assert reading.linear_acceleration == pytest.approx((0.0, 0.0, GRAVITY), abs=0.02)
    assert reading.angular_velocity == pytest.approx((0.0, 0.0, 0.0), abs=1e-3)
    roll, pitch, yaw = euler_from_quaternion(*reading.orientation)
    assert (roll, pitch, yaw) == pytest.approx((0.0, 0.0, 0.0), abs=1e-3)


def test_imu_rate_matches_the_turn(flat):
    drive(flat, 0.0, 0.5, 3.0)
    flat.imu()
    yaw0 = flat.yaw()
    period = int(flat.physics_rate / 20)   # one 20 Hz period
    flat.step(period)
    reading = flat.imu()
    expected = math.atan2(math.sin(flat.yaw() - yaw0), math.cos(flat.yaw() - yaw0)) / (period / flat.physics_rate)
    assert reading.angular_velocity[2] == pytest.approx(expected, abs=1e-3)


def test_imu_on_a_slope_reads_the_tilt():
    sim = Simulation(SimConfig(world="inspection", location="location4", **QUIET))
    try:
        sim.step(24)
        sim.imu()
        sim.step(12)
        reading = sim.imu()
        roll, pitch, _ = euler_from_quaternion(*reading.orientation)
        # Gravity in the IMU frame agrees with the orientation: a = R^T (0, 0, g).
        assert reading.linear_acceleration[0] == pytest.approx(-GRAVITY * math.sin(pitch), abs=0.05)
        assert reading.linear_acceleration[1] == pytest.approx(GRAVITY * math.sin(roll) * math.cos(pitch), abs=0.05)
    finally:
        sim.close()


def run_trajectory(seed):
    sim = Simulation(SimConfig(world="inspection", location="location4", seed=seed))
    try:
        samples = []
        for k in range(240 * 4):
            sim.set_cmd_vel(0.8, 0.05 * math.sin(k / 100.0))
            sim.step()
            if k % 60 == 0:
                samples.append(sim.position() + tuple(sim.imu().orientation))
        return samples
    finally:
        sim.close()


def test_same_seed_same_run_different_seed_different_noise():
    first, again, other = run_trajectory(3), run_trajectory(3), run_trajectory(4)
    assert first == again
    assert first != other


@pytest.mark.parametrize("start, fragment", [((500.0, 500.0, 0.0), "off the terrain"),
                                             ((-1.5, 20.6, 0.0), "inside or on an obstacle")])   # the barn
def test_a_start_pose_off_the_terrain_or_in_an_obstacle_is_refused_by_name(start, fragment):
    with pytest.raises(ValueError, match="start pose .* in world 'agriculture': " + fragment):
        Simulation(SimConfig(world="agriculture", start=start, **QUIET))


@pytest.mark.parametrize("robot", ["husky", "tracked"])
@pytest.mark.parametrize("world, location", [("inspection", "location3"), ("inspection", "location4"),
                                             ("agriculture", "location2")])
def test_the_skid_steer_robots_start_at_every_location_of_the_thesis_worlds(robot, world, location):
    # Each robot comes to rest on its wheels at the location's own pose (the settled start is the table's).
    sim = Simulation(SimConfig(world=world, location=location, robot=robot, **QUIET))
    try:
        (x, y, z), _ = sim.pose()
        loc, spec = sim.location, ROBOTS[robot]
        # The thesis's Husky within 1 cm and 1e-3 rad; the tracked robot's two rigid 1.7 m belts land less
        # repeatably on location 4's rough slope: within 10 cm and 0.05 rad.
        distance, turn = (0.01, 1e-3) if robot == "husky" else (0.1, 0.05)
        assert math.hypot(x - loc.x, y - loc.y) <= distance and abs(sim.yaw() - loc.yaw) <= turn
        if robot == "husky":   # the tracked robot's 1.9 m footprint spans dips under its middle
            assert z - sim.terrain.height_at(x, y) == pytest.approx(spec.wheel_radius, abs=0.06)
        wheels = {contact[3] for contact in pybullet.getContactPoints(sim.physics.robot_id, sim.physics.terrain_id,
                                                                      physicsClientId=sim.physics.cid)} - {-1}
        # On its wheels or tracks (link -1 is the chassis): the Husky on three or four wheels, the tracked robot
        # on both its belts.
        assert len(wheels) >= (3 if robot == "husky" else 2)
    finally:
        sim.close()


def test_the_base_velocity_is_base_links_origins_not_its_centre_of_masss(flat):
    # Turning, the Husky's centre of mass (8.5 cm right of base_link) swings about base_link's origin: the
    # ground truth's twist is the origin's, as Gazebo's p3d gives a link's, so it is the pose's rate of change.
    drive(flat, 0.3, 1.0, 2.0)
    worst = 0.0
    for _ in range(50):
        before = flat.position()
        flat.set_cmd_vel(0.3, 1.0)
        flat.step()
        moved = [(b - a) * flat.physics_rate for a, b in zip(before, flat.position())]
        worst = max(worst, max(abs(m - v) for m, v in zip(moved, flat.velocity()[0])))
    assert abs(flat.velocity()[1][2]) > 0.05   # it is turning
    assert worst < 2e-3
