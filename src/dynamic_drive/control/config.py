"""The parameters of control2's core: one declaration each (name, default, meaning, range), from which the
node's ~params, cfg/Control2.cfg and the README's table derive. :class:`ControllerConfig` holds them all, one
group per concern (the drive, each mode's gains, the GNSS pose, the slip estimate, the tip-over guard, the
speed policy), and is what the core is given, whole; the groups' parameter names are the node's ~names."""
import dataclasses
from dataclasses import dataclass
from typing import Any, Mapping

from dynamic_drive import params
from dynamic_drive.control.gnss_pose import GnssPoseConfig
from dynamic_drive.control.slip import SlipConfig
from dynamic_drive.control.speed_policy import SpeedPolicyConfig
from dynamic_drive.control.tilt import TiltConfig
from dynamic_drive.params import group, param

CONTROL_MODES = ("thesis", "pid", "line", "listing")
POSE_SOURCES = ("odom", "gnss")


@dataclass(frozen=True)
class ControlConfig:
    """The drive's parameters, whatever the mode (the control2 node's ``~speed`` ...)."""

    speed: float = param(0.5, "forward speed, m/s (replaces the listing's input()); negative drives in reverse",
                         -5.0, 5.0)
    mode: str = param("thesis", "control law", choices=CONTROL_MODES)
    max_angular: float = param(1.0, "limit of |angular.z|, rad/s", 0.0, 10.0, min_exclusive=True)
    max_angular_accel: float = param(4.0, "rate limit of angular.z, rad/s^2", 0.0, 1000.0, min_exclusive=True)
    distance: float = param(0.0, "stop with a zero Twist after travelling this far along the line, m; "
                                 "0 = unlimited", 0.0)
    rate: float = param(50.0, "control rate, Hz (rospy.Timer)", 0.0, 1000.0, min_exclusive=True)
    sensor_timeout: float = param(0.2, "zero Twist when euler_angles (or, in line mode, odom or the last accepted "
                                       "fix) is older than this, s", 0.0, 60.0, min_exclusive=True)
    integral_limit: float = param(0.5, "pid and line modes: anti-windup bound of the integral term's output, "
                                       "rad/s", 0.0, 10.0)
    autostart: bool = param(False, "drive along yaw_initial as soon as it arrives, for ~distance, with no goal "
                                   "(the thesis's behaviour; sim.launch and the campaign set it); false: idle, "
                                   "silent, until the ~drive action or the ~enable service asks")
    stop_hold: float = param(0.5, "after every stop of a drive, publish zero Twists this long (s), then nothing",
                             0.0, 60.0)
    pose_source: str = param("odom", "where line mode's position and every mode's distance come from: odom "
                                     "(nav_msgs/Odometry on odom) or gnss (sensor_msgs/NavSatFix on fix, odometry "
                                     "between fixes; its parameters: docs/pose_sources.md)", choices=POSE_SOURCES)


@dataclass(frozen=True)
class ThesisGains:
    """Thesis mode's gains (the recovery of thesis 5.2.1 and Annex B)."""

    gain: float = param(0.2, "thesis mode: recovery |angular| = gain x |linear| (rad/m; 0.2 chosen in thesis "
                             "5.2.1)", 0.0, 5.0, min_exclusive=True)
    tolerance: float = param(0.1, "thesis mode: lateral offset (m) that starts a recovery", 0.0, 10.0,
                             min_exclusive=True)
    max_recovery_heading: float = param(0.35, "thesis mode: largest heading off the line while recovering, rad",
                                        0.0, 1.5, min_exclusive=True)


@dataclass(frozen=True)
class PidGains:
    """PID mode's gains on the yaw error."""

    kp: float = param(1.5, "pid mode: proportional gain, (rad/s)/rad", 0.0, 100.0)
    ki: float = param(0.3, "pid mode: integral gain, (rad/s)/(rad s)", 0.0, 100.0)
    kd: float = param(0.05, "pid mode: derivative gain, (rad/s)/(rad/s)", 0.0, 100.0)


