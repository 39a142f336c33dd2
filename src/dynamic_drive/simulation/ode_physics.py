"""A robot on a static terrain in the Open Dynamics Engine, built and stepped as Gazebo classic's ODEPhysics
builds and steps the thesis's robots. ROS-free.

What Gazebo does, and so this does (gazebo/physics/ode/ODEPhysics.cc, ODELink.cc, its ODE's joints/contact.cpp):

* quick step with the world's iterations and SOR factor, global ERP 0.2 and CFM 0 (SDF's defaults);
* per colliding pair at most ``max_contacts`` (20) contact joints: the first 19 ODE returns and the deepest of
  the rest;
* each contact: mu and mu2 the lower of the two surfaces', the friction pyramid (``dContactApprox1``: each
  direction bounded by mu x the normal force on its own), soft ERP and CFM from the surfaces' kp in series and
  kd added: ``erp = dt kp / (dt kp + kd)``, ``cfm = 1 / (dt kp + kd)``; no bounce (restitution 0), no slip;
* ``fdir1``, where the robot's description sets one (both robots' wheels: "1 0 0"), rotated by the
  collision's world pose and handed to ODE as it is: the wheel link turns with the wheel, so the first friction
  direction turns with it, and ODE takes the second as normal x fdir1 without normalising it;
* the contact's correcting speed capped at the body's ``max_vel`` (SDF's 0.01 m/s unless the description sets
  one) and its penetration allowance the body's ``min_depth``; Debian's ODE 0.16 has these per world, not per
  body: a robot is the only moving thing here, so its wheels' values are the world's;
* a wheel joint driven at its commanded velocity through ODE's hinge motor, its force bounded by ``fmax``;
* a track (SimpleTrackedVehiclePlugin's way) a collision fixed to the chassis whose contacts move: each
  contact's first friction direction is the belt's, tangent to the track in the robot's x-z plane, and its
  surface moves along it at the track's speed (``dContactMotion1``), so that the belt, not a wheel, pushes
  the robot along.

Everything is in the world frame (m, rad, s); quaternions are (x, y, z, w) at this module's interface and ODE's
(w, x, y, z) inside it.
"""
import ctypes
import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from dynamic_drive.geometry import GRAVITY, quat_from_euler, rotate
from dynamic_drive.simulation import ode_api as api
from dynamic_drive.simulation.physics import GROUND, BaseState, Quaternion, Surface, Vector
from dynamic_drive.simulation.robots import RobotSpec, chassis_com, chassis_inertia, track_points, wheel_inertia
from dynamic_drive.simulation.terrain import Terrain, grid_mesh

MAX_CONTACTS = 20          # SDF's <max_contacts>, per colliding pair
MAX_COLLIDE_RETURNS = 250  # what ODEPhysics asks dCollide for before it keeps the best MAX_CONTACTS
FRESH_PROCESS_SEED = 0   # ODE's random seed when a process starts (ode/src/misc.cpp)
GLOBAL_ERP, GLOBAL_CFM = 0.2, 0.0   # SDF's <constraints> defaults
RAY_NUDGES = (0.0, 1e-5, -1e-5)   # m: where a ray that met nothing is tried again, beside its x and y
RAY_MARGIN = 10.0          # m above the terrain's top (below its bottom) at which the ground-finding rays start
CONTACT_MODE = (api.CONTACT_BOUNCE | api.CONTACT_MU2 | api.CONTACT_SOFT_ERP | api.CONTACT_SOFT_CFM
                | api.CONTACT_APPROX1 | api.CONTACT_SLIP1 | api.CONTACT_SLIP2)   # ODEPhysics::Collide's
# A belt contact whose normal is within ~25 degrees of the robot's y axis touches the track's side, not its belt.
BELT_MIN_TANGENT = 0.4
CYLINDER_ALONG_Y = (math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))   # a URDF wheel's collision origin rpy (pi/2, 0, 0)


