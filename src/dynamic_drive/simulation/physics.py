"""What the simulator's physics engines share: the interface a robot on a static terrain has in each (put down,
driven at wheel speeds, stepped, read), the ground's contact surface and the state types. ROS-free.

The engines (:mod:`~dynamic_drive.simulation.bullet_physics`, :mod:`~dynamic_drive.simulation.ode_physics`)
build on this module; :mod:`~dynamic_drive.simulation.engines` chooses one. docs/physics.md ("Physics
engines") compares the two.
"""
from dataclasses import dataclass
from typing import List, Optional, Protocol, Sequence, Tuple

Vector = Tuple[float, float, float]
Quaternion = Tuple[float, float, float, float]   # x, y, z, w
# (centre of mass position m, orientation, linear velocity m/s, angular velocity rad/s) of the chassis, world frame
BaseState = Tuple[Vector, Quaternion, Vector, Vector]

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
