"""The simulator's physics engines behind one interface: a robot on a static terrain that can be put down, driven
at wheel speeds, stepped and read. ROS-free.

* ``bullet`` (:mod:`~dynamic_drive.simulation.bullet_physics`): pybullet, Bullet's own contacts and solver.
* ``ode`` (:mod:`~dynamic_drive.simulation.ode_physics`): the Open Dynamics Engine, Gazebo classic's, with
  its contacts built as Gazebo's ODEPhysics builds them.

docs/simulator.md ("Physics engines") compares the two.
"""
from dataclasses import dataclass
from typing import List, Optional, Protocol, Sequence, Tuple

from dynamic_drive.simulation.robots import RobotSpec
from dynamic_drive.simulation.terrain import Terrain

Vector = Tuple[float, float, float]
Quaternion = Tuple[float, float, float, float]   # x, y, z, w
# (centre of mass position m, orientation, linear velocity m/s, angular velocity rad/s) of the chassis, world frame
BaseState = Tuple[Vector, Quaternion, Vector, Vector]

ENGINES = ("bullet", "ode")
OUT_OF_THE_WAY = 2000.0   # m: where a robot waits before it is put down, above the rays that find the ground


@dataclass(frozen=True)
class Surface:
    """A collision's contact surface as SDF gives it: friction coefficients mu (first direction) and mu2, the
    first friction direction ``fdir1`` in the collision's frame (None: none), stiffness kp N/m, damping kd N s/m."""

    mu: float
    mu2: float
    kp: float
    kd: float
    fdir1: Optional[Vector] = None


# The ground's surface: SDF's defaults (mu 1, kp 1e12 N/m, kd 1 N s/m). The Clearpath worlds' <surface> sits
# inside a URDF <collision>, where Gazebo's URDF parser does not read it.
GROUND = Surface(1.0, 1.0, 1e12, 1.0)


class RobotPhysics(Protocol):
    """What the simulator needs of an engine. Positions m, angles rad, world frame (REP-103)."""

    com_in_base: Vector   # the chassis' centre of mass in base_link, m

    def ground_heights(self, points: Sequence[Tuple[float, float]], from_above: bool) -> List[Optional[float]]:
        """The terrain's height where a vertical ray through each (x, y) first meets it, from above or below;
        None where it meets no terrain."""

    def place(self, base_position: Vector, roll: float, pitch: float, yaw: float) -> None:
        """Put base_link there, at rest, its wheels at rest."""

    def set_wheel_speeds(self, left: float, right: float) -> None:
        """Drive each side's wheel joints at these speeds, rad/s."""

    def wheel_speeds(self) -> Tuple[float, float]:
        """The measured mean joint speed of each side's wheels, (left, right) rad/s."""

    def step(self) -> None:
        """One physics step."""

    def base_state(self) -> BaseState:
        """The chassis' state now."""

    def deepest_penetration(self) -> float:
        """How deep (m) the robot's deepest contact with the terrain is now."""

    def show(self, position: Vector, yaw: float) -> None:
        """Point the window's camera at the robot there (an engine without a window ignores it)."""

    def close(self) -> None:
        """Free the engine's world."""


def make_physics(engine: str, terrain: Terrain, spec: RobotSpec, friction: float, step_size: float,
                 bullet_iterations: int, contact_threshold: float, gui: bool) -> RobotPhysics:
    """``spec`` on ``terrain`` in ``engine`` (one of ENGINES), the wheels' friction coefficient ``friction``,
    stepped at ``step_size`` s: Bullet with ``bullet_iterations`` solver iterations and ``contact_threshold``
    m, ODE with the world's own solver settings (``terrain.physics``). ValueError naming what cannot be."""
    if engine == "bullet":
        from dynamic_drive.simulation.bullet_physics import BulletRobot
        return BulletRobot(terrain, spec, friction, step_size, bullet_iterations, contact_threshold, gui)
    if engine == "ode":
        if gui:
            raise ValueError("parameter ~gui = true: the window is pybullet's; allowed with ~physics_engine bullet "
                             "only")
        from dynamic_drive.simulation.ode_physics import build_robot
        return build_robot(terrain, spec, friction, step_size)
    raise ValueError("parameter ~physics_engine = {!r}: allowed: {}".format(engine, ", ".join(ENGINES)))
