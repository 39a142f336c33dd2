"""Where a drive's position comes from (control2 ``~pose_source``), and what it can say of sliding. ROS-free.

``odom``: the latest odometry (m, odom frame), fresh while younger than ``~sensor_timeout``. ``gnss``: the
last accepted fix's base position moved on by odometry since its stamp (m, local ENU about the first fix:
:mod:`.gnss_pose`), fresh while the last accepted fix is; with ``~gnss_fallback odom`` also while odometry is
fresh after a fix. Only fixes see the ground, so only they give a side-slip estimate (:mod:`.slip`).
"""
import math
from typing import Optional, Tuple

from dynamic_drive.control.gnss_pose import FixInput, GnssPose, GnssPoseConfig
from dynamic_drive.control.inputs import FIX, ODOM, LatestInputs
from dynamic_drive.control.slip import NOT_OBSERVABLE, SlipConfig, SlipEstimate, SlipEstimator
from dynamic_drive.geometry import is_finite


class PositionSource:
    """The drive's position from odometry or GNSS fixes; fed by the controller's inputs."""

    def __init__(self, inputs: LatestInputs, pose_source: str, gnss: GnssPoseConfig, slip: SlipConfig) -> None:
        self.inputs = inputs
        self.gnss_config = gnss
        self.gnss = GnssPose(gnss) if pose_source == "gnss" else None
        self.slip = SlipEstimator(slip)
        if self.gnss is not None:
            inputs.arrived[FIX] = None

    @property
    def input_name(self) -> str:
        """The input a position needs fresh: odometry, or the fixes."""
        return ODOM if self.gnss is None else FIX

    def on_attitude(self, roll: float, pitch: float, yaw: float, now: float) -> None:
        """A finite orientation (rad) at ``now`` (s): the fixes' lever arm is turned by it."""
        if self.gnss is not None:
            self.gnss.on_attitude(roll, pitch, yaw, now)

    def on_odom(self, x: float, y: float, now: float, yaw: Optional[float]) -> None:
        """Odometry (m, rad or None) at ``now``: between fixes it moves the last one on."""
        if self.gnss is not None and is_finite(x, y) and (yaw is None or is_finite(yaw)):
            self.gnss.on_odom(now, x, y, yaw)

    def on_fix(self, fix: FixInput, lever: Optional[Tuple[float, float, float]]) -> str:
        """A GNSS fix with the antenna's mount in the base (m; None: no transform). Returns why it was refused
        ("" when accepted; always refused without gnss)."""
        if self.gnss is None:
            return "pose_source is not gnss"
        reason = self.gnss.on_fix(fix, lever)
        if not reason:
            self.inputs.arrived[FIX] = fix.arrival
            accepted = self.gnss.last_accepted()
            # an accepted fix is the last accepted one, and no fix is accepted before the first attitude
            assert accepted is not None
            stamp, east, north, odom = accepted
            yaw = self.gnss.yaw_at(stamp)
            assert yaw is not None
            self.slip.on_fix(stamp, east, north, yaw, odom)
        return reason

    def position(self) -> Optional[Tuple[float, float]]:
        """The robot's position (m) in the source's frame: odom's, or GNSS's local ENU; None before any."""
        return self.inputs.odom_xy if self.gnss is None else self.gnss.position()

    def fresh(self, now: float, timeout: float) -> bool:
        """Whether the position is current at ``now``: odometry (or, with gnss, a fix) younger than ``timeout``
        s; with ``~gnss_fallback odom`` also fresh odometry after a fix."""
        if self.gnss is None:
            return self.inputs.fresh(ODOM, now, timeout)
        if self.inputs.fresh(FIX, now, timeout):
            return True
        return (self.gnss_config.gnss_fallback == "odom" and self.gnss.position() is not None
                and self.inputs.fresh(ODOM, now, timeout))

    def on_fallback(self, now: float, timeout: float) -> bool:
        """Whether a gnss drive is going on odometry alone now (no fresh fix, ~gnss_fallback odom)."""
        return self.gnss is not None and not self.inputs.fresh(FIX, now, timeout) and self.fresh(now, timeout)

    def slip_estimate(self, now: float, timeout: float) -> SlipEstimate:
        """The side slip at ``now``: from the fixes (valid while the newest is at most ``timeout`` s old), not
        observable without them."""
        if self.gnss is None:
            return NOT_OBSERVABLE
        return self.slip.estimate(now, timeout)

    def steering_slip_angle(self, slip: SlipEstimate, max_sigma: float) -> float:
        """``slip``'s angle (rad) if line mode may steer on it, else NaN: a valid estimate from fixes whose lever
        arm is taken out with roll and pitch (without, the mast's lean reads as slip) and whose last accepted one
        has a horizontal sigma of at most ``max_sigma`` (m)."""
        gnss = self.gnss
        if (not slip.valid or gnss is None or not gnss.tilt_correction or gnss.last_sigma is None
                or gnss.last_sigma > max_sigma):
            return math.nan
        return slip.slip_angle

    def clock_went_back(self) -> bool:
        """The clock jumped back: the fixes' stamps did too, so GNSS starts a new frame from the next fix.
        Whether the position's frame restarts (the line's origin must be taken again)."""
        if self.gnss is None:
            return False
        self.gnss.reset()
        self.slip.reset()
        return True