def _to_ode(q: Quaternion) -> ctypes.Array:
    x, y, z, w = q
    return api.QUATERNION(w, x, y, z)


def contact_surface(robot: Surface, ground: Surface, step_size: float) -> Tuple[float, float, float, float]:
    """(mu, mu2, soft ERP, soft CFM) of a contact between two surfaces, as ODEPhysics::Collide makes them: the
    lower of each friction coefficient, the stiffnesses in series and the dampings added, turned into ERP and CFM
    for a step of ``step_size`` s."""
    kp = 1.0 / (1.0 / robot.kp + 1.0 / ground.kp)
    kd = robot.kd + ground.kd
    return (min(robot.mu, ground.mu), min(robot.mu2, ground.mu2), step_size * kp / (step_size * kp + kd),
            1.0 / (step_size * kp + kd))


def kept_contacts(depths: Sequence[float], most: int = MAX_CONTACTS) -> List[int]:
    """Which of a pair's contacts (their penetration depths, m, in the order the collider gave them) become
    contact joints, as ODEPhysics::Collide keeps them: the first ``most`` - 1, and the deepest of the rest."""
    kept = list(range(min(len(depths), most)))
    deepest = depths[most - 1] if len(depths) > most else 0.0
    for i in range(most, len(depths)):
        if depths[i] > deepest:
            deepest = depths[i]
            kept[-1] = i
    return kept


class _Geom:
    """A robot collision: its ODE geom, its body, its contacts' parameters with the ground and its fdir1."""

    __slots__ = ("belt", "body", "cfm", "erp", "fdir1", "geom", "mu", "mu2")

    def __init__(self, geom: int, body: int, surface: Surface, step_size: float, belt: Optional[int]) -> None:
        self.geom, self.body, self.fdir1, self.belt = geom, body, surface.fdir1, belt   # belt: 0 left, 1 right
        self.mu, self.mu2, self.erp, self.cfm = contact_surface(surface, GROUND, step_size)