@dataclass(frozen=True)
class LineGains:
    """Line mode's gains: the Stanley law's, its integral, its roll and slip feed-forwards."""

    k_cross: float = param(1.0, "line mode: Stanley cross-track gain, 1/s", 0.0, 100.0)
    k_soft: float = param(0.3, "line mode: Stanley softening speed, m/s", 0.0, 10.0, min_exclusive=True)
    k_heading: float = param(2.0, "line mode: heading gain, (rad/s)/rad", 0.0, 100.0, min_exclusive=True)
    ki_cross: float = param(0.1, "line mode: integral of the cross-track error, rad/(m s)", 0.0, 100.0)
    k_roll: float = param(0.3, "line mode: roll feed-forward, rad of heading uphill per unit sin(roll), at any "
                               "speed (while no slip feed-forward acts)", 0.0, 10.0)
    k_slip: float = param(1.0, "line mode: on GNSS, the share of the estimated slip angle (~slip) the heading "
                               "takes out, in place of k_roll's feed-forward (1: the crab angle that cancels the "
                               "slide; 0: none)", 0.0, 2.0)
    slip_max_sigma: float = param(0.02, "line mode: the slip feed-forward acts while the last accepted fix's "
                                        "horizontal sigma is at most this, m, and its lever arm is tilt corrected "
                                        "(an RTK fixed solution's 1-2 cm; a float solution's differenced noise, "
                                        "sqrt(2) sigma / ~slip_window, would steer)", 0.0, 10.0)


@dataclass(frozen=True)
class PivotConfig:
    """Turning in place to a heading (a PIVOT drive, DriveStraight's line 3), in any mode."""

    pivot_rate: float = param(0.5, "pivot: the turn's rate, rad/s (ours: half the default ~max_angular), slowed "
                                   "within a quarter radian of the heading", 0.0, 10.0, min_exclusive=True)
    pivot_tolerance: float = param(0.02, "pivot: |yaw - heading| (rad) at which the turn has reached its heading",
                                   0.0, 1.0, min_exclusive=True)


@dataclass(frozen=True)
class ControllerConfig:
    """Everything control2's core is configured by, one group per concern; every parameter keeps its own name."""

    control: ControlConfig = group(ControlConfig)
    thesis: ThesisGains = group(ThesisGains)
    pid: PidGains = group(PidGains)
    line: LineGains = group(LineGains)
    pivot: PivotConfig = group(PivotConfig)
    gnss: GnssPoseConfig = group(GnssPoseConfig)
    slip: SlipConfig = group(SlipConfig)
    tilt: TiltConfig = group(TiltConfig)
    speed_policy: SpeedPolicyConfig = group(SpeedPolicyConfig)

    @staticmethod
    def from_values(**values: Any) -> "ControllerConfig":
        """The defaults with ``values`` ({parameter name: value}, any group's), each validated (ParameterError
        naming a bad or unknown one)."""
        return params.replace(ControllerConfig(), **values)

    def value(self, name: str) -> Any:
        """The value of the parameter ``name``, whichever group declares it (KeyError: none does)."""
        for f in dataclasses.fields(self):
            member = getattr(self, f.name)
            if name in {spec.name for spec in params.specs(type(member))}:
                return getattr(member, name)
        raise KeyError(name)


# What dynamic_reconfigure may change while running (everything else needs a restart); cfg/Control2.cfg
# offers exactly these.
LIVE_PARAMS = ("speed", "gain", "tolerance", "max_recovery_heading", "kp", "ki", "kd", "k_cross", "k_soft",
               "k_heading", "ki_cross", "k_roll", "k_slip")


def reconfigured(config: ControllerConfig, changes: Mapping[str, Any]) -> ControllerConfig:
    """``config`` with live ``changes`` (only LIVE_PARAMS, each validated, in whichever group declares it).
    Raises ParameterError on a bad value or a name that cannot change while running."""
    unknown = set(changes) - set(LIVE_PARAMS)
    if unknown:
        raise params.ParameterError("not changeable while running: " + ", ".join(sorted(unknown)))
    return params.replace(config, **changes)
