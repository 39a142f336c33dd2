"""The choice of the simulator's physics engine, by name. ROS-free.

* ``bullet`` (:mod:`~dynamic_drive.simulation.bullet_physics`): pybullet, Bullet's own contacts and solver.
* ``ode`` (:mod:`~dynamic_drive.simulation.ode_physics`): the Open Dynamics Engine, Gazebo classic's, with
  its contacts built as Gazebo's ODEPhysics builds them.
"""
from dynamic_drive.simulation.bullet_physics import BulletRobot
from dynamic_drive.simulation.ode_physics import build_robot
from dynamic_drive.simulation.physics import RobotPhysics
from dynamic_drive.simulation.robots import RobotSpec
from dynamic_drive.simulation.terrain import Terrain

ENGINES = ("bullet", "ode")


def make_physics(engine: str, terrain: Terrain, spec: RobotSpec, friction: float, step_size: float,
                 bullet_iterations: int, contact_threshold: float, gui: bool) -> RobotPhysics:
    """``spec`` on ``terrain`` in ``engine`` (one of ENGINES), the wheels' friction coefficient ``friction``,
    stepped at ``step_size`` s: Bullet with ``bullet_iterations`` solver iterations and ``contact_threshold``
    m, ODE with the world's own solver settings (``terrain.physics``). ValueError naming what cannot be."""
    if engine == "bullet":
        return BulletRobot(terrain, spec, friction, step_size, bullet_iterations, contact_threshold, gui)
    if engine == "ode":
        if gui:
            raise ValueError("parameter ~gui = true: the window is pybullet's; allowed with ~physics_engine bullet "
                             "only")
        return build_robot(terrain, spec, friction, step_size)
    raise ValueError("parameter ~physics_engine = {!r}: allowed: {}".format(engine, ", ".join(ENGINES)))
