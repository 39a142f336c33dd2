"""Orientation core of the ``euler_angles`` node (thesis Annex A, cleaned up). ROS-free.

Frames and units: REP-103 (x forward, y left, z up), radians, seconds. Quaternions are (x, y, z, w) as in
``sensor_msgs/Imu``. Euler angles follow ``tf.transformations.euler_from_quaternion(q, axes='sxyz')``:
R = Rz(yaw) Ry(pitch) Rx(roll).

Time is passed in by the caller (``now``, s, on whatever clock the node runs: wall or /clock); nothing here
reads a clock.
"""
import math
from collections import Counter
from dataclasses import dataclass
from typing import Optional, Tuple

from dynamic_drive.geometry import angle_diff
from dynamic_drive.params import param

# tf.transformations' threshold (numpy.finfo(float).eps * 4): the same branch points as tf near gimbal lock.
_TF_EPS = 2.220446049250313e-16 * 4.0

Quaternion = Tuple[float, float, float, float]

# Why an IMU message was dropped (keys of OrientationFilter.rejected).
NON_FINITE = "non_finite"          # NaN or inf in the quaternion
ZERO_NORM = "zero_norm"            # all (near) zero: many drivers send this before the filter converges
NORM_OFF = "norm_off"              # |norm - 1| > norm_tolerance: not a rotation, normalising would be a guess
NO_ORIENTATION = "no_orientation"  # orientation_covariance[0] == -1 (REP-145: the IMU gives no orientation)
NO_TRANSFORM = "no_transform"      # the IMU's frame has no static transform to the robot's (counted by the node)
REJECTION_REASONS = (NON_FINITE, ZERO_NORM, NORM_OFF, NO_ORIENTATION, NO_TRANSFORM)


def euler_from_quaternion(x: float, y: float, z: float, w: float) -> Tuple[float, float, float]:
    """(roll, pitch, yaw) in rad of a quaternion, exactly as tf.transformations does for axes 'sxyz'.

    Pure Python (no numpy), several times faster than tf's numpy version (``make bench``: euler_core_us_per_msg).
    The quaternion is normalised first; a zero quaternion gives (0, 0, 0) like tf's identity fallback.
    """
    # Summed in the order numpy.dot pairs 4 elements, so the result matches tf to the bit near gimbal lock.
    nq = (x * x + z * z) + (y * y + w * w)
    if nq < _TF_EPS:
        return 0.0, 0.0, 0.0
    s = math.sqrt(2.0 / nq)
    x, y, z, w = x * s, y * s, z * s, w * s
    m00 = 1.0 - y * y - z * z   # same operation order as tf, for identical rounding
    m10 = x * y + z * w
    m20 = x * z - y * w
    m21 = y * z + x * w
    m22 = 1.0 - x * x - y * y
    cy = math.sqrt(m00 * m00 + m10 * m10)
    if cy > _TF_EPS:
        return math.atan2(m21, m22), math.atan2(-m20, cy), math.atan2(m10, m00)
    # Gimbal lock (pitch = +-pi/2): yaw is set to 0 and roll absorbs the rotation about z, as tf does.
    m12 = y * z - x * w
    m11 = 1.0 - x * x - z * z
    return math.atan2(-m12, m11), math.atan2(-m20, cy), 0.0


def check_quaternion(
    x: float, y: float, z: float, w: float, covariance0: float = 0.0, norm_tolerance: float = 0.1
) -> Tuple[Optional[Quaternion], Optional[str]]:
    """Validate an IMU orientation. Returns (unit quaternion, None) or (None, reason).

    ``covariance0`` is ``orientation_covariance[0]``; -1 means "no orientation" (REP-145). A quaternion whose
    norm is within ``norm_tolerance`` of 1 is normalised (float32 drivers and rounding make 1 +- 1e-4 common).
    """
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z) and math.isfinite(w)):
        return None, NON_FINITE
    if covariance0 == -1.0:
        return None, NO_ORIENTATION
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if norm < 1e-6:
        return None, ZERO_NORM
    if abs(norm - 1.0) > norm_tolerance:
        return None, NORM_OFF
    return (x / norm, y / norm, z / norm, w / norm), None


