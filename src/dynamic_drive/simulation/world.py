"""The pybullet world: a heightfield terrain (a plane if flat), a skid-steered robot, its drive and sensors. ROS-free.

Sim time starts at 0 when the robot has settled at its start pose and advances by ``1 / physics_rate`` per
:meth:`Simulation.step`. Nothing here reads a wall clock; the same config and seed give the same run.
"""
import argparse
import contextlib
import ctypes
import dataclasses
import math
import os
import sys
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np
import pybullet
from angles import shortest_angular_distance
from pybullet_utils import bullet_client

from dynamic_drive.geometry import rotate, yaw_from_quaternion
from dynamic_drive.params import group, param
from dynamic_drive.simulation.drive import DiffDriveController, TrackDisturbance, WheelOdometry
from dynamic_drive.simulation.robots import ROBOTS, urdf_path
from dynamic_drive.simulation.sensors import ImuModel, ImuNoise, ImuReading
from dynamic_drive.simulation.terrain import Location, Terrain, load_world

SETTLE_TIME = 1.0   # s of physics with the brakes on before t = 0, so the run does not start with a drop
# m: a surface this far above the lowest one under a start pose is an obstacle over the robot (a roof). The
# inspection world's two meshes of one terrain lie up to a few decimetres apart, which is not one.
OBSTACLE_HEIGHT = 1.0


@dataclass(frozen=True)
class SimConfig:
    """Everything that defines a physics run (the pybullet_sim node's physics parameters). Units: m, rad, s, Hz."""

    world: str = param("empty", "world name (worlds/NAME.yaml)")
    location: str = param("", "start location of the world; empty = its first")
    robot: str = param("husky", "robot model", choices=tuple(ROBOTS))
    gui: bool = param(False, "open the pybullet window")
    physics_rate: float = param(240.0, "physics steps per sim second, Hz", 50.0, 2000.0)
    seed: int = param(0, "seed of every noise and disturbance", 0, 2 ** 31 - 1)
    max_linear: float = param(0.0, "drive controller speed limit, m/s; 0 = the robot's own (Husky 1.0; the thesis "
                                   "drove it at up to 1.57)", 0.0, 5.0)
    cmd_timeout: float = param(0.0, "the drive stops when cmd_vel is older than this, s; 0 = the robot's own "
                                    "(Husky 0.25; the Turtlebot's never)", 0.0, 10.0)
    friction: float = param(0.0, "tyre-ground friction coefficient (traction and side grip limits); 0 = the "
                                 "robot's own (the lower of its wheels' and the ground's mu: Husky 1.0, Turtlebot "
                                 "0.1)", 0.0, 3.0)
    slip_velocity: float = param(0.05, "slip at which a tyre's force reaches friction x load, m/s", 0.001, 1.0)
    # Bullet's default of 50 iterations costs twice the time for no visible difference here.
    solver_iterations: int = param(10, "Bullet's constraint solver iterations per step", 1, 1000)
    # Bullet's own 0.02 gave each wheel sphere speculative contacts with 3-4 neighbouring heightfield triangles
    # for the 2-4 that carry load. 5 mm is more than a wheel closes in one 240 Hz step below 1.2 m/s; a faster
    # impact is caught a little inside the ground and pushed out by Bullet's penetration recovery.
    contact_threshold: float = param(0.005, "distance at which Bullet makes a contact before surfaces touch, m",
                                     0.0, 0.1)
    disturbance: TrackDisturbance = group(TrackDisturbance)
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


@contextlib.contextmanager
def _quiet_stdout():
    """Silence what Bullet's C code prints on stdout (``argv[0]=``, ``merge imu_link into base_link!``)."""
    sys.stdout.flush()
    libc = ctypes.CDLL(None)
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            yield
    finally:
        libc.fflush(None)   # C stdio buffers what Bullet printed: flush it into /dev/null, not later onto stdout
        os.dup2(saved, 1)
        os.close(saved)


GUI_CAMERA_STEPS = 24   # physics steps between moves of the window's camera (10 a second at 240 Hz)


