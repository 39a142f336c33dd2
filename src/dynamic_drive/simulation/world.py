"""The pybullet world: a heightfield terrain (a plane if flat), a skid-steered robot, its drive and sensors. ROS-free.

Sim time starts at 0 when the robot has settled at its start pose and advances by ``1 / physics_rate`` per
:meth:`Simulation.step`. Nothing here reads a wall clock; the same config and seed give the same run.
"""
import contextlib
import ctypes
import dataclasses
import math
import os
import sys
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np
import pybullet
from angles import shortest_angular_distance
from pybullet_utils import bullet_client

from dynamic_drive.geometry import rotate, yaw_from_quaternion
from dynamic_drive.params import group, param
from dynamic_drive.simulation.drive import DiffDriveController, TrackDisturbance, WheelOdometry
from dynamic_drive.simulation.robots import ROBOTS, urdf_path
from dynamic_drive.simulation.sensors import GRAVITY, ImuModel, ImuNoise, ImuReading
from dynamic_drive.simulation.terrain import Location, Terrain, load_world

SETTLE_TIME = 1.0   # s of physics with the brakes on before t = 0, so the run does not start with a drop
SETTLE_ATTEMPTS = 4   # drops, each from a spawn pose corrected by the last landing, until at rest within:
SETTLE_TOLERANCE = (0.005, 5e-4)   # m, rad
MIN_PHYSICS_RATE = 50.0   # Hz
DROP_HEIGHT = 0.02   # m above the ground at which the robot is put before it lands
OUT_OF_THE_WAY = 2000.0   # m: above the rays that find the ground (they start at 1000 m)
# The ground's contact surface: SDF's defaults (see Simulation._make_terrain).
GROUND_MU, GROUND_KP, GROUND_KD = 1.0, 1e12, 1.0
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
    physics_rate: float = param(0.0, "physics steps per sim second, Hz; 0 = the world's own (its Gazebo world's "
                                     "step: inspection 500, agriculture and empty 1000)", 0.0, 5000.0)
    seed: int = param(0, "seed of every noise and disturbance", 0, 2 ** 31 - 1)
    max_linear: float = param(0.0, "drive controller speed limit, m/s; 0 = the robot's own (Husky 1.0; the thesis "
                                   "drove it at up to 1.57)", 0.0, 5.0)
    cmd_timeout: float = param(0.0, "the drive stops when cmd_vel is older than this, s; 0 = the robot's own "
                                    "(Husky 0.25; the Turtlebot's never)", 0.0, 10.0)
    friction: float = param(0.0, "the wheels' friction coefficient (mu1 = mu2); 0 = the robot's own, from its "
                                 "description (Husky 1.0, Turtlebot 0.1)", 0.0, 3.0)
    # The worlds' Gazebo ran ODE quick's SOR at 50 iterations; Bullet's sequential impulses at 50 leave a
    # skid-steer's Teleop run far from where more iterations take it (docs/simulator.md, "Contact model").
    solver_iterations: int = param(200, "Bullet's constraint solver iterations per step", 1, 1000)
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
        self.solver_iterations = config.solver_iterations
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
        with _quiet_stdout():
            self.client = bullet_client.BulletClient(connection_mode=pybullet.GUI if config.gui else pybullet.DIRECT)
        c = self.client
        self.cid = c._client   # hot paths call pybullet directly: BulletClient's __getattr__ is slow per call
        if config.gui:
            c.configureDebugVisualizer(c.COV_ENABLE_GUI, 0)   # the 3D view alone, without pybullet's side panels
        c.resetSimulation()
        # ODE's friction pyramid (each tangent direction limited to mu x N on its own), not Bullet's cone.
        c.setPhysicsEngineParameter(fixedTimeStep=self.dt, numSubSteps=1, numSolverIterations=self.solver_iterations,
                                    deterministicOverlappingPairs=1, contactBreakingThreshold=config.contact_threshold,
                                    enableConeFriction=0)
        c.setGravity(0.0, 0.0, -GRAVITY)
        self.friction = config.friction or self.robot.friction
        self._make_terrain()
        self._make_robot()
        self.drive = DiffDriveController(self.robot, config.cmd_timeout or self.robot.cmd_timeout,
                                         config.max_linear or None, config.disturbance, seed=config.seed)
        imu_noise = self.robot.imu if config.imu_model == "robot" else config.imu_noise
        self.imu_model = ImuModel(imu_noise, seed=config.seed + 1)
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
        # The ground's surface: SDF's defaults (mu 1, kp 1e12 N/m, kd 1 N s/m; the Clearpath worlds' <surface>
        # sits inside a URDF <collision>, where Gazebo's URDF parser does not read it). Bullet multiplies the
        # two bodies' friction (with the ground's 1: the wheel's, as ODE's min), puts the stiffnesses in series
        # and adds the dampings, as Gazebo's ODEPhysics combines kp and kd.
        c.changeDynamics(self.terrain_id, -1, lateralFriction=GROUND_MU, contactStiffness=GROUND_KP,
                         contactDamping=GROUND_KD, restitution=0.0)
        if self.config.gui and not self._flat:
            c.changeVisualShape(self.terrain_id, -1, rgbaColor=[0.45, 0.6, 0.3, 1.0])

    def _ground_under_footprint(self, x: float, y: float, yaw: float) -> Tuple[float, float, float, float]:
        """The ground plane under the robot at pose (x m, y m, yaw rad), (height under its middle m, roll rad, pitch
        rad, the highest ground above that plane m),
        fitted to vertical rays at nine points of its footprint; ValueError, naming the location, when the pose
        is off the terrain or inside or on an obstacle: the nine tops are not one plane within a wheel radius
        (a wall, a step, a fence under the robot), or there is something more than OBSTACLE_HEIGHT above
        the lowest surface (a roof over it)."""
        c, loc, spec = self.client, self.location, self.robot
        half_x, half_y = spec.chassis_size[0] / 2.0, (spec.wheel_separation + spec.wheel_width) / 2.0
        cos_yaw, sin_yaw = math.cos(yaw), math.sin(yaw)
        offsets = [(dx, dy) for dx in (-half_x, 0.0, half_x) for dy in (-half_y, 0.0, half_y)]
        points = [(x + dx * cos_yaw - dy * sin_yaw, y + dx * sin_yaw + dy * cos_yaw) for dx, dy in offsets]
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
        # A mesh world's buildings and fences are obstacles; a heightmap is ground everywhere (a crest under the
        # belly is a test's start).
        if self.terrain.mesh is not None and (unevenness > spec.wheel_radius or overhead > OBSTACLE_HEIGHT):
            raise ValueError("{}: inside or on an obstacle (the surface under the robot is {:.2f} m off a plane, "
                             "and {:.2f} m above the lowest surface)".format(where, unevenness, overhead))
        along, across = float(plane[1]), float(plane[2])   # dz per m forward, per m to the left
        return float(plane[0]), math.atan(across), -math.atan(along), max(0.0, float((tops - design @ plane).max()))

    def _drop_pose(self, x: float, y: float, yaw: float) -> Tuple[Tuple[float, float, float],
                                                                  Tuple[float, float, float, float]]:
        """Where base_link is put before it lands at (x m, y m, yaw rad): DROP_HEIGHT above the ground, parallel to
        the ground under it (level, on a steep slope the uphill wheels would start inside it) and clear of its
        bumps."""
        spec = self.robot
        if not self._flat:
            ground, roll, pitch, bump = self._ground_under_footprint(x, y, yaw)
            # Lifted by the highest bump above the fitted plane too: a wheel started inside the ground is thrown
            # out of it at once (Bullet has no cap like ODE's max_vel on how fast it corrects a penetration).
            z = ground + spec.wheel_radius / (math.cos(roll) * math.cos(pitch)) + DROP_HEIGHT + bump
        else:
            roll = pitch = 0.0
            z = self.terrain.height_at(x, y) + spec.wheel_radius + DROP_HEIGHT
        return (x, y, z), tuple(self.client.getQuaternionFromEuler([roll, pitch, yaw]))

    def _make_robot(self) -> None:
        c, loc, spec = self.client, self.location, self.robot
        position, orientation = self._drop_pose(loc.x, loc.y, loc.yaw)
        # The IMU's fixed joint merges into the chassis; the wheels turn on their joints.
        with _quiet_stdout():
            self.robot_id = c.loadURDF(urdf_path(spec.name), position, orientation,
                                       flags=c.URDF_USE_INERTIA_FROM_FILE | c.URDF_MERGE_FIXED_LINKS)
        c.changeDynamics(self.robot_id, -1, lateralFriction=spec.base_friction, contactStiffness=spec.base_kp,
                         contactDamping=spec.base_kd, rollingFriction=0.0, spinningFriction=0.0, linearDamping=0.0,
                         angularDamping=0.0, restitution=0.0)
        joints = {c.getJointInfo(self.robot_id, j)[1].decode(): j for j in range(c.getNumJoints(self.robot_id))}
        missing = [name for name, _, _ in spec.wheels() if name not in joints]
        if missing:
            raise ValueError("robot {!r}: its URDF has no wheel joint {}".format(spec.name, ", ".join(missing)))
        self._left = [joints[name] for name, _, y in spec.wheels() if y > 0]
        self._right = [joints[name] for name, _, y in spec.wheels() if y < 0]
        self._joints = self._left + self._right
        for joint in self._joints:
            c.changeDynamics(self.robot_id, joint, lateralFriction=self.friction, contactStiffness=spec.wheel_kp,
                             contactDamping=spec.wheel_kd, rollingFriction=0.0, spinningFriction=0.0,
                             linearDamping=0.0, angularDamping=0.0, jointDamping=0.0, restitution=0.0)
            # No joint friction motor: pybullet's default velocity motor on every joint would brake the wheel.
            c.setJointMotorControl2(self.robot_id, joint, c.VELOCITY_CONTROL, targetVelocity=0.0, force=0.0)
        # gazebo_ros_control's fmax for a joint without <limit>: unlimited. Bullet needs a bound on the motor's
        # impulse: far above anything the ground can take (the whole robot's weight at the wheel's rim, x100).
        torque = spec.max_wheel_torque
        self._max_torque = (torque if math.isfinite(torque)
                            else 100.0 * spec.total_mass * GRAVITY * spec.wheel_radius)
        self._wheel_command: Optional[Tuple[float, float]] = None
        if self.config.gui:
            # Merged links keep one material for all their shapes (the wheels' black): the chassis box is
            # painted back in the URDF's yellow, for the window only.
            for index, shape in enumerate(c.getVisualShapeData(self.robot_id)):
                if shape[1] == -1 and shape[2] == c.GEOM_BOX:
                    c.changeVisualShape(self.robot_id, -1, shapeIndex=index, rgbaColor=[0.9, 0.75, 0.1, 1.0])
        # pybullet reports the base's centre of mass; base_link is offset from it by the inertial origin.
        self._com_in_base = tuple(c.getDynamicsInfo(self.robot_id, -1)[3])

    def _settle(self) -> None:
        """Drop the robot and let it come to rest with the brakes on (the wheels held at zero speed). Landing
        moves it a little; it is dropped again from a spawn pose corrected by what the landing did, until
        base_link's x, y and yaw at rest are the start pose's within SETTLE_TOLERANCE: the run starts from the
        table's pose, not from where a landing put it."""
        c, loc = self.client, self.location
        spawn = (loc.x, loc.y, loc.yaw)
        for attempt in range(SETTLE_ATTEMPTS):
            if attempt:
                # Out of the way of the ground-finding rays first.
                c.resetBasePositionAndOrientation(self.robot_id, [spawn[0], spawn[1], OUT_OF_THE_WAY], [0, 0, 0, 1])
                position, orientation = self._drop_pose(*spawn)
                com = rotate(orientation, self._com_in_base)
                c.resetBasePositionAndOrientation(self.robot_id, [p + o for p, o in zip(position, com)], orientation)
                c.resetBaseVelocity(self.robot_id, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
                for joint in self._joints:
                    c.resetJointState(self.robot_id, joint, 0.0, 0.0)
            for _ in range(int(round(SETTLE_TIME / self.dt))):
                self._drive_wheels(0.0, 0.0)
                c.stepSimulation()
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

    def _drive_wheels(self, left: float, right: float) -> None:
        """Each side's wheel joints driven at ``left``/``right`` rad/s, as gazebo_ros_control's velocity interface
        (ODE's joint motor with ``fmax``) does: a constraint that holds the joint's speed while the torque it
        needs stays within the robot's limit. The wheels' grip is Bullet's own contact friction."""
        if self._wheel_command == (left, right):
            return   # pybullet keeps the motors' targets: most steps change nothing
        self._wheel_command = (left, right)
        count = len(self._left)
        pybullet.setJointMotorControlArray(self.robot_id, self._joints, pybullet.VELOCITY_CONTROL,
                                           targetVelocities=[left] * count + [right] * count,
                                           forces=[self._max_torque] * len(self._joints), physicsClientId=self.cid)

    def wheel_speeds(self) -> Tuple[float, float]:
        """The measured mean joint speed of each side's wheels, (left, right) rad/s (the encoders)."""
        states = pybullet.getJointStates(self.robot_id, self._joints, physicsClientId=self.cid)
        count = len(self._left)
        left = sum(state[1] for state in states[:count]) / count
        right = sum(state[1] for state in states[count:]) / count
        return left, right

    def step(self, count: int = 1) -> None:
        """Advance ``count`` physics steps."""
        for _ in range(count):
            left, right = self.drive.wheel_speeds(self.time, self.dt)
            self._drive_wheels(left, right)
            pybullet.stepSimulation(physicsClientId=self.cid)
            # Wheel odometry from the joints' measured speeds, as diff_drive_controller's: it drifts with
            # every slip, as the real one does.
            self.odometry.update(*self.wheel_speeds(), self.dt)
            self.steps += 1
            self.time = self.steps * self.dt
            if self.config.gui and self.steps % max(1, int(round(GUI_CAMERA_PERIOD / self.dt))) == 0:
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