@dataclass(frozen=True)
class OrientationConfig:
    """Parameters of the orientation core (the euler_angles node's ``~deadband`` ...)."""

    deadband: float = param(1e-5, "|yaw - yaw_initial| (rad) within which exactly yaw_initial is published "
                                  "(thesis 5.2.2)", 0.0, 3.14159)
    hold_when_stopped: bool = param(True, "hold yaw at yaw_initial while the last cmd_vel was a zero Twist")
    cmd_timeout: float = param(0.5, "s after which a zero cmd_vel no longer counts as standing still", 0.0, 3600.0,
                               min_exclusive=True)
    norm_tolerance: float = param(0.1, "accepted |quaternion norm - 1| (then normalised), else dropped",
                                  0.0, 0.9, min_exclusive=True)


@dataclass
class EulerResult:
    """What euler_angles publishes for one accepted IMU message (angles in rad)."""

    roll: float
    pitch: float
    yaw: float                 # the published yaw: snapped or held at yaw_initial, else measured
    yaw_measured: float        # the yaw of the quaternion itself
    yaw_initial: float
    yaw_initial_captured: bool  # True on the message that (re)captured yaw_initial: publish it (latched)
    snapped: bool              # within the deadband
    held: bool                 # held because the robot is commanded to stand still


class OrientationFilter:
    """Quaternion -> roll/pitch/yaw with the thesis's yaw deadband and stand-still hold, made safe.

    Differences from Annex A: shortest signed angle at the +-pi seam; bad quaternions dropped and counted;
    the hold uses the whole command (linear.x and angular.z) and expires after ``cmd_timeout`` so a robot
    driven by something that does not publish cmd_vel here is never frozen; yaw_initial re-captured on request.
    """

    def __init__(self, config: Optional[OrientationConfig] = None) -> None:
        self.config = config or OrientationConfig()
        self.yaw_initial: Optional[float] = None
        self.rejected: Counter = Counter()
        self.last_rejected = ""           # the reason of the last drop
        self.accepted = 0
        self.cmd_rejected = 0
        self.time_jumps_back = 0
        self._reset_requested = False
        self._last_cmd_time: Optional[float] = None
        self._last_cmd_is_stop = False
        self._last_imu_time: Optional[float] = None

    def request_reset(self) -> None:
        """Re-capture yaw_initial from the next valid IMU message (a new straight line begins)."""
        self._reset_requested = True

    def on_cmd_vel(self, linear_x: float, angular_z: float, now: float) -> bool:
        """Record a velocity command received at ``now`` (s). Returns False (and counts) for NaN/inf."""
        if not (math.isfinite(linear_x) and math.isfinite(angular_z)):
            self.cmd_rejected += 1
            return False
        self._last_cmd_time = now
        self._last_cmd_is_stop = linear_x == 0.0 and angular_z == 0.0
        return True

    def commanded_to_stand_still(self, now: float) -> bool:
        """True while the latest cmd_vel (not older than cmd_timeout) was a zero Twist."""
        if self._last_cmd_time is None:
            return False
        age = now - self._last_cmd_time
        if age < 0.0:
            # The clock jumped back (bag loop, sim reset): the stored command is from "the future"; forget it
            # rather than hold the yaw on stale information.
            self._last_cmd_time = None
            return False
        return self._last_cmd_is_stop and age <= self.config.cmd_timeout

    def on_imu(self, x: float, y: float, z: float, w: float, covariance0: float, now: float) -> Optional[EulerResult]:
        """Process one IMU orientation received at ``now`` (s). Returns None when the message is dropped."""
        quaternion, reason = check_quaternion(x, y, z, w, covariance0, self.config.norm_tolerance)
        if quaternion is None:
            self.rejected[reason] += 1
            self.last_rejected = reason or ""
            return None
        if self._last_imu_time is not None and now < self._last_imu_time:
            self.time_jumps_back += 1
        self._last_imu_time = now
        roll, pitch, yaw_measured = euler_from_quaternion(*quaternion)
        self.accepted += 1

        captured = False
        if self.yaw_initial is None or self._reset_requested:
            self.yaw_initial = yaw_measured
            self._reset_requested = False
            captured = True
        yaw_initial = self.yaw_initial

        yaw = yaw_measured
        snapped = abs(angle_diff(yaw_measured, yaw_initial)) <= self.config.deadband
        held = self.config.hold_when_stopped and self.commanded_to_stand_still(now)
        if snapped or held:
            yaw = yaw_initial
        return EulerResult(roll, pitch, yaw, yaw_measured, yaw_initial, captured, snapped, held)

    @property
    def dropped(self) -> int:
        """Number of IMU messages dropped so far, all reasons."""
        return sum(self.rejected.values())