class OdeRobot:
    """One robot (a chassis body, wheel bodies on hinges) on one static triangle mesh, or on the plane z =
    ``plane_height`` when ``triangles`` (vertices (n, 3) m, indices (m, 3)) is None. Assembled by
    :func:`build_robot`; the chassis is the first body added."""

    def __init__(self, triangles: Optional[Tuple[np.ndarray, np.ndarray]], plane_height: float, step_size: float,
                 iterations: int, sor: float, max_vel: float, min_depth: float) -> None:
        self.lib = lib = api.library()
        self.dt = step_size
        # The quick step reorders its constraints by ODE's one process-wide random generator: each world starts it
        # where a fresh process does, so that a simulation is the same whichever simulations ran before it in the
        # process (the campaign's runs, each a process of its own, are unchanged by this).
        lib.dRandSetSeed(FRESH_PROCESS_SEED)
        self.world = lib.dWorldCreate()
        lib.dWorldSetGravity(self.world, 0.0, 0.0, -GRAVITY)
        lib.dWorldSetERP(self.world, GLOBAL_ERP)
        lib.dWorldSetCFM(self.world, GLOBAL_CFM)
        lib.dWorldSetQuickStepNumIterations(self.world, iterations)
        lib.dWorldSetQuickStepW(self.world, sor)
        lib.dWorldSetContactMaxCorrectingVel(self.world, max_vel)
        lib.dWorldSetContactSurfaceLayer(self.world, min_depth)
        self.contacts = lib.dJointGroupCreate(0)
        self._mesh_data = None
        if triangles is None:
            self.terrain = lib.dCreatePlane(None, 0.0, 0.0, 1.0, plane_height)
            bottom = top = plane_height
        else:
            vertices, indices = triangles
            # ODE keeps pointers into these arrays: they live as long as the geom.
            self._vertices = np.ascontiguousarray(vertices, dtype=np.float64)
            self._indices = np.ascontiguousarray(indices, dtype=np.uint32)
            self._mesh_data = lib.dGeomTriMeshDataCreate()
            lib.dGeomTriMeshDataBuildDouble(self._mesh_data, self._vertices.ctypes.data, 3 * 8, len(self._vertices),
                                            self._indices.ctypes.data, self._indices.size, 3 * 4)
            self.terrain = lib.dCreateTriMesh(None, self._mesh_data, None, None, None)
            bottom, top = float(self._vertices[:, 2].min()), float(self._vertices[:, 2].max())
        # Rays start just above the terrain: ODE's triangle collider works in single precision, which from
        # 1000 m up would put the ground 1e-4 m off.
        self._ray_top = top + RAY_MARGIN
        self._ray = lib.dCreateRay(None, top - bottom + 2.0 * RAY_MARGIN)
        self._hits = (api.ContactGeom * MAX_COLLIDE_RETURNS)()
        self._contact = api.Contact()   # ctypes zeroes it: bounce, bounce_vel, slip1 and slip2 stay 0
        self._geoms: List[_Geom] = []
        self._offsets: List[Tuple[int, Vector]] = []   # (body, its origin in the chassis body's frame)
        self._hinges: List[Tuple[int, Vector]] = []     # (joint, its axis in the chassis body's frame)
        self._left: List[int] = []    # indices into _hinges
        self._right: List[int] = []
        self._belt_speeds = [0.0, 0.0]   # m/s, the left and the right track's surface
        self._sprocket_radius = 0.0      # m: a track's speed is its sprocket's rad/s x this
        self.chassis: Optional[int] = None
        self.com_in_base: Vector = (0.0, 0.0, 0.0)
        self._deepest = 0.0

    # -- construction ---------------------------------------------------------------------------------------
    def add_body(self, mass: float, inertia: Tuple[float, float, float, float, float, float],
                 origin_in_chassis: Vector) -> int:
        """A body with its centre of mass at its origin, ``inertia`` (ixx, ixy, ixz, iyy, iyz, izz, kg m^2) about
        it in its own axes, at ``origin_in_chassis`` in the chassis body's frame (the first body added is the
        chassis)."""
        lib = self.lib
        body = lib.dBodyCreate(self.world)
        ixx, ixy, ixz, iyy, iyz, izz = inertia
        mass_of = api.Mass()
        lib.dMassSetParameters(ctypes.byref(mass_of), mass, 0.0, 0.0, 0.0, ixx, iyy, izz, ixy, ixz, iyz)
        lib.dBodySetMass(body, ctypes.byref(mass_of))
        if self.chassis is None:
            self.chassis = body
        self._offsets.append((body, origin_in_chassis))
        return body

    def add_box(self, body: int, size: Vector, offset: Vector, surface: Surface) -> None:
        self._attach(self.lib.dCreateBox(None, *size), body, offset, None, surface)

    def add_sphere(self, body: int, radius: float, offset: Vector, surface: Surface,
                   belt: Optional[int] = None) -> None:
        """A sphere at ``offset`` in the body; ``belt`` 0 or 1: part of the left or the right track's belt."""
        self._attach(self.lib.dCreateSphere(None, radius), body, offset, None, surface, belt)

    def add_tracks(self, sprocket_radius: float) -> None:
        """The robot drives on tracks (:meth:`add_sphere` with ``belt``) whose sprockets have this radius, m."""
        self._sprocket_radius = sprocket_radius

    def add_cylinder(self, body: int, radius: float, length: float, rotation: Quaternion, surface: Surface) -> None:
        """A cylinder (its axis its own z) at the body's origin, turned by ``rotation`` in the body."""
        self._attach(self.lib.dCreateCylinder(None, radius, length), body, (0.0, 0.0, 0.0), rotation, surface)

    def _attach(self, geom: int, body: int, offset: Vector, rotation: Optional[Quaternion],
                surface: Surface, belt: Optional[int] = None) -> None:
        lib = self.lib
        lib.dGeomSetBody(geom, body)
        lib.dGeomSetOffsetPosition(geom, *offset)
        if rotation is not None:
            lib.dGeomSetOffsetQuaternion(geom, _to_ode(rotation))
        self._geoms.append(_Geom(geom, body, surface, self.dt, belt))

    def add_wheel_hinge(self, body: int, axis_in_chassis: Vector, fmax: float, left: bool) -> None:
        """``body`` on a hinge to the chassis through its origin about ``axis_in_chassis``, with a velocity motor
        bounded by ``fmax`` (N m; inf: unbounded), driven with the ``left`` or the right side."""
        hinge = self.lib.dJointCreateHinge(self.world, None)
        self.lib.dJointAttach(hinge, body, self.chassis)
        self.lib.dJointSetHingeParam(hinge, api.PARAM_FMAX, fmax)
        (self._left if left else self._right).append(len(self._hinges))
        self._hinges.append((hinge, axis_in_chassis))

    # -- placing --------------------------------------------------------------------------------------------
    def ground_heights(self, points: Sequence[Tuple[float, float]], from_above: bool) -> List[Optional[float]]:
        """The height (m) of the highest (``from_above``) or the lowest surface of the terrain on a vertical line
        through each (x, y); None where there is none. (ODE's rays meet triangles from their front only: the
        lowest surface is the last a downward ray meets.)"""
        lib, hits = self.lib, self._hits
        out: List[Optional[float]] = []
        for x, y in points:
            heights: List[float] = []
            # A ray down a shared edge of two triangles can slip between them in ODE's single-precision collider:
            # on a miss the ray is tried again a hair beside it.
            for nudge in RAY_NUDGES:
                lib.dGeomRaySet(self._ray, x + nudge, y + nudge, self._ray_top, 0.0, 0.0, -1.0)
                count = lib.dCollide(self._ray, self.terrain, MAX_COLLIDE_RETURNS, hits,
                                     ctypes.sizeof(api.ContactGeom))
                heights = [hits[i].pos[2] for i in range(count)]
                if heights:
                    break
            out.append((max(heights) if from_above else min(heights)) if heights else None)
        return out

    def place(self, base_position: Vector, roll: float, pitch: float, yaw: float) -> None:
        """base_link at ``base_position`` (m) turned by roll, pitch, yaw (rad); every body where that puts it, at
        rest, and the hinges re-anchored there."""
        lib = self.lib
        orientation = quat_from_euler(roll, pitch, yaw)
        chassis = [p + o for p, o in zip(base_position, rotate(orientation, self.com_in_base))]
        q = _to_ode(orientation)
        for body, offset in self._offsets:
            lib.dBodySetPosition(body, *[c + o for c, o in zip(chassis, rotate(orientation, offset))])
            lib.dBodySetQuaternion(body, q)
            lib.dBodySetLinearVel(body, 0.0, 0.0, 0.0)
            lib.dBodySetAngularVel(body, 0.0, 0.0, 0.0)
        for (hinge, axis), (_, offset) in zip(self._hinges, self._offsets[1:]):
            lib.dJointSetHingeAnchor(hinge, *[c + o for c, o in zip(chassis, rotate(orientation, offset))])
            lib.dJointSetHingeAxis(hinge, *rotate(orientation, axis))

    # -- stepping -------------------------------------------------------------------------------------------
    def set_wheel_speeds(self, left: float, right: float) -> None:
        """Each side's hinge motors' target, or its track's sprocket, rad/s (positive: about the axle, forward)."""
        if self._sprocket_radius:
            self._belt_speeds = [left * self._sprocket_radius, right * self._sprocket_radius]
            return
        lib = self.lib
        for side, speed in ((self._left, left), (self._right, right)):
            for index in side:
                lib.dJointSetHingeParam(self._hinges[index][0], api.PARAM_VEL, speed)

    def wheel_speeds(self) -> Tuple[float, float]:
        """The measured mean hinge speed of each side, (left, right) rad/s (the encoders); a track's sprocket
        turns at its belt's speed, which the contacts impose."""
        if self._sprocket_radius:
            return self._belt_speeds[0] / self._sprocket_radius, self._belt_speeds[1] / self._sprocket_radius
        rate = self.lib.dJointGetHingeAngleRate
        left, right = (sum(rate(self._hinges[i][0]) for i in side) / len(side) for side in (self._left, self._right))
        return left, right

    def base_state(self) -> BaseState:
        lib, body = self.lib, self.chassis
        p, q = lib.dBodyGetPosition(body), lib.dBodyGetQuaternion(body)
        v, w = lib.dBodyGetLinearVel(body), lib.dBodyGetAngularVel(body)
        return (p[0], p[1], p[2]), (q[1], q[2], q[3], q[0]), (v[0], v[1], v[2]), (w[0], w[1], w[2])

    def step(self) -> None:
        """Contacts with the terrain for every robot collision, as ODEPhysics::Collide makes them (no bounce, no
        slip), then one quick step."""
        lib, hits, contact, dt = self.lib, self._hits, self._contact, self.dt
        size = ctypes.sizeof(api.ContactGeom)
        s = contact.surface
        deepest = 0.0
        for item in self._geoms:
            count = lib.dCollide(item.geom, self.terrain, MAX_COLLIDE_RETURNS, hits, size)
            if not count:
                continue
            s.mode = CONTACT_MODE
            s.mu, s.mu2, s.soft_erp, s.soft_cfm = item.mu, item.mu2, item.erp, item.cfm
            if item.fdir1 is not None:
                s.mode = CONTACT_MODE | api.CONTACT_FDIR1
                r = lib.dGeomGetRotation(item.geom)   # row-major, rows padded to 4
                fx, fy, fz = item.fdir1
                contact.fdir1[0] = r[0] * fx + r[1] * fy + r[2] * fz
                contact.fdir1[1] = r[4] * fx + r[5] * fy + r[6] * fz
                contact.fdir1[2] = r[8] * fx + r[9] * fy + r[10] * fz
            kept = range(count) if count <= MAX_CONTACTS else kept_contacts([hits[i].depth for i in range(count)])
            across: Optional[Vector] = None
            belt_speed = 0.0
            if item.belt is not None:
                r = lib.dGeomGetRotation(item.geom)
                across, belt_speed = (r[1], r[5], r[9]), self._belt_speeds[item.belt]   # the robot's y axis
            for i in kept:
                contact.geom = hits[i]
                deepest = max(deepest, hits[i].depth)
                if across is not None:
                    self._move_belt(contact, across, belt_speed, s)
                joint = lib.dJointCreateContact(self.world, self.contacts, ctypes.byref(contact))
                lib.dJointAttach(joint, item.body, None)
        self._deepest = deepest
        lib.dWorldQuickStep(self.world, dt)
        lib.dJointGroupEmpty(self.contacts)

    @staticmethod
    def _move_belt(contact: api.Contact, across: Vector, speed: float, s: api.SurfaceParameters) -> None:
        """Make ``contact`` (its geom set) a moving belt's: first friction direction along the belt where it
        touches (the robot's y axis x the contact normal, which points from the ground into the robot: forward
        under the track, up at its front), its surface moving at ``speed`` m/s along it. A contact on the belt's
        side (its normal along y) has no belt direction and stays plain Coulomb."""
        n = contact.geom.normal
        ux = across[1] * n[2] - across[2] * n[1]
        uy = across[2] * n[0] - across[0] * n[2]
        uz = across[0] * n[1] - across[1] * n[0]
        length = math.sqrt(ux * ux + uy * uy + uz * uz)
        if length < BELT_MIN_TANGENT:
            s.mode = CONTACT_MODE
            return
        s.mode = CONTACT_MODE | api.CONTACT_FDIR1 | api.CONTACT_MOTION1
        contact.fdir1[0], contact.fdir1[1], contact.fdir1[2] = ux / length, uy / length, uz / length
        s.motion1 = speed

    def deepest_penetration(self) -> float:
        """The deepest contact of the last step, m."""
        return self._deepest

    def show(self, position: Vector, yaw: float) -> None:
        """No window (engines.make_physics refuses ~gui with ODE)."""

    def close(self) -> None:
        lib = self.lib
        if self.world is None:
            return
        lib.dJointGroupDestroy(self.contacts)
        for item in self._geoms:
            lib.dGeomDestroy(item.geom)
        lib.dGeomDestroy(self._ray)
        lib.dGeomDestroy(self.terrain)
        if self._mesh_data is not None:
            lib.dGeomTriMeshDataDestroy(self._mesh_data)
        lib.dWorldDestroy(self.world)   # and its bodies and joints
        self.world = None


