"""The simulated world: a terrain (a world's mesh, a heightmap, or a plane), a skid-steered robot on it in one of
the physics engines (:mod:`~dynamic_drive.simulation.engines`), its drive and sensors. ROS-free.

Sim time starts at 0 when the robot has settled at its start pose and advances by ``1 / physics_rate`` per
:meth:`Simulation.step`. Nothing here reads a wall clock; the same config and seed give the same run.
"""
import dataclasses
import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np
from angles import shortest_angular_distance

from dynamic_drive.geometry import cross, rotate, yaw_from_quaternion
from dynamic_drive.params import group, param
from dynamic_drive.simulation.drive import DiffDriveController, TrackDisturbance, WheelOdometry
from dynamic_drive.simulation.engines import ENGINES, make_physics
from dynamic_drive.simulation.robots import ROBOTS
from dynamic_drive.simulation.sensors import ImuModel, ImuNoise, ImuReading
from dynamic_drive.simulation.terrain import Location, Terrain, load_world

SETTLE_TIME = 1.0   # s of physics with the brakes on before t = 0, so the run does not start with a drop
SETTLE_ATTEMPTS = 4   # drops, each from a spawn pose corrected by the last landing, until at rest within:
SETTLE_TOLERANCE = (0.005, 5e-4)   # m, rad
# m beyond the wheels' min_depth a contact may sink at rest: a robot deeper in the ground is not carried by its
# contacts (ODE caps the speed at which a contact pushes back at max_vel: a heavy robot at a small step sinks)
SINK_TOLERANCE = 0.005
MIN_PHYSICS_RATE = 50.0   # Hz
DROP_HEIGHT = 0.02   # m above the ground at which the robot is put before it lands
# m: a surface this far above the lowest one under a start pose is an obstacle over the robot (a roof). The
# inspection world's two meshes of one terrain lie up to a few decimetres apart, which is not one.
OBSTACLE_HEIGHT = 1.0
# Rays along and across the footprint that find the highest ground under it before a drop (nine by nine: on the
# Husky's footprint 0.09 m apart across and 0.12 m along, so each wheel has rays under it).
BUMP_GRID = (9, 9)


@dataclass(frozen=True)
class SimConfig:
    """Everything that defines a physics run (the pybullet_sim node's physics parameters). Units: m, rad, s, Hz."""

    world: str = param("empty", "world name (worlds/NAME.yaml)")
    location: str = param("", "start location of the world; empty = its first")
    robot: str = param("husky", "robot model", choices=tuple(ROBOTS))
    gui: bool = param(False, "open the pybullet window (physics_engine bullet)")
    physics_engine: str = param("bullet", "bullet: pybullet's contacts and solver; ode: the Open Dynamics Engine, "
                                          "contacts and solver as Gazebo's ODE physics makes them "
                                          "(docs/physics.md)", choices=ENGINES)
    physics_rate: float = param(0.0, "physics steps per sim second, Hz; 0 = the world's own (its Gazebo world's "
                                     "step: inspection 500, agriculture and empty 1000)", 0.0, 5000.0)
    seed: int = param(0, "seed of every noise and disturbance", 0, 2 ** 31 - 1)
    max_linear: float = param(0.0, "drive controller speed limit, m/s; 0 = the robot's own (Husky 1.0; the thesis "
                                   "drove it at up to 1.57)", 0.0, 5.0)
    cmd_timeout: float = param(0.0, "the drive stops when cmd_vel is older than this, s; 0 = the robot's own "
                                    "(Husky 0.25; the Turtlebot's never)", 0.0, 10.0)
    friction: float = param(0.0, "the wheels' friction coefficient (mu1 = mu2); 0 = the robot's own, from its "
                                 "description (Husky 1.0, Turtlebot 0.1)", 0.0, 3.0)
    # The worlds' Gazebo ran ODE quick's SOR at 50 iterations. Bullet's sequential impulses run 200, the count
    # every committed campaign ran at (docs/results/contacts, "Convergence and start sensitivity", measures others).
    solver_iterations: int = param(200, "Bullet's constraint solver iterations per step (ODE takes the world's)",
                                   1, 1000)
    # Bullet's own 0.02 gave each wheel speculative contacts with 3-4 neighbouring terrain triangles for the 2-4
    # that carry load; 5 mm is more than a wheel closes in one physics step below 2.5 m/s.
    contact_threshold: float = param(0.005, "distance at which Bullet makes a contact before surfaces touch, m",
                                     0.0, 0.1)
    disturbance: TrackDisturbance = group(TrackDisturbance)
    imu_model: str = param("robot", "IMU errors: robot = the robot description's IMU plugin (Husky: "
                                    "hector_gazebo_ros_imu; Turtlebot3: none), custom = the ~imu_* parameters",
                           choices=("robot", "custom"))
    imu_noise: ImuNoise = group(ImuNoise, prefix="imu_")
    start_pose: str = param("", "x,y,yaw (m, m, rad) to start from instead of the location's own pose (its run "
                                "stays the location's); empty = the location's")
    start: Optional[Tuple[float, float, float]] = None   # (x, y, yaw) instead of a location; not a parameter


