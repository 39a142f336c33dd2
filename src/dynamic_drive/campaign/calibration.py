"""Calibration and checks of the simulator against what it stands for, without ROS: the skid-steer's achieved
yaw rate on flat ground, the Turtlebot's Teleop drift and the one fitted value (its track bias, fitted to
Table 6's Teleop cells only), and the Teleop cells of locations 2-4 at the worlds' physics rate and at twice
it (docs/worlds.md, docs/results/contacts)."""
import argparse
import dataclasses
import math
from typing import Any, List, Optional, Tuple

import numpy as np
from angles import shortest_angular_distance

from dynamic_drive.campaign.grid import CAMPAIGN_RATES
from dynamic_drive.campaign.montecarlo import estimate
from dynamic_drive.campaign.thesis import (
    CODE,
    SPEEDS_SLOPES,
    TELEOP_COLUMN,
    THESIS_LOCATIONS,
    THESIS_START,
    thesis_along,
)
from dynamic_drive.campaign.validation import reading_at
from dynamic_drive.geometry import along_line, lateral_offset, quat_conjugate, rotate
from dynamic_drive.simulation.drive import TrackDisturbance
from dynamic_drive.simulation.engines import ENGINES
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.sensors import SILENT_IMU
from dynamic_drive.simulation.terrain import Mesh, Terrain, build_terrain, grid_mesh, load_world
from dynamic_drive.simulation.world import SimConfig, Simulation


def quiet_config(**fields: Any) -> SimConfig:
    """A SimConfig of ``fields`` without disturbances or IMU noise: what the contacts alone do."""
    return SimConfig(disturbance=TrackDisturbance(0.0, 0.0, 0.0), imu_model="custom", imu_noise=SILENT_IMU,
                     **fields)


def flat_turn_rate(robot: str, linear: float, angular: float, seconds: float = 6.0,
                   physics_engine: str = "bullet") -> float:
    """Achieved mean yaw rate (rad/s) on flat ground for a command, measured over the last half of the run."""
    config = quiet_config(world="empty", robot=robot, physics_engine=physics_engine)
    sim = Simulation(config)
    try:
        rate = sim.physics_rate
        half = int(seconds * rate / 2)
        total = 0.0
        for k in range(2 * half):
            sim.set_cmd_vel(linear, angular)
            before = sim.yaw()
            sim.step()
            if k >= half:
                total += shortest_angular_distance(before, sim.yaw())
        return total / (half / rate)
    finally:
        sim.close()


# Straight runs on the empty world at which the ride is measured (m/s; a robot's own limit caps them).
RIDE_SPEEDS = (0.3, 0.6, 1.0)


def ride_roughness(robot: str, speed: float, physics_engine: str = "bullet", seconds: float = 10.0,
                   settle: float = 2.0, imu_rate: float = 50.0) -> Tuple[Tuple[float, float, float], float]:
    """How hard ``robot`` shakes on a flat plane driven straight at ``speed`` m/s: the standard deviations of its
    IMU's linear acceleration (x, y, z in imu_link, m/s^2, the description's IMU noise included) and of base_link's
    vertical velocity (m/s, world frame), sampled at ``imu_rate`` Hz from ``settle`` s to ``seconds`` s of sim
    time. A robot rolling on round wheels reads its IMU's noise alone; a wheel that is a polygon, or a contact
    that bounces, reads more."""
    sim = Simulation(SimConfig(world="empty", robot=robot, physics_engine=physics_engine))
    try:
        steps = max(1, int(round(sim.physics_rate / imu_rate)))
        accelerations, climbs = [], []
        while sim.time < seconds:
            sim.set_cmd_vel(speed, 0.0)
            sim.step(steps)
            reading = sim.imu()
            if sim.time >= settle:
                accelerations.append(reading.linear_acceleration)
                climbs.append(sim.velocity()[0][2])
        sd = np.std(np.array(accelerations), axis=0)
        return (float(sd[0]), float(sd[1]), float(sd[2])), float(np.std(climbs))
    finally:
        sim.close()