def heightmap_mesh(terrain: Terrain) -> Tuple[np.ndarray, np.ndarray]:
    """A heightmap terrain as a triangle mesh for ODE: (vertices (n, 3) m, indices (m, 3)), terrain.grid_mesh."""
    return grid_mesh(terrain.xs, terrain.ys, terrain.heights)


def build_robot(terrain: Terrain, spec: RobotSpec, friction: float, step_size: float) -> OdeRobot:
    """``spec`` as Gazebo builds its description in ODE: the chassis one body (fixed links merged) colliding as
    its box and casters, each wheel a body with the description's cylinder on a hinge along y; on ``terrain``
    with the world's solver settings, stepped at ``step_size`` s; ``friction``: the wheels' mu and mu2."""
    physics = terrain.physics
    if terrain.is_flat:
        robot = OdeRobot(None, float(terrain.heights.flat[0]), step_size, physics.iterations, physics.sor,
                         spec.wheel_max_vel, spec.wheel_min_depth)
    else:
        triangles = ((terrain.mesh.vertices, terrain.mesh.indices) if terrain.mesh is not None
                     else heightmap_mesh(terrain))
        robot = OdeRobot(triangles, 0.0, step_size, physics.iterations, physics.sor, spec.wheel_max_vel,
                         spec.wheel_min_depth)
    com = chassis_com(spec)
    robot.com_in_base = com
    # A track's belt has no body of its own: its mass rides in the chassis'.
    belts = spec.wheel_mass * len(spec.wheels()) if spec.track is not None else 0.0
    chassis = robot.add_body(spec.chassis_mass + belts, chassis_inertia(spec), (0.0, 0.0, 0.0))
    base = Surface(spec.base_friction, spec.base_friction, spec.base_kp, spec.base_kd)
    robot.add_box(chassis, spec.chassis_size,
                  (spec.chassis_offset_x - com[0], -com[1], spec.chassis_offset_z - com[2]), base)
    for x, y, z, radius in spec.casters:
        robot.add_sphere(chassis, radius, (x - com[0], y - com[1], z - com[2]), base)
    wheel = Surface(friction, friction, spec.wheel_kp, spec.wheel_kd, spec.wheel_fdir1)
    if spec.track is not None:
        # Gazebo's tracked vehicles: the belt's collision moves with the chassis (its mass in the chassis'), its
        # contacts' surfaces at the track's speed.
        robot.add_tracks(spec.wheel_radius)
        for index, (_, _, y) in enumerate(spec.wheels()):
            for x in track_points(spec):
                robot.add_sphere(chassis, spec.wheel_radius, (x - com[0], y - com[1], -com[2]), wheel, belt=index)
        return robot
    for _, x, y in spec.wheels():
        body = robot.add_body(spec.wheel_mass, wheel_inertia(spec), (x - com[0], y - com[1], -com[2]))
        robot.add_cylinder(body, spec.wheel_radius, spec.wheel_width, CYLINDER_ALONG_Y, wheel)
        robot.add_wheel_hinge(body, (0.0, 1.0, 0.0), spec.max_wheel_torque, left=y > 0)
    return robot