class Simulation:
    """One robot on one terrain. Call :meth:`set_cmd_vel` whenever a command arrives, :meth:`step` to advance."""

    def __init__(self, config: SimConfig, terrain: Optional[Terrain] = None) -> None:
        self.config = config
        self.terrain = terrain or load_world(config.world)
        self.robot = ROBOTS[config.robot]
        self._flat = self.terrain.is_flat   # a plane, not a heightfield (is_flat scans the whole map: once)
        self.dt = 1.0 / config.physics_rate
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
        with _quiet_stdout():
            self.client = bullet_client.BulletClient(connection_mode=pybullet.GUI if config.gui else pybullet.DIRECT)
        c = self.client
        self.cid = c._client   # hot paths call pybullet directly: BulletClient's __getattr__ is slow per call
        if config.gui:
            c.configureDebugVisualizer(c.COV_ENABLE_GUI, 0)   # the 3D view alone, without pybullet's side panels
        c.resetSimulation()
        c.setPhysicsEngineParameter(fixedTimeStep=self.dt, numSubSteps=1, numSolverIterations=config.solver_iterations,
                                    deterministicOverlappingPairs=1, contactBreakingThreshold=config.contact_threshold)
        c.setGravity(0.0, 0.0, -9.80665)
        self._make_terrain()
        self._make_robot()
        self.friction = config.friction or self.robot.friction
        self.drive = DiffDriveController(self.robot, config.cmd_timeout or self.robot.cmd_timeout,
                                         config.max_linear or None, config.disturbance, seed=config.seed)
        self.imu_model = ImuModel(config.imu_noise, seed=config.seed + 1)
        x, y, _ = self.position()
        self.odometry = WheelOdometry(self.robot, x, y, self.location.yaw)
        self._settle()

    # -- construction --------------------------------------------------------------------------------------
    def _make_terrain(self) -> None:
        t, c = self.terrain, self.client
        if self._flat:
            # A plane, not a heightfield of equal heights: building the heightfield's accelerator slows every
            # run's start, and each sphere-wheel would touch several of its triangles (several contacts instead
            # of one per wheel, each costing step time).
            shape = c.createCollisionShape(c.GEOM_PLANE)
            position = [0.0, 0.0, float(t.heights.flat[0])]
            visual = -1   # a plane's own visual is one quad
        elif t.mesh is not None:
            # A static concave triangle mesh, exactly the world's collision geometry (Bullet builds a BVH of it).
            vertices, indices = t.mesh.vertices.tolist(), t.mesh.indices.reshape(-1).tolist()
            shape = c.createCollisionShape(c.GEOM_MESH, vertices=vertices, indices=indices,
                                           flags=c.GEOM_FORCE_CONCAVE_TRIMESH)
            position = [0.0, 0.0, 0.0]
            visual = (c.createVisualShape(c.GEOM_MESH, vertices=vertices, indices=indices) if self.config.gui
                      else c.createVisualShape(c.GEOM_SPHERE, radius=0.001, rgbaColor=[0, 0, 0, 0]))
        else:
            nx, ny = t.heights.shape
            # pybullet reads the data row by row along x: index = i + j * nx for x index i and y index j.
            data = t.heights.T.reshape(-1).tolist()
            shape = c.createCollisionShape(c.GEOM_HEIGHTFIELD, meshScale=[t.cell, t.cell, 1.0],
                                           heightfieldData=data, numHeightfieldRows=nx, numHeightfieldColumns=ny,
                                           heightfieldTextureScaling=(nx - 1) / 2)
            # Bullet centres a heightfield on the middle of its height range: lift it back so z is the map's
            # height.
            cx, cy = t.center
            position = [cx, cy, (float(t.heights.min()) + float(t.heights.max())) / 2.0]
            # Without a window nothing draws the terrain, but a body without a visual shape gets one made from
            # its collision shape: a triangle mesh of the whole map for pybullet's software renderer, built at
            # every start. An invisible speck stands in for it; the physics is the same.
            visual = -1 if self.config.gui else c.createVisualShape(c.GEOM_SPHERE, radius=0.001,
                                                                    rgbaColor=[0, 0, 0, 0])
        self.terrain_id = c.createMultiBody(0, shape, baseVisualShapeIndex=visual, basePosition=position)
        c.changeDynamics(self.terrain_id, -1, lateralFriction=0.0)
        if self.config.gui and not self._flat:
            c.changeVisualShape(self.terrain_id, -1, rgbaColor=[0.45, 0.6, 0.3, 1.0])

    def _ground_under_footprint(self) -> Tuple[float, float, float]:
        """The ground plane under the robot at the start pose, (height under its middle m, roll rad, pitch rad),
        fitted to vertical rays at nine points of its footprint; ValueError, naming the location, when the pose
        is off the terrain or inside or on an obstacle: the nine tops are not one plane within a wheel radius
        (a wall, a step, a fence under the robot), or there is something more than OBSTACLE_HEIGHT above
        the lowest surface (a roof over it)."""
        c, loc, spec = self.client, self.location, self.robot
        half_x, half_y = spec.chassis_size[0] / 2.0, (spec.wheel_separation + spec.wheel_width) / 2.0
        cos_yaw, sin_yaw = math.cos(loc.yaw), math.sin(loc.yaw)
        offsets = [(dx, dy) for dx in (-half_x, 0.0, half_x) for dy in (-half_y, 0.0, half_y)]
        points = [(loc.x + dx * cos_yaw - dy * sin_yaw, loc.y + dx * sin_yaw + dy * cos_yaw) for dx, dy in offsets]
        high, low = 1000.0, -1000.0
        down = c.rayTestBatch([(x, y, high) for x, y in points], [(x, y, low) for x, y in points])
        up = c.rayTestBatch([(x, y, low) for x, y in points], [(x, y, high) for x, y in points])
        where = "start pose ({:.2f}, {:.2f}) of location {!r} in world {!r}".format(loc.x, loc.y, loc.name,
                                                                                 self.terrain.name)
        if any(hit[0] != self.terrain_id for hit in down):
            raise ValueError("{}: off the terrain (no ground under the robot)".format(where))
        tops = np.array([hit[3][2] for hit in down])
        lowest = np.array([hit[3][2] for hit in up])
        design = np.array([[1.0, dx, dy] for dx, dy in offsets])
        plane = np.linalg.lstsq(design, tops, rcond=None)[0]
        unevenness = float(np.abs(design @ plane - tops).max())
        overhead = float((tops - lowest).max())
        if unevenness > spec.wheel_radius or overhead > OBSTACLE_HEIGHT:
            raise ValueError("{}: inside or on an obstacle (the surface under the robot is {:.2f} m off a plane, "
                             "and {:.2f} m above the lowest surface)".format(where, unevenness, overhead))
        along, across = float(plane[1]), float(plane[2])   # dz per m forward, per m to the left
        return float(plane[0]), math.atan(across), -math.atan(along)

    def _make_robot(self) -> None:
        c, loc, spec = self.client, self.location, self.robot
        if self.terrain.mesh is not None:
            # Placed parallel to the ground under it: level, on a steep mesh slope the uphill wheels would start
            # inside the ground and Bullet would push the robot off its start pose.
            ground, roll, pitch = self._ground_under_footprint()
            start_z = ground + spec.wheel_radius / (math.cos(roll) * math.cos(pitch)) + 0.02
        else:
            roll = pitch = 0.0
            start_z = self.terrain.height_at(loc.x, loc.y) + spec.wheel_radius + 0.02
        orientation = c.getQuaternionFromEuler([roll, pitch, loc.yaw])
        # Fixed wheel and IMU joints merge into one rigid body with a compound collision shape.
        with _quiet_stdout():
            self.robot_id = c.loadURDF(urdf_path(spec.name), [loc.x, loc.y, start_z], orientation,
                                       flags=c.URDF_USE_INERTIA_FROM_FILE | c.URDF_MERGE_FIXED_LINKS)
        c.changeDynamics(self.robot_id, -1, lateralFriction=0.0, rollingFriction=0.0, spinningFriction=0.0,
                         linearDamping=0.0, angularDamping=0.0)
        if self.config.gui:
            # Merged links keep one material for all their shapes (the wheels' black): the chassis box is
            # painted back in the URDF's yellow, for the window only.
            for index, shape in enumerate(c.getVisualShapeData(self.robot_id)):
                if shape[1] == -1 and shape[2] == c.GEOM_BOX:
                    c.changeVisualShape(self.robot_id, -1, shapeIndex=index, rgbaColor=[0.9, 0.75, 0.1, 1.0])
        # pybullet reports the base's centre of mass; base_link is offset from it by the inertial origin.
        self._com_in_base = tuple(c.getDynamicsInfo(self.robot_id, -1)[3])
        self._wheels = [(1 if y > 0 else -1, x, y) for _, x, y in spec.wheels()]

    def _settle(self) -> None:
        c = self.client
        for attempt in range(2):
            for _ in range(int(SETTLE_TIME / self.dt)):
                self._apply_wheels(0.0, 0.0)
                c.stepSimulation()
            if attempt == 0:
                # Landing on the triangle edges of the heightfield can twist the robot by ~0.02 rad: put the
                # heading back to the start pose's, keep the settled roll and pitch, and let it rest again.
                com, orientation = c.getBasePositionAndOrientation(self.robot_id)
                roll, pitch, _ = c.getEulerFromQuaternion(orientation)
                c.resetBasePositionAndOrientation(self.robot_id, com,
                                                  c.getQuaternionFromEuler([roll, pitch, self.location.yaw]))
                c.resetBaseVelocity(self.robot_id, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        self.time = 0.0
        self.steps = 0
        x, y, _ = self.position()
        self.odometry = WheelOdometry(self.robot, x, y, self.yaw())

    # -- inputs --------------------------------------------------------------------------------------------
    def set_cmd_vel(self, linear: float, angular: float) -> bool:
        """A cmd_vel (m/s, rad/s) arriving now. NaN/inf is refused."""
        return self.drive.set_command(linear, angular, self.time)

    def _apply_wheels(self, left: float, right: float) -> None:
        """Tyre forces at every wheel in contact, for track speeds ``left``/``right`` (wheel rad/s).

        Bullet's Coulomb friction sticks at small speed differences, so a velocity-driven skid-steer robot
        ignores most of a small steering command (docs/simulator.md, "Contact model"). Instead the
        wheels touch the ground without friction and each gets a slip-proportional force, saturated at
        friction * normal load (a linear-region brush tyre): longitudinal from the track speed minus the
        ground speed under the wheel, lateral against the wheel's sideways sliding. Gravity, slopes and load
        transfer stay Bullet's; sliding down a cross slope appears once the side force saturates.
        """
        spec, cfg, cid = self.robot, self.config, self.cid
        (cx, cy, cz), orientation = pybullet.getBasePositionAndOrientation(self.robot_id, physicsClientId=cid)
        (vx, vy, vz), (wx, wy, wz) = pybullet.getBaseVelocity(self.robot_id, physicsClientId=cid)
        # Rotation matrix rows of the base orientation (body -> world columns), written out: this loop runs
        # for every contact at 240 Hz and dominates the simulator's cost.
        qx, qy, qz, qw = orientation
        r00, r01, r02 = 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)
        r10, r11, r12 = 2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)
        r20, r21, r22 = 2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)
        fx0, fy0, fz0 = r00, r10, r20                     # the robot's forward axis in the world
        stiffness = self.friction / cfg.slip_velocity      # (N per N of load) per m/s of slip
        max_drive = spec.max_wheel_torque / spec.wheel_radius
        ox, oy, oz = self._com_in_base
        near = (spec.wheel_radius + 0.02) ** 2
        friction = self.friction
        left_track, right_track = left * spec.wheel_radius, right * spec.wheel_radius
        for contact in pybullet.getContactPoints(self.robot_id, self.terrain_id, physicsClientId=cid):
            load = contact[9]
            if load <= 0.0:
                continue
            (px, py, pz), (nx, ny, nz) = contact[6], contact[7]   # on the terrain; normal towards the robot
            rx, ry, rz = px - cx, py - cy, pz - cz
            # Which wheel: the contact lies one radius from its centre (base_link frame); else it is the chassis.
            bx = r00 * rx + r10 * ry + r20 * rz + ox
            by = r01 * rx + r11 * ry + r21 * rz + oy
            bz = r02 * rx + r12 * ry + r22 * rz + oz
            track = None
            for side, wheel_x, wheel_y in self._wheels:
                if (bx - wheel_x) ** 2 + (by - wheel_y) ** 2 + bz * bz <= near:
                    track = left_track if side > 0 else right_track
                    break
            # Contact axes: the forward axis projected on the ground plane, and normal x ahead.
            d = fx0 * nx + fy0 * ny + fz0 * nz
            ax, ay, az = fx0 - d * nx, fy0 - d * ny, fz0 - d * nz
            norm = math.sqrt(ax * ax + ay * ay + az * az) or 1.0
            ax, ay, az = ax / norm, ay / norm, az / norm
            sx, sy, sz = ny * az - nz * ay, nz * ax - nx * az, nx * ay - ny * ax
            # Velocity of the robot's material point at the contact: v + omega x r.
            ux, uy, uz = vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx
            limit = friction * load
            f_long = stiffness * load * ((track or 0.0) - (ux * ax + uy * ay + uz * az))
            f_long = -limit if f_long < -limit else (limit if f_long > limit else f_long)
            if track is not None:
                f_long = -max_drive if f_long < -max_drive else (max_drive if f_long > max_drive else f_long)
            f_side = -stiffness * load * (ux * sx + uy * sy + uz * sz)
            f_side = -limit if f_side < -limit else (limit if f_side > limit else f_side)
            pybullet.applyExternalForce(self.robot_id, -1, (f_long * ax + f_side * sx, f_long * ay + f_side * sy,
                                                            f_long * az + f_side * sz), (px, py, pz),
                                        pybullet.WORLD_FRAME, physicsClientId=cid)

    def step(self, count: int = 1) -> None:
        """Advance ``count`` physics steps."""
        for _ in range(count):
            left, right = self.drive.wheel_speeds(self.time, self.dt)
            self._apply_wheels(left, right)
            pybullet.stepSimulation(physicsClientId=self.cid)
            # Wheel odometry sees the commanded track speeds (the encoders of a velocity-controlled track),
            # so it drifts with every slip, as the real one does.
            self.odometry.update(left, right, self.dt)
            self.steps += 1
            self.time = self.steps * self.dt
            if self.config.gui and self.steps % GUI_CAMERA_STEPS == 0:
                self._follow_with_camera()

    def _follow_with_camera(self) -> None:
        """The window's camera behind and above the robot (the window only; the physics does not see it)."""
        (x, y, z), q = self.pose()
        yaw = math.degrees(math.atan2(2.0 * (q[3] * q[2] + q[0] * q[1]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2])))
        pybullet.resetDebugVisualizerCamera(cameraDistance=4.0, cameraYaw=yaw - 90.0 - 35.0, cameraPitch=-30.0,
                                            cameraTargetPosition=[x, y, z], physicsClientId=self.cid)

    # -- state ---------------------------------------------------------------------------------------------
    def pose(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float, float]]:
        """base_link position (m) and orientation (x, y, z, w) in the world."""
        com, orientation = pybullet.getBasePositionAndOrientation(self.robot_id, physicsClientId=self.cid)
        offset = rotate(tuple(orientation), self._com_in_base)
        return (com[0] - offset[0], com[1] - offset[1], com[2] - offset[2]), tuple(orientation)

    def position(self) -> Tuple[float, float, float]:
        """base_link position in the world, m."""
        return self.pose()[0]

    def orientation(self) -> Tuple[float, float, float, float]:
        """base_link orientation in the world, quaternion (x, y, z, w)."""
        return self.pose()[1]

    def yaw(self) -> float:
        return yaw_from_quaternion(*self.orientation())

    def on_terrain(self) -> bool:
        """Whether base_link is still over the map. A heightfield ends at the map's edge and the robot falls
        off it; the flat world's plane has no edge."""
        if self._flat:
            return True
        x, y, _ = self.position()
        return self.terrain.contains(x, y)

    def velocity(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float]]:
        """(linear, angular) velocity of the base (at its centre of mass) in the world frame, m/s and rad/s."""
        linear, angular = pybullet.getBaseVelocity(self.robot_id, physicsClientId=self.cid)
        return tuple(linear), tuple(angular)

    def imu(self) -> ImuReading:
        """An IMU reading now (call it at the IMU's publish rate: rates are means over the last period)."""
        orientation = pybullet.getBasePositionAndOrientation(self.robot_id, physicsClientId=self.cid)[1]
        linear, angular = self.velocity()
        # imu_link is mounted on base_link without rotation: its velocity is the COM's plus omega x lever arm.
        lever = rotate(tuple(orientation), tuple(i - m for i, m in zip(self.robot.imu_xyz, self._com_in_base)))
        velocity = (linear[0] + angular[1] * lever[2] - angular[2] * lever[1],
                    linear[1] + angular[2] * lever[0] - angular[0] * lever[2],
                    linear[2] + angular[0] * lever[1] - angular[1] * lever[0])
        return self.imu_model.measure(self.time, tuple(orientation), velocity)

    def close(self) -> None:
        if self.client is not None:
            self.client.disconnect()
            self.client = None