def teleop_drift(speed: float, seed: int, distance: float = 50.0, robot: str = "turtlebot3",
                 yaw_rate_bias: float = 0.0) -> float:
    """Sideways drift (m) of a constant ``speed`` command (m/s, no controller) once the robot is ``distance``
    (m) along x on the empty world, with the default disturbances plus ``yaw_rate_bias`` (rad/s): the thesis's
    Teleop runs of Table 6."""
    config = SimConfig(world="empty", robot=robot, seed=seed, disturbance=TrackDisturbance(yaw_rate_bias=yaw_rate_bias))
    sim = Simulation(config)
    try:
        while sim.position()[0] < distance:
            sim.set_cmd_vel(speed, 0.0)
            sim.step(int(round(0.1 * sim.physics_rate)))   # 0.1 s, well inside the drive's cmd_vel timeout
        return sim.position()[1]
    finally:
        sim.close()


# The thesis's Teleop drift on location 1 (Table 6: y final after about 50 m, the Turtlebot), m, by speed m/s:
# the only cells the Turtlebot's track bias is fitted to. A Teleop run on the Turtlebot has no noise (Gazebo's
# has none, and its IMU none): one seed is every seed.
TABLE6_TELEOP = {0.11: 10.07538, 0.15: 7.013503, 0.25: 3.650052}


def fit_track_bias(robot: str = "turtlebot3", probe: float = 1e-3) -> float:
    """The extra track bias (rad/s) that puts ``robot``'s Teleop drift closest to Table 6 in least squares:
    drift is linear in the bias over this range, so two runs per cell (none and ``probe``) give it."""
    slopes, offsets, targets = [], [], []
    for speed, thesis in TABLE6_TELEOP.items():
        plain = teleop_drift(speed, 0, robot=robot)
        biased = teleop_drift(speed, 0, robot=robot, yaw_rate_bias=probe)
        slopes.append((biased - plain) / probe)
        offsets.append(plain)
        targets.append(thesis)
    return sum(k * (t - d) for k, t, d in zip(slopes, targets, offsets)) / sum(k * k for k in slopes)


def shifted_start(start: Tuple[float, float, float], left: float, turn: float) -> Tuple[float, float, float]:
    """``start`` (x m, y m, yaw rad) moved ``left`` m to the left of its line and turned ``turn`` rad."""
    x, y, yaw = start
    return x - left * math.sin(yaw), y + left * math.cos(yaw), yaw + turn


def campaign_command_steps(sim: Simulation) -> int:
    """Physics steps from one command to the next at the campaign's control rate (campaign.grid.CAMPAIGN_RATES)."""
    return int(round(sim.physics_rate / CAMPAIGN_RATES["control_rate"]))


def teleop_lateral(location: str, speed: float, physics_rate: float = 0.0, solver_iterations: int = 0,
                   physics_engine: str = "bullet", start_shift: Tuple[float, float] = (0.0, 0.0)) -> float:
    """A Teleop run of a thesis cell without ROS: the location's robot from the thesis's Teleop start pose
    at a constant ``speed`` (m/s), read where it is as far along the thesis's start line as the thesis's final;
    its lateral deviation from that line, m (NaN if it left the map first). ``physics_rate`` 0: the world's own;
    ``solver_iterations`` 0: the simulator's default (Bullet's; ODE takes the world's); ``start_shift``: the start
    moved (m to the left of the start line, rad counter-clockwise), the lateral still from the thesis's line."""
    world, robot, _, _ = THESIS_LOCATIONS[location]
    start = THESIS_START[location][speed][TELEOP_COLUMN]
    along = thesis_along(location, speed, TELEOP_COLUMN)
    config = SimConfig(world=world, location=location, robot=robot, physics_rate=physics_rate,
                       start=shifted_start(start, *start_shift),
                       physics_engine=physics_engine)
    if solver_iterations:
        config = dataclasses.replace(config, solver_iterations=solver_iterations)
    sim = Simulation(config)
    try:
        sign = -1.0 if along < 0.0 else 1.0
        points = []
        command_period = campaign_command_steps(sim)
        while sim.time < 3.0 * abs(along) / min(speed, sim.robot.max_linear) + 10.0:
            sim.set_cmd_vel(sign * speed, 0.0)
            sim.step(command_period)
            here = sim.position()
            if not sim.on_terrain(here):
                return float("nan")   # it left the map before getting there
            x, y, _ = here
            points.append((x, y))
            reading = reading_at(points[-2:] if len(points) > 1 else points, start, along)
            if reading is not None:
                return lateral_offset(reading[0], reading[1], start)
        raise RuntimeError("{} at {} m/s never got {:.1f} m along".format(location, speed, along))
    finally:
        sim.close()