def parse_start_pose(text: str) -> Tuple[float, float, float]:
    """``~start_pose`` "x,y,yaw" as numbers (m, m, rad); ValueError naming the parameter otherwise."""
    try:
        x, y, yaw = (float(part) for part in text.split(","))
    except ValueError:
        raise ValueError("parameter ~start_pose = {!r}: not x,y,yaw; allowed: three numbers, m, m, rad".format(
            text)) from None
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise ValueError("parameter ~start_pose = {!r}: not finite; allowed: three finite numbers".format(text))
    return x, y, yaw


GUI_CAMERA_PERIOD = 0.1   # s of sim time between moves of the window's camera


class Simulation:
    """One robot on one terrain. Call :meth:`set_cmd_vel` whenever a command arrives, :meth:`step` to advance."""

    def __init__(self, config: SimConfig, terrain: Optional[Terrain] = None) -> None:
        self.config = config
        self.terrain = terrain or load_world(config.world)
        self.robot = ROBOTS[config.robot]
        self._flat = self.terrain.is_flat   # a plane, not a heightfield (is_flat scans the whole map: once)
        physics = self.terrain.physics
        rate = config.physics_rate or 1.0 / physics.step_size
        if rate < MIN_PHYSICS_RATE:
            raise ValueError("parameter ~physics_rate = {}: too low; allowed: 0 (the world's own) or {} to 5000 "
                             "Hz".format(config.physics_rate, MIN_PHYSICS_RATE))
        self.physics_rate = rate
        self.dt = 1.0 / rate
        self.time = 0.0
        self.steps = 0
        if config.start is not None:
            x, y, yaw = config.start
            self.location = Location("start", x, y, yaw, 0.0)
        else:
            locations = list(self.terrain.locations.values())
            chosen = config.location or (locations[0].name if locations else "")
            if chosen not in self.terrain.locations:
                raise ValueError("world {!r} has no location {!r}; it has: {}".format(
                    self.terrain.name, chosen, ", ".join(self.terrain.locations) or "none"))
            self.location = self.terrain.locations[chosen]
            if config.start_pose:
                x, y, yaw = parse_start_pose(config.start_pose)
                self.location = dataclasses.replace(self.location, x=x, y=y, yaw=yaw)
        friction = config.friction or self.robot.friction
        self.physics = make_physics(config.physics_engine, self.terrain, self.robot, friction, self.dt,
                                    config.solver_iterations, config.contact_threshold, config.gui)
        self.drive = DiffDriveController(self.robot, config.cmd_timeout or self.robot.cmd_timeout,
                                         config.max_linear or None, config.disturbance, seed=config.seed)
        imu_noise = self.robot.imu if config.imu_model == "robot" else config.imu_noise
        self.imu_model = ImuModel(imu_noise, seed=config.seed + 1)
        self._settle()

    # -- placing -------------------------------------------------------------------------------------------
    def _ground_under_footprint(self, x: float, y: float, yaw: float) -> Tuple[float, float, float, float]:
        """The ground plane under the robot at pose (x m, y m, yaw rad), (height under its middle m, roll rad, pitch
        rad, the highest ground above that plane m),
        fitted to vertical rays at nine points of its footprint (the highest ground found on a finer grid of
        BUMP_GRID points over the same footprint, so that a crest between two of the nine, under a wheel, is
        found too); ValueError, naming the location, when the pose
        is off the terrain or inside or on an obstacle: the nine tops are not one plane within a wheel radius
        (a wall, a step, a fence under the robot), or there is something more than OBSTACLE_HEIGHT above
        the lowest surface (a roof over it)."""
        loc, spec = self.location, self.robot
        half_x, half_y = spec.chassis_size[0] / 2.0, (spec.wheel_separation + spec.wheel_width) / 2.0
        cos_yaw, sin_yaw = math.cos(yaw), math.sin(yaw)
        offsets = [(dx, dy) for dx in (-half_x, 0.0, half_x) for dy in (-half_y, 0.0, half_y)]
        points = [(x + dx * cos_yaw - dy * sin_yaw, y + dx * sin_yaw + dy * cos_yaw) for dx, dy in offsets]
        down = self.physics.ground_heights(points, from_above=True)
        up = self.physics.ground_heights(points, from_above=False)
        where = "start pose ({:.2f}, {:.2f}) of location {!r} in world {!r}".format(loc.x, loc.y, loc.name,
                                                                                 self.terrain.name)
        if any(hit is None for hit in down + up):
            raise ValueError("{}: off the terrain (no ground under the robot)".format(where))
        tops, lowest = np.array(down), np.array(up)
        design = np.array([[1.0, dx, dy] for dx, dy in offsets])
        plane = np.linalg.lstsq(design, tops, rcond=None)[0]
        unevenness = float(np.abs(design @ plane - tops).max())
        overhead = float((tops - lowest).max())
        # A mesh world's buildings and fences are obstacles; a heightmap is ground everywhere (a crest under the
        # belly is a test's start).
        if self.terrain.mesh is not None and (unevenness > spec.wheel_radius or overhead > OBSTACLE_HEIGHT):
            raise ValueError("{}: inside or on an obstacle (the surface under the robot is {:.2f} m off a plane, "
                             "and {:.2f} m above the lowest surface)".format(where, unevenness, overhead))
        along, across = float(plane[1]), float(plane[2])   # dz per m forward, per m to the left
        nx, ny = BUMP_GRID
        grid = [(dx, dy) for dx in np.linspace(-half_x, half_x, nx) for dy in np.linspace(-half_y, half_y, ny)]
        heights = self.physics.ground_heights(
            [(x + dx * cos_yaw - dy * sin_yaw, y + dx * sin_yaw + dy * cos_yaw) for dx, dy in grid], from_above=True)
        above = [h - (plane[0] + dx * along + dy * across) for h, (dx, dy) in zip(heights, grid) if h is not None]
        bump = max([0.0] + above + [float((tops - design @ plane).max())])
        return float(plane[0]), math.atan(across), -math.atan(along), bump

    def put_down(self, x: float, y: float, yaw: float) -> None:
        """base_link put at (x m, y m, yaw rad), DROP_HEIGHT above the ground, parallel to the ground under it
        (level, on a steep slope the uphill wheels would start inside it) and clear of its bumps, at rest: the
        start's placing, and a robot carried elsewhere (a test's)."""
        spec = self.robot
        if not self._flat:
            ground, roll, pitch, bump = self._ground_under_footprint(x, y, yaw)
            # Lifted by the highest bump above the fitted plane too: a wheel started inside the ground is thrown
            # out of it at once (Bullet has no cap like ODE's max_vel on how fast it corrects a penetration).
            z = ground + spec.wheel_radius / (math.cos(roll) * math.cos(pitch)) + DROP_HEIGHT + bump
        else:
            roll = pitch = 0.0
            z = self.terrain.height_at(x, y) + spec.wheel_radius + DROP_HEIGHT
        self.physics.place((x, y, z), roll, pitch, yaw)

    def _settle(self) -> None:
        """Drop the robot and let it come to rest with the brakes on (the wheels held at zero speed). Landing
        moves it a little; it is dropped again from a spawn pose corrected by what the landing did, until
        base_link's x, y and yaw at rest are the start pose's within SETTLE_TOLERANCE: the run starts from the
        table's pose, not from where a landing put it."""
        loc, physics = self.location, self.physics
        spawn = (loc.x, loc.y, loc.yaw)
        for _ in range(SETTLE_ATTEMPTS):
            self.put_down(*spawn)
            for _ in range(int(round(SETTLE_TIME / self.dt))):
                physics.set_wheel_speeds(0.0, 0.0)
                physics.step()
            sunk = physics.deepest_penetration()
            if sunk > self.robot.wheel_min_depth + SINK_TOLERANCE:
                raise ValueError("robot {!r} sank {:.3f} m into the ground at rest ({} physics at {:g} Hz): its "
                                 "contacts do not carry its weight; allowed: physics_engine bullet, or a lower "
                                 "physics_rate".format(self.robot.name, sunk, self.config.physics_engine,
                                                       self.physics_rate))
            (x, y, _), _ = self.pose()
            error = (loc.x - x, loc.y - y, shortest_angular_distance(self.yaw(), loc.yaw))
            if math.hypot(error[0], error[1]) <= SETTLE_TOLERANCE[0] and abs(error[2]) <= SETTLE_TOLERANCE[1]:
                break
            spawn = (spawn[0] + error[0], spawn[1] + error[1], spawn[2] + error[2])
        self.time = 0.0
        self.steps = 0
        x, y, _ = self.position()
        self.odometry = WheelOdometry(self.robot, x, y, self.yaw())

    # -- inputs --------------------------------------------------------------------------------------------
    def set_cmd_vel(self, linear: float, angular: float) -> bool:
        """A cmd_vel (m/s, rad/s) arriving now. NaN/inf is refused."""
        return self.drive.set_command(linear, angular, self.time)

    def wheel_speeds(self) -> Tuple[float, float]:
        """The measured mean joint speed of each side's wheels, (left, right) rad/s (the encoders)."""
        return self.physics.wheel_speeds()

    def step(self, count: int = 1) -> None:
        """Advance ``count`` physics steps."""
        physics = self.physics
        for _ in range(count):
            physics.set_wheel_speeds(*self.drive.wheel_speeds(self.time, self.dt))
            physics.step()
            # Wheel odometry from the joints' measured speeds, as diff_drive_controller's: it drifts with
            # every slip, as the real one does.
            self.odometry.update(*physics.wheel_speeds(), self.dt)
            self.steps += 1
            self.time = self.steps * self.dt
            if self.config.gui and self.steps % max(1, int(round(GUI_CAMERA_PERIOD / self.dt))) == 0:
                self.physics.show(self.position(), self.yaw())

    # -- state ---------------------------------------------------------------------------------------------
    def pose(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float, float]]:
        """base_link position (m) and orientation (x, y, z, w) in the world."""
        com, orientation = self.physics.base_state()[:2]
        offset = rotate(orientation, self.physics.com_in_base)
        return (com[0] - offset[0], com[1] - offset[1], com[2] - offset[2]), orientation

    def position(self) -> Tuple[float, float, float]:
        """base_link position in the world, m."""
        return self.pose()[0]

    def orientation(self) -> Tuple[float, float, float, float]:
        """base_link orientation in the world, quaternion (x, y, z, w)."""
        return self.pose()[1]

    def yaw(self) -> float:
        return yaw_from_quaternion(*self.orientation())

    def on_terrain(self, position: Optional[Tuple[float, float, float]] = None) -> bool:
        """Whether base_link is still over the map (at ``position``, m in the world, as :meth:`position` gave it:
        a caller that has it saves the physics engine a query; default: now). A heightfield ends at the map's
        edge and the robot falls off it; the flat world's plane has no edge."""
        if self._flat:
            return True
        x, y, _ = self.position() if position is None else position
        return self.terrain.contains(x, y)

    def velocity(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float]]:
        """(linear, angular) velocity of base_link in the world frame, m/s and rad/s: the linear one of its
        origin (as Gazebo's p3d gives a link's), not of its centre of mass, which the rocking base swings about
        it."""
        _, orientation, linear, angular = self.physics.base_state()
        arm = rotate(orientation, self.physics.com_in_base)   # origin -> centre of mass, world frame
        swing = cross(angular, arm)
        return (linear[0] - swing[0], linear[1] - swing[1], linear[2] - swing[2]), angular

    def imu(self) -> ImuReading:
        """An IMU reading now (call it at the IMU's publish rate: rates are means over the last period)."""
        _, orientation, linear, angular = self.physics.base_state()
        # imu_link is mounted on base_link without rotation: its velocity is the COM's plus omega x lever arm.
        (ix, iy, iz), (cx, cy, cz) = self.robot.imu_xyz, self.physics.com_in_base
        swing = cross(angular, rotate(orientation, (ix - cx, iy - cy, iz - cz)))
        velocity = (linear[0] + swing[0], linear[1] + swing[1], linear[2] + swing[2])
        return self.imu_model.measure(self.time, orientation, velocity)

    def close(self) -> None:
        self.physics.close()