def flat_turn_rate(robot: str, linear: float, angular: float, seconds: float = 6.0) -> float:
    """Achieved mean yaw rate (rad/s) on flat ground for a command, measured over the last half of the run."""
    config = SimConfig(world="empty", robot=robot, disturbance=TrackDisturbance(0.0, 0.0, 0.0),
                       imu_noise=ImuNoise(0, 0, 0, 0, 0, 0, 0))
    sim = Simulation(config)
    try:
        rate = config.physics_rate
        half = int(seconds * rate / 2)
        yaw0 = None
        total = 0.0
        for k in range(2 * half):
            sim.set_cmd_vel(linear, angular)
            before = sim.yaw()
            sim.step()
            if k >= half:
                if yaw0 is None:
                    yaw0 = before
                total += shortest_angular_distance(before, sim.yaw())
        return total / (half / rate)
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
            sim.step(24)   # 0.1 s, well inside the drive's cmd_vel timeout
        return sim.position()[1]
    finally:
        sim.close()


# The thesis's Teleop drift on location 1 (Table 6: y final after about 50 m, the Turtlebot), m, by speed m/s:
# the only cells the Turtlebot's track bias is fitted to.
TABLE6_TELEOP = {0.11: 10.07538, 0.15: 7.013503, 0.25: 3.650052}
FIT_SEEDS = (0, 1, 2)