def _lateral_or_nan(location: str, speed: float, rate: float, physics_engine: str,
                    start_shift: Tuple[float, float] = (0.0, 0.0)) -> float:
    try:
        return teleop_lateral(location, speed, rate, physics_engine=physics_engine, start_shift=start_shift)
    except RuntimeError:   # never got as far as the thesis's final
        return float("nan")
    except ValueError:   # the simulator refuses: the robot sinks at this rate
        return float("inf")


def convergence_rows(physics_engine: str = "bullet") -> List[Tuple[str, float, float, float, float]]:
    """(location, speed, physics rate Hz, lateral at it, lateral at twice it; NaN where the run never got as far
    as the thesis's final, inf where the simulator refuses the rate: the robot sinks) of every Teleop cell of
    locations 2-4 (:func:`teleop_lateral`)."""
    rows = []
    for location in ("location2", "location3", "location4"):
        rate = 1.0 / load_world(THESIS_LOCATIONS[location][0]).physics.step_size
        for speed in SPEEDS_SLOPES:
            rows.append((location, speed, rate, _lateral_or_nan(location, speed, rate, physics_engine),
                         _lateral_or_nan(location, speed, 2.0 * rate, physics_engine)))
    return rows


# (SOR, iterations) of ODE's quick step for the rest check: the inspection world's own first
ODE_SOLVERS = ((0.5, 50), (1.3, 50), (0.5, 200), (1.0, 500))
REST_POSES = (("agriculture", "location2"), ("inspection", "location3"), ("inspection", "location4"))


def drift_at_rest(sim: Simulation, seconds: float) -> Tuple[float, float]:
    """(m, rad) base_link moves and turns in ``seconds`` of zero commands."""
    (x0, y0, _), yaw0 = sim.position(), sim.yaw()
    for _ in range(int(round(seconds * sim.physics_rate))):
        sim.set_cmd_vel(0.0, 0.0)
        sim.step()
    x, y, _ = sim.position()
    return math.hypot(x - x0, y - y0), abs(shortest_angular_distance(yaw0, sim.yaw()))


def rest_drift(world: str, location: str, physics_engine: str, seconds: float = 10.0,
               ode_solver: Optional[Tuple[float, int]] = None) -> Tuple[float, float]:
    """(m, rad) the Husky moves in ``seconds`` with zero commands after it has settled on a start pose;
    ``ode_solver``: (SOR, iterations) instead of the world's."""
    terrain = load_world(world)
    if ode_solver is not None:
        sor, iterations = ode_solver
        terrain = dataclasses.replace(terrain, physics=dataclasses.replace(terrain.physics, sor=sor,
                                                                           iterations=iterations))
    sim = Simulation(quiet_config(world=world, location=location, physics_engine=physics_engine), terrain=terrain)
    try:
        return drift_at_rest(sim, seconds)
    finally:
        sim.close()


def turn_in_place_glide(physics_engine: str, angular: float = 0.3, turns: float = 3.0) -> float:
    """How far (m) base_link moves while the Husky turns ``turns`` times on the spot at ``angular`` rad/s on flat
    ground (husky/husky issue 105: in Gazebo 1-1.5 m after three turns at 0.3 rad/s)."""
    sim = Simulation(quiet_config(world="empty", robot="husky", physics_engine=physics_engine))
    try:
        x0, y0, _ = sim.position()
        turned, previous = 0.0, sim.yaw()
        while turned < turns * 2.0 * math.pi and sim.time < 20.0 * turns * 2.0 * math.pi / angular:
            sim.set_cmd_vel(0.0, angular)
            sim.step(int(round(0.01 * sim.physics_rate)))
            turned += shortest_angular_distance(previous, sim.yaw())
            previous = sim.yaw()
        x, y, _ = sim.position()
        return math.hypot(x - x0, y - y0)
    finally:
        sim.close()


CROSS_GRADE = 0.22   # location 4's cross slope (docs/pose_sources.md); the test plane rises to the robot's left


