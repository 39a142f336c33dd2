"""The robot and its terrain in pybullet (Bullet's own contacts on the descriptions' wheel cylinders, or on a tracked
robot's belts). ROS-free.

One of the simulator's two physics engines (:mod:`dynamic_drive.simulation.engines`); the other is ODE's,
:mod:`dynamic_drive.simulation.ode_physics`.
"""
import contextlib
import ctypes
import math
import os
import sys
from typing import List, Optional, Sequence, Tuple

import pybullet
from pybullet_utils import bullet_client

from dynamic_drive.geometry import GRAVITY, Quat, quat_conjugate, quat_multiply, rotate
from dynamic_drive.simulation.physics import GROUND, OUT_OF_THE_WAY, BaseState, Vector
from dynamic_drive.simulation.robots import RobotSpec, urdf_path
from dynamic_drive.simulation.terrain import Terrain

RAY_START = 1000.0   # m above (below) the ground at which the ground-finding rays start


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


def _against_ground(mu: float) -> float:
    """The friction coefficient to give a robot's collision so that Bullet's product with the ground's is the
    lower of the two (ODE's and Gazebo's rule)."""
    return min(mu, GROUND.mu) / GROUND.mu


class BulletRobot:
    """``spec`` on ``terrain`` in a pybullet world stepped at ``step_size`` s with ``iterations`` solver
    iterations; the robot waits out of the way until :meth:`place` puts it down."""

    def __init__(self, terrain: Terrain, spec: RobotSpec, friction: float, step_size: float, iterations: int,
                 contact_threshold: float, gui: bool) -> None:
        self.terrain, self.spec, self.gui = terrain, spec, gui
        self._flat = terrain.is_flat
        with _quiet_stdout():
            self.client = bullet_client.BulletClient(connection_mode=pybullet.GUI if gui else pybullet.DIRECT)
        c = self.client
        self.cid = c._client   # hot paths call pybullet directly: BulletClient's __getattr__ is slow per call
        if gui:
            c.configureDebugVisualizer(c.COV_ENABLE_GUI, 0)   # the 3D view alone, without pybullet's side panels
        c.resetSimulation()
        # ODE's friction pyramid (each tangent direction limited to mu x N on its own), not Bullet's cone.
        c.setPhysicsEngineParameter(fixedTimeStep=step_size, numSubSteps=1, numSolverIterations=iterations,
                                    deterministicOverlappingPairs=1, contactBreakingThreshold=contact_threshold,
                                    enableConeFriction=0)
        c.setGravity(0.0, 0.0, -GRAVITY)
        self._make_terrain()
        self._make_robot(friction)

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
            visual = (c.createVisualShape(c.GEOM_MESH, vertices=vertices, indices=indices) if self.gui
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
            visual = -1 if self.gui else c.createVisualShape(c.GEOM_SPHERE, radius=0.001, rgbaColor=[0, 0, 0, 0])
        self.terrain_id = c.createMultiBody(0, shape, baseVisualShapeIndex=visual, basePosition=position)
        # The ground's surface (physics.GROUND). Bullet multiplies the two bodies' friction (with the ground's 1:
        # the wheel's, as ODE's min), puts the stiffnesses in series and adds the dampings, as Gazebo's
        # ODEPhysics combines kp and kd.
        c.changeDynamics(self.terrain_id, -1, lateralFriction=GROUND.mu, contactStiffness=GROUND.kp,
                         contactDamping=GROUND.kd, restitution=0.0)
        if self.gui and not self._flat:
            c.changeVisualShape(self.terrain_id, -1, rgbaColor=[0.45, 0.6, 0.3, 1.0])

    def _make_robot(self, friction: float) -> None:
        c, spec = self.client, self.spec
        # The IMU's link stays a link of its own on its fixed joint: pybullet's URDF_MERGE_FIXED_LINKS puts the
        # merged base's centre of mass at base_link's origin, losing the description's inertial origin (the
        # Husky's 8.5 cm to the right and 2.9 cm up; test_bullet_physics checks it is kept).
        with _quiet_stdout():
            self.robot_id = c.loadURDF(urdf_path(spec.name), [0.0, 0.0, OUT_OF_THE_WAY], [0, 0, 0, 1],
                                       flags=c.URDF_USE_INERTIA_FROM_FILE | c.URDF_USE_IMPLICIT_CYLINDER)
        # Bullet multiplies the two surfaces' friction; ODE (and Gazebo) take the lower: the robot's side is given
        # the ratio that makes the product the lower of the two, against the ground's GROUND.mu.
        c.changeDynamics(self.robot_id, -1, lateralFriction=_against_ground(spec.base_friction),
                         contactStiffness=spec.base_kp,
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
            c.changeDynamics(self.robot_id, joint, lateralFriction=_against_ground(friction),
                             contactStiffness=spec.wheel_kp,
                             contactDamping=spec.wheel_kd, rollingFriction=0.0, spinningFriction=0.0,
                             linearDamping=0.0, angularDamping=0.0, jointDamping=0.0, restitution=0.0)
            # No joint friction motor: pybullet's default velocity motor on every joint would brake the wheel.
            c.setJointMotorControl2(self.robot_id, joint, c.VELOCITY_CONTROL, targetVelocity=0.0, force=0.0)
        # gazebo_ros_control's fmax for a joint without <limit>: unlimited. Bullet needs a bound on the motor's
        # impulse: far above anything the ground can take (the whole robot's weight at the wheel's rim, x100).
        torque = spec.max_wheel_torque
        self._max_torque = (torque if math.isfinite(torque)
                            else 100.0 * spec.total_mass * GRAVITY * spec.wheel_radius)
        # A track is a belt link on a prismatic joint along base_link's x: its motor slides the belt backwards
        # under the robot at the track's speed, the contacts' friction holds the belt to the ground, and so the
        # robot drives forward on it, as Gazebo's tracked-vehicle plugins move a track's contact surface. After
        # every step the belt is put back under the robot at the same sliding speed: the patch never moves
        # along the robot. The motor's bound is the wheel's torque at the sprocket's radius.
        self._belts = spec.track is not None
        self._belt_force = self._max_torque / spec.wheel_radius
        self._wheel_command: Optional[Tuple[float, float]] = None
        # pybullet reports the base's inertial frame: at its centre of mass (the description's inertial origin)
        # and turned onto the inertia's principal axes (pybullet keeps only a diagonal inertia). base_link is
        # that frame less both.
        inertial = c.getDynamicsInfo(self.robot_id, -1)
        self.com_in_base: Vector = tuple(inertial[3])
        self._principal: Quat = tuple(inertial[4])   # the principal axes in base_link

    # -- placing ---------------------------------------------------------------------------------------------
    def ground_heights(self, points: Sequence[Tuple[float, float]], from_above: bool) -> List[Optional[float]]:
        """Where a vertical ray through each (x, y) first meets the terrain (m), cast down from RAY_START
        (``from_above``) or up from -RAY_START; None where it meets something else or nothing. The robot is
        moved out of the rays' way first (:meth:`place` puts it back)."""
        c = self.client
        c.resetBasePositionAndOrientation(self.robot_id, [0.0, 0.0, OUT_OF_THE_WAY], [0, 0, 0, 1])
        start, end = (RAY_START, -RAY_START) if from_above else (-RAY_START, RAY_START)
        hits = c.rayTestBatch([(x, y, start) for x, y in points], [(x, y, end) for x, y in points])
        return [hit[3][2] if hit[0] == self.terrain_id else None for hit in hits]

    def place(self, base_position: Vector, roll: float, pitch: float, yaw: float) -> None:
        """base_link at ``base_position`` (m) turned by roll, pitch, yaw (rad), at rest, its wheels too."""
        c = self.client
        orientation = tuple(c.getQuaternionFromEuler([roll, pitch, yaw]))
        com = rotate(orientation, self.com_in_base)
        c.resetBasePositionAndOrientation(self.robot_id, [p + o for p, o in zip(base_position, com)],
                                          quat_multiply(orientation, self._principal))
        c.resetBaseVelocity(self.robot_id, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        for joint in self._joints:
            c.resetJointState(self.robot_id, joint, 0.0, 0.0)

    # -- stepping --------------------------------------------------------------------------------------------
    def set_wheel_speeds(self, left: float, right: float) -> None:
        """Each side's wheel joints driven at ``left``/``right`` rad/s, as gazebo_ros_control's velocity interface
        (ODE's joint motor with ``fmax``) does: a constraint that holds the joint's speed while the torque it
        needs stays within the robot's limit. The wheels' grip is Bullet's own contact friction."""
        if self._wheel_command == (left, right):
            return   # pybullet keeps the motors' targets: most steps change nothing
        self._wheel_command = (left, right)
        count = len(self._left)
        if self._belts:   # the belt slides backwards at the track's surface speed, m/s
            radius = self.spec.wheel_radius
            targets, force = [-left * radius] * count + [-right * radius] * count, self._belt_force
        else:
            targets, force = [left] * count + [right] * count, self._max_torque
        pybullet.setJointMotorControlArray(self.robot_id, self._joints, pybullet.VELOCITY_CONTROL,
                                           targetVelocities=targets, forces=[force] * len(self._joints),
                                           physicsClientId=self.cid)

    def wheel_speeds(self) -> Tuple[float, float]:
        """The measured mean joint speed of each side's wheels, (left, right) rad/s (the encoders)."""
        states = pybullet.getJointStates(self.robot_id, self._joints, physicsClientId=self.cid)
        count = len(self._left)
        left = sum(state[1] for state in states[:count]) / count
        right = sum(state[1] for state in states[count:]) / count
        if self._belts:   # the sprocket turns forward as the belt slides backwards under the robot
            return -left / self.spec.wheel_radius, -right / self.spec.wheel_radius
        return left, right

    def step(self) -> None:
        pybullet.stepSimulation(physicsClientId=self.cid)
        if self._belts:
            for joint, state in zip(self._joints, pybullet.getJointStates(self.robot_id, self._joints,
                                                                          physicsClientId=self.cid)):
                pybullet.resetJointState(self.robot_id, joint, 0.0, state[1], physicsClientId=self.cid)

    def base_state(self) -> BaseState:
        com, principal = pybullet.getBasePositionAndOrientation(self.robot_id, physicsClientId=self.cid)
        linear, angular = pybullet.getBaseVelocity(self.robot_id, physicsClientId=self.cid)
        orientation = quat_multiply(tuple(principal), quat_conjugate(self._principal))   # base_link's
        return tuple(com), orientation, tuple(linear), tuple(angular)

    def deepest_penetration(self) -> float:
        distances = [point[8] for point in pybullet.getContactPoints(self.robot_id, self.terrain_id,
                                                                     physicsClientId=self.cid)]
        return max([0.0] + [-distance for distance in distances])

    def show(self, position: Vector, yaw: float) -> None:
        """The window's camera behind and above ``position`` looking along ``yaw`` (the window only)."""
        pybullet.resetDebugVisualizerCamera(cameraDistance=4.0, cameraYaw=math.degrees(yaw) - 90.0 - 35.0,
                                            cameraPitch=-30.0, cameraTargetPosition=list(position),
                                            physicsClientId=self.cid)

    def close(self) -> None:
        if self.client is not None:
            self.client.disconnect()
            self.client = None