def fit_track_bias(robot: str = "turtlebot3", probe: float = 1e-3) -> float:
    """The extra track bias (rad/s) that puts ``robot``'s Teleop drift, over FIT_SEEDS, closest to Table 6 in least
    squares: drift is linear in the bias over this range, so two runs per cell (none and ``probe``) give it."""
    slopes, offsets, targets = [], [], []
    for speed, thesis in TABLE6_TELEOP.items():
        plain = sum(teleop_drift(speed, seed, robot=robot) for seed in FIT_SEEDS) / len(FIT_SEEDS)
        biased = sum(teleop_drift(speed, seed, robot=robot, yaw_rate_bias=probe) for seed in FIT_SEEDS) / len(FIT_SEEDS)
        slopes.append((biased - plain) / probe)
        offsets.append(plain)
        targets.append(thesis)
    return sum(k * (t - d) for k, t, d in zip(slopes, targets, offsets)) / sum(k * k for k in slopes)


def main(argv: Optional[List[str]] = None) -> None:
    """``python -m dynamic_drive.simulation.world``: commanded vs achieved yaw rate on flat ground, and the
    Teleop drift after 50 m (docs/simulator.md); ``--fit-turtlebot3`` fits the Turtlebot's track bias."""
    args = argparse.ArgumentParser(description=main.__doc__).parse_known_args(argv)[1]
    if "--fit-turtlebot3" in args:
        extra = fit_track_bias()
        print("turtlebot3 track_bias: {:.4g} rad/s (robots.TURTLEBOT3_TRACK_BIAS + {:.4g})".format(
            ROBOTS["turtlebot3"].track_bias + extra, extra))
        return
    print("| robot | cmd linear m/s | cmd angular rad/s | achieved rad/s | ratio |")
    print("|---|---|---|---|---|")
    for robot in ROBOTS:
        for linear, angular in ((0.0, 0.5), (0.5, 0.5), (0.5, 0.1), (0.5, 0.02), (1.0, -0.3)):
            linear, angular = min(linear, ROBOTS[robot].max_linear), min(angular, ROBOTS[robot].max_angular)
            achieved = flat_turn_rate(robot, linear, angular)
            print("| {} | {} | {} | {:.4f} | {:.2f} |".format(robot, linear, angular, achieved, achieved / angular))
    print("\n| speed m/s | Turtlebot Teleop drift after 50 m, m (seeds {}) | mean | thesis Table 6 |".format(
        ", ".join(str(seed) for seed in FIT_SEEDS)))
    print("|---|---|---|---|")
    for speed, thesis in TABLE6_TELEOP.items():
        drifts = [teleop_drift(speed, seed) for seed in FIT_SEEDS]
        print("| {} | {} | {:.2f} | {:.2f} |".format(speed, ", ".join("{:.2f}".format(d) for d in drifts),
                                                    sum(drifts) / len(drifts), thesis))


if __name__ == "__main__":
    main()