def cross_slope_terrain(grade: float = CROSS_GRADE, mesh_cell: float = 0.0) -> Terrain:
    """A uniform plane rising to the robot's left at ``grade``, without relief: a heightfield, or with
    ``mesh_cell`` > 0 a triangle mesh of that cell in m, as a mesh world collides. Start: (-25, 0), facing +x."""
    terrain = build_terrain({"name": "cross_slope", "size": [60.0, 30.0], "cell": 0.25,
                             "features": [{"type": "plane", "grade_y": grade}],
                             "locations": {"start": {"x": -25.0, "y": 0.0}}})
    if mesh_cell > 0.0:
        xs = np.arange(float(terrain.xs[0]), float(terrain.xs[-1]) + 1e-9, mesh_cell)
        ys = np.arange(float(terrain.ys[0]), float(terrain.ys[-1]) + 1e-9, mesh_cell)
        vertices, indices = grid_mesh(xs, ys, np.broadcast_to(grade * ys, (len(xs), len(ys))))
        terrain = dataclasses.replace(terrain, mesh=Mesh(vertices, indices, "cross_slope"))
    return terrain


def cross_slope_sim(physics_engine: str, grade: float, mesh_cell: float, physics_rate: float) -> Simulation:
    """The Husky, without noise, at the start of :func:`cross_slope_terrain`."""
    return Simulation(quiet_config(world="cross_slope", robot="husky", physics_engine=physics_engine,
                                   physics_rate=physics_rate), terrain=cross_slope_terrain(grade, mesh_cell))


def cross_slope_drift(physics_engine: str, grade: float = CROSS_GRADE, seconds: float = 20.0,
                      physics_rate: float = 500.0, mesh_cell: float = 0.0) -> Tuple[float, float, float]:
    """The Husky driven straight (1.0 m/s, no turn) for ``seconds`` across :func:`cross_slope_terrain`, at the
    inspection world's physics rate: (m along, m to the left: negative downhill, rad turned: negative towards
    downhill)."""
    sim = cross_slope_sim(physics_engine, grade, mesh_cell, physics_rate)
    try:
        (x0, y0, _), yaw0 = sim.position(), sim.yaw()
        for _ in range(int(round(seconds * sim.physics_rate))):
            sim.set_cmd_vel(1.0, 0.0)
            sim.step()
        x, y, _ = sim.position()
        return x - x0, y - y0, shortest_angular_distance(yaw0, sim.yaw())
    finally:
        sim.close()


# m/s: the speeds of the cross-slope slide check, from the terrain policy's default ~min_speed to the Husky's cap
SLIDE_SPEEDS = (0.2, 0.4, 0.6, 1.0)


def cross_slope_slide(physics_engine: str, speed: float, grade: float = CROSS_GRADE, mesh_cell: float = 1.0,
                      ramp: float = 3.0, seconds: float = 6.0, physics_rate: float = 500.0) -> float:
    """The Husky's sideways velocity in base_link (m/s, left positive: negative slides downhill; what
    ``odometry/ground_truth``'s twist and control2's slip estimate call it), mean over ``seconds`` of driving
    straight at ``speed`` across :func:`cross_slope_terrain`, after ``ramp`` s to reach it. What line mode's roll
    feed-forward must cancel: pointing ``asin(slide / speed)`` uphill does."""
    sim = cross_slope_sim(physics_engine, grade, mesh_cell, physics_rate)
    try:
        total, count = 0.0, 0
        for _ in range(int(round((ramp + seconds) * sim.physics_rate))):
            sim.set_cmd_vel(speed, 0.0)
            sim.step()
            if sim.time > ramp:
                total += rotate(quat_conjugate(sim.orientation()), sim.velocity()[0])[1]
                count += 1
        return total / count
    finally:
        sim.close()


# The climb-and-turn check: location 3's steepest climb (pitch about 0.6 rad, driven in reverse as the thesis did),
# m along the line from the policy campaign's start (the thesis's Code start pose at 1.0718 m/s), the turns'
# half period (s), and the speeds and turn rates tried.
CLIMB_SPAN = (28.5, 31.5)
CLIMB_PAST = 33.0
CLIMB_TURN_HALF_PERIOD = 2.0
CLIMB_SPEEDS = (0.2, 0.5, 1.0718)
CLIMB_TURNS = (0.0, 0.3, 0.6)


