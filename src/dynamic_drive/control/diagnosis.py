"""control2's status for ``/diagnostics``, from its core. ROS-free.

The level is the worst of what holds (diagnostic_msgs' OK, WARN, ERROR): driving on stale input is an ERROR;
driving on odometry alone after the fixes stopped (``~gnss_fallback odom``), sliding sideways faster than
``~slip_warn``, moving over the ground at less than :data:`~dynamic_drive.control.laws.LINE_CARRIED_SHARE` of the
wheels' speed (a stall, or a slide back; line mode fades its offset correction then) and being tilted past the
tip-over guard's limits are WARNings. The message names every condition at that level.
"""
from dataclasses import dataclass, field
from typing import List, Tuple

from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.control.laws import carried_share
from dynamic_drive.control.slip import SlipEstimate
from dynamic_drive.control.states import DRIVING, HOLDING

# diagnostic_msgs/DiagnosticStatus levels
OK, WARN, ERROR = 0, 1, 2


@dataclass
class Diagnosis:
    """One status: its level, its message and its key-value pairs, in order."""

    level: int
    message: str
    values: List[Tuple[str, str]] = field(default_factory=list)


def diagnose(core: StraightLineController, now: float, stop_reason: str, goal: str,
             slip: SlipEstimate) -> Diagnosis:
    """control2's status at ``now`` (s): ``stop_reason`` the last stop's ("" none), ``goal`` the running goal's
    id ("" none), ``slip`` the last published side-slip estimate."""
    cfg, state, gnss, tilt = core.control, core.state, core.gnss, core.tilt
    stale = core.stale_inputs(now)
    driving = state == DRIVING
    findings = [(OK, "driving" if driving else "holding after a stop" if state == HOLDING else "idle")]
    if driving and stale:
        findings.append((ERROR, "driving on stale input: " + ", ".join(stale)))
    if driving and gnss is not None and core.pose.on_fallback(now, cfg.sensor_timeout):
        findings.append((WARN, "driving on odometry from the last fix (~gnss_fallback odom)"))
    if slip.valid and abs(slip.lateral_velocity) > core.pose.slip.config.slip_warn:
        findings.append((WARN, "sliding sideways at {:.2f} m/s (above ~slip_warn)".format(abs(slip.lateral_velocity))))
    carried = carried_share(slip, core.drive.speed(cfg)) if driving else 1.0
    if carried < 1.0:
        findings.append((WARN, "not carried by the ground: {:+.2f} m/s along its heading on wheels turning at {:.2f} "
                               "m/s{}".format(slip.forward_velocity, slip.wheel_speed,
                                              "; line mode's offset correction at {:.0%}".format(carried)
                                              if cfg.mode == "line" else "")))
    if tilt.tilted:
        findings.append((WARN, "tilted beyond ~max_roll or ~max_pitch: no drive until back inside"))
    level = max(level for level, _ in findings)
    values = [("state", state), ("phase", core.phase), ("stop reason", stop_reason or "none"),
              ("goal", goal or "none"), ("mode", cfg.mode)]
    values += [("{} age (s)".format(name), "never" if age is None else "{:.3f}".format(age))
               for name, age in core.inputs.ages(now).items()]
    values += [("sensor_timeout (s)", str(cfg.sensor_timeout)), ("pose source", cfg.pose_source),
               ("tilt", ("beyond the limits: " if tilt.tilted else "") + tilt.describe()),
               ("slip", "{:+.3f} m/s sideways, angle {:+.3f} rad, longitudinal {:+.3f} ({}{})".format(
                   slip.lateral_velocity, slip.slip_angle, slip.longitudinal_slip, slip.source,
                   "" if slip.valid else ", not valid"))]
    if gnss is not None:
        values.append(("gnss fixes accepted", str(gnss.accepted)))
        values += [("gnss fixes refused: " + why, str(count)) for why, count in gnss.refused.items()]
        values += [("gnss sigma (m)", "none" if gnss.last_sigma is None else "{:.3f}".format(gnss.last_sigma)),
                   ("gnss status", "none" if gnss.last_status is None else str(gnss.last_status))]
    return Diagnosis(level, "; ".join(message for worst, message in findings if worst == level), values)
