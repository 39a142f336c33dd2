"""Angle helpers. All angles in radians."""
import math

TWO_PI = 2.0 * math.pi


def wrap_to_pi(angle: float) -> float:
    """Map ``angle`` (rad) to (-pi, pi]."""
    wrapped = math.fmod(angle + math.pi, TWO_PI)
    if wrapped <= 0.0:
        wrapped += TWO_PI
    return wrapped - math.pi


def angle_diff(a: float, b: float) -> float:
    """Shortest signed angle from ``b`` to ``a`` (a - b), in (-pi, pi], rad.

    ``angle_diff(3.1, -3.1)`` is about -0.083, not 6.2: headings either side of the +-pi seam are close.
    Each angle is wrapped first, so huge finite inputs (garbage that passed a finiteness check) cannot
    overflow the difference to inf.
    """
    return wrap_to_pi(wrap_to_pi(a) - wrap_to_pi(b))


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rad, about z, REP-103) of a unit quaternion (x, y, z, w); the sxyz yaw of tf for |pitch| < pi/2."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def is_finite(*values: float) -> bool:
    """True when every value is a finite float (no NaN, no inf)."""
    return all(math.isfinite(v) for v in values)