def climb_with_turns(speed: float, turn: float, give_up: float = 15.0) -> Tuple[float, float]:
    """The Husky, without noise, driven up location 3's climb at ``speed`` m/s, turning +-``turn`` rad/s (a square
    wave) while on CLIMB_SPAN and straight elsewhere: (the farthest it got along its line, m; the sim time it
    got there, s). It gets over when it passes CLIMB_PAST; it stalled when it gains no ground for ``give_up`` s."""
    start = THESIS_START["location3"][1.0718][CODE]
    sim = Simulation(quiet_config(world="inspection", location="location3", robot="husky", start=start))
    try:
        line = (start[0], start[1], start[2] + math.pi)   # driven in reverse
        period = campaign_command_steps(sim)
        best, best_time = 0.0, 0.0
        while sim.time - best_time < give_up and best < CLIMB_PAST:
            x, y, _ = sim.position()
            along = along_line(x, y, line)
            on_climb = CLIMB_SPAN[0] < along < CLIMB_SPAN[1]
            sign = 1.0 if int(sim.time / CLIMB_TURN_HALF_PERIOD) % 2 == 0 else -1.0
            sim.set_cmd_vel(-speed, sign * turn if on_climb else 0.0)
            sim.step(period)
            if along > best + 0.01:
                best, best_time = along, sim.time
        return best, best_time
    finally:
        sim.close()


# (solver iterations, physics rate as a multiple of the world's) of the sensitivity check
SENSITIVITY = ((50, 1.0), (100, 1.0), (200, 1.0), (500, 1.0), (200, 2.0), (200, 4.0))
# The Teleop cell each location's sensitivity check drives, m/s: location 2's middle speed; location 1's fastest,
# the quick campaign's (the Turtlebot's runs are most of the tests' physics)
SENSITIVITY_SPEEDS = {"location1": 0.25, "location2": 0.8053}


def sensitivity_rows(location: str = "location2", speed: float = 0.8053) -> List[Tuple[int, float, float]]:
    """(solver iterations, physics rate Hz, Teleop lateral m) of one Teleop cell under SENSITIVITY's settings."""
    rate = 1.0 / load_world(THESIS_LOCATIONS[location][0]).physics.step_size
    return [(iterations, rate * factor, teleop_lateral(location, speed, rate * factor, iterations))
            for iterations, factor in SENSITIVITY]


# (m to the left, rad) by which the start-sensitivity check moves a Teleop cell's start: a millimetre and a tenth
# of a milliradian, below what the start's settling (5 mm, 5e-4 rad) and any table's digits can tell apart
START_SHIFTS = ((0.0, 0.0), (0.001, 0.0), (-0.001, 0.0), (0.0, 1e-4), (0.0, -1e-4))


def start_sensitivity_rows(speed: float = 0.8053, physics_engine: str = "bullet",
                           rate_factors: Tuple[float, ...] = (1.0, 2.0)) -> List[Tuple[str, float, List[float]]]:
    """(location, physics rate Hz, the Teleop laterals m from each of START_SHIFTS' starts; NaN: it never got
    there, inf: the robot sinks at this rate) of the cell at ``speed`` on locations 2-4, at the world's physics
    rate times each of ``rate_factors``: how far a run's final moves for a start no measurement could tell from
    the table's, and whether the finals' mean over those starts moves when the rate doubles."""
    rows = []
    for location in ("location2", "location3", "location4"):
        rate = 1.0 / load_world(THESIS_LOCATIONS[location][0]).physics.step_size
        for factor in rate_factors:
            rows.append((location, rate * factor, [_lateral_or_nan(location, speed, rate * factor, physics_engine,
                                                                   shift) for shift in START_SHIFTS]))
    return rows


def mean_shift(once: List[float], twice: List[float]) -> Tuple[float, float]:
    """(difference of the means, twice its standard error) of two samples of finals (each of at least two, all
    finite): the starts' spread decides whether a doubled rate moved the finals' mean (agreement: |difference|
    <= 2 SE). Mean and sd as the Monte Carlo campaign takes them (campaign.montecarlo.estimate)."""
    first, second = estimate(once), estimate(twice)
    assert first is not None and second is not None
    return (second.mean - first.mean,
            2.0 * math.sqrt(first.sd ** 2 / first.n + second.sd ** 2 / second.n))


def main(argv: Optional[List[str]] = None) -> None:
    """``python -m dynamic_drive.campaign.calibration``: commanded vs achieved yaw rate on flat ground, and the
    Turtlebot's Teleop drift after 50 m (docs/worlds.md); ``--fit-turtlebot3`` fits the Turtlebot's track
    bias; ``--convergence``: the Teleop cells of locations 2-4 at the worlds' physics rate and at twice it;
    ``--sensitivity``: one Teleop cell (``--location``'s) under other solver iterations and physics rates;
    ``--start-sensitivity``: a Teleop cell of each of locations 2-4 from starts moved by a millimetre or a tenth
    of a milliradian;
    ``--ride``: each robot driven straight on a flat plane, how hard its IMU and base shake;
    ``--rest``: the Husky at rest on the start poses of locations 2-4, and turning on the spot; ``--cross-slope``:
    the Husky driven straight across a uniform 22 % cross slope in both engines, and its sideways slide there
    at speeds from the terrain policy's ~min_speed to its cap; ``--climb-turns``: the Husky up location 3's
    steepest climb at three speeds, straight and turning. ``--physics-engine ode``: in ODE (``--fit-turtlebot3``,
    ``--sensitivity`` and ``--climb-turns`` are Bullet's)."""
    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("--physics-engine", default="bullet", choices=ENGINES)
    parser.add_argument("--location", default="location2", choices=sorted(SENSITIVITY_SPEEDS),
                        help="--sensitivity's cell: location 2's Husky at 0.8053 m/s, or location 1's Turtlebot at "
                             "0.25 m/s")
    known, args = parser.parse_known_args(argv)
    engine = known.physics_engine
    if "--fit-turtlebot3" in args:
        extra = fit_track_bias()
        print("turtlebot3 track_bias: {:.4g} rad/s (robots.TURTLEBOT3_TRACK_BIAS + {:.4g})".format(
            ROBOTS["turtlebot3"].track_bias + extra, extra))
        return
    if "--start-sensitivity" in args:
        shifts = ", ".join("{:+g} m {:+g} rad".format(*shift) for shift in START_SHIFTS[1:])
        print("| engine | location | physics Hz | Teleop lateral m, 0.8053 m/s, from the table's start | from starts "
              "moved by {} | spread m | mean m |".format(shifts))
        print("|---|---|---|---|---|---|---|")
        rows = start_sensitivity_rows(physics_engine=engine)
        for location, rate, laterals in rows:
            if not all(math.isfinite(v) for v in laterals):
                print("| {} | {} | {:.0f} | sinks or never there | - | - | - |".format(engine, location, rate))
                continue
            print("| {} | {} | {:.0f} | {:+.3f} | {} | {:.3f} | {:+.3f} |".format(
                engine, location, rate, laterals[0], ", ".join("{:+.3f}".format(v) for v in laterals[1:]),
                max(laterals) - min(laterals), sum(laterals) / len(laterals)))
        print("\n| engine | location | mean at twice the rate - mean at the world's, m | 2 SE m | the same mean |")
        print("|---|---|---|---|---|")
        for (location, _, at_rate), (_, _, at_twice) in zip(rows[0::2], rows[1::2]):
            if not all(math.isfinite(v) for v in at_rate + at_twice):
                print("| {} | {} | - | - | not run: sinks |".format(engine, location))
                continue
            difference, two_se = mean_shift(at_rate, at_twice)
            print("| {} | {} | {:+.3f} | {:.3f} | {} |".format(engine, location, difference, two_se,
                                                            "yes" if abs(difference) <= two_se else "no"))
        return
    if "--sensitivity" in args:
        speed = SENSITIVITY_SPEEDS[known.location]
        print("| solver iterations | physics Hz | {} Teleop at {:g} m/s, lateral m |".format(
            known.location.replace("location", "location "), speed))
        print("|---|---|---|")
        for iterations, rate, lateral in sensitivity_rows(known.location, speed):
            print("| {} | {:.0f} | {:+.3f} |".format(iterations, rate, lateral))
        return
    if "--cross-slope" in args:
        print("| engine | ground | along m | to the left m (- downhill) | turned rad (- downhill) |")
        print("|---|---|---|---|---|")
        for each in ENGINES:
            for mesh_cell in (0.0, 1.0):
                along, left, turned = cross_slope_drift(each, mesh_cell=mesh_cell)
                print("| {} | {} | {:.2f} | {:+.3f} | {:+.4f} |".format(
                    each, "triangle mesh, 1 m" if mesh_cell else "heightfield", along, left, turned))
        print("\n| engine | speed m/s | sideways m/s (- downhill) | heading uphill that cancels it, rad |")
        print("|---|---|---|---|")
        for each in ENGINES:
            for speed in SLIDE_SPEEDS:
                slide = cross_slope_slide(each, speed)
                print("| {} | {} | {:+.4f} | {:.4f} |".format(each, speed, slide, math.asin(min(1.0, -slide / speed))))
        return
    if "--ride" in args:
        print("| engine | robot | speed m/s | acceleration sd x / y / z, m/s^2 | vertical velocity sd, m/s |")
        print("|---|---|---|---|---|")
        for robot in ROBOTS:
            for speed in sorted({min(speed, ROBOTS[robot].max_linear) for speed in RIDE_SPEEDS}):
                try:
                    (ax, ay, az), climb = ride_roughness(robot, speed, physics_engine=engine)
                except ValueError:   # refused: it sinks in this engine
                    print("| {} | {} | {} | refused: sinks | - |".format(engine, robot, speed))
                    continue
                print("| {} | {} | {:g} | {:.3f} / {:.3f} / {:.3f} | {:.4f} |".format(engine, robot, speed, ax, ay,
                                                                                  az, climb))
        return
    if "--rest" in args:
        print("| engine | world | location | moved in 10 s at rest, mm | turned, rad |")
        print("|---|---|---|---|---|")
        for world, location in REST_POSES:
            moved, turned = rest_drift(world, location, engine)
            print("| {} | {} | {} | {:.2f} | {:.1e} |".format(engine, world, location, 1000.0 * moved, turned))
        print("\n{}: base_link moved {:.2f} m in three turns on the spot at 0.3 rad/s".format(
            engine, turn_in_place_glide(engine)))
        if engine == "ode":
            print("\n| ODE SOR | iterations | location 4 at rest, moved in 10 s mm | turned, rad |")
            print("|---|---|---|---|")
            for solver in ODE_SOLVERS:
                moved, turned = rest_drift("inspection", "location4", engine, ode_solver=solver)
                print("| {} | {} | {:.2f} | {:.1e} |".format(*solver, 1000.0 * moved, turned))
        return
    if "--climb-turns" in args:
        print("| speed m/s | turn rad/s | farthest along m | at sim s | |")
        print("|---|---|---|---|---|")
        for speed in CLIMB_SPEEDS:
            for turn in CLIMB_TURNS:
                farthest, when = climb_with_turns(speed, turn)
                print("| {} | +-{} | {:.2f} | {:.1f} | {} |".format(
                    speed, turn, farthest, when, "over" if farthest >= CLIMB_PAST else "stalled"))
        return
    if "--convergence" in args:
        print("| location | speed m/s | physics Hz | Teleop lateral m | at twice the rate | difference m |")
        print("|---|---|---|---|---|---|")
        for location, speed, rate, once, twice in convergence_rows(engine):
            print("| {} | {:g} | {:.0f} | {} | {} | {} |".format(location, speed, rate, *(
                "sinks" if math.isinf(v) else "never there" if math.isnan(v) else "{:+.3f}".format(v)
                for v in (once, twice, twice - once))))
        return
    print("| robot | cmd linear m/s | cmd angular rad/s | achieved rad/s | ratio |")
    print("|---|---|---|---|---|")
    for robot in ROBOTS:
        for linear, angular in ((0.0, 0.5), (0.5, 0.5), (0.5, 0.1), (0.5, 0.02), (1.0, -0.3)):
            linear, angular = min(linear, ROBOTS[robot].max_linear), min(angular, ROBOTS[robot].max_angular)
            try:
                achieved = flat_turn_rate(robot, linear, angular, physics_engine=engine)
            except ValueError:   # refused: it sinks in this engine
                print("| {} | {} | {} | refused: sinks | - |".format(robot, linear, angular))
                continue
            print("| {} | {} | {} | {:.4f} | {:.2f} |".format(robot, linear, angular, achieved, achieved / angular))
    print("\n| speed m/s | Turtlebot Teleop drift after 50 m, m | thesis Table 6 |")
    print("|---|---|---|")
    for speed, thesis in TABLE6_TELEOP.items():
        print("| {} | {:.2f} | {:.2f} |".format(speed, teleop_drift(speed, 0), thesis))


if __name__ == "__main__":
    main()
