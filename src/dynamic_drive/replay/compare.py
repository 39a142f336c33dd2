"""Replay a recorded run through fresh cores and compare what they produce with what was recorded. ROS-free.

:func:`replay_events` feeds a run's inputs (imu, cmd_vel, odom) into a :class:`~dynamic_drive.pipeline.
DrivePipeline` in recorded order, ticking control2 at the recorded tick times, and compares its outputs with
the recorded euler and state events: the offline half of the bag regression tests.
"""
from dataclasses import dataclass
from typing import Dict, Optional, Sequence, Tuple

from dynamic_drive.geometry import angle_diff
from dynamic_drive.heading_control import ControlConfig
from dynamic_drive.orientation import OrientationConfig
from dynamic_drive.pipeline import DrivePipeline
from dynamic_drive.replay.events import Event


@dataclass
class ReplayReport:
    """What the replay found: counts and the largest differences against the recording."""

    euler_compared: int = 0
    euler_missing: int = 0        # recorded euler output that the replay did not produce (or vice versa)
    euler_max_error: float = 0.0  # rad
    state_compared: int = 0
    angular_max_error: float = 0.0   # rad/s
    linear_max_error: float = 0.0    # m/s
    lateral_max_error: float = 0.0   # m
    phase_mismatches: int = 0

    def within(self, euler_tol: float = 1e-9, angular_tol: float = 1e-6, linear_tol: float = 1e-9,
               lateral_tol: float = 1e-6, phase_mismatches: int = 0) -> bool:
        """True when every difference is inside the tolerances (and something was compared)."""
        return (self.euler_compared > 0 and self.state_compared > 0 and self.euler_missing == 0
                and self.euler_max_error <= euler_tol and self.angular_max_error <= angular_tol
                and self.linear_max_error <= linear_tol and self.lateral_max_error <= lateral_tol
                and self.phase_mismatches <= phase_mismatches)


def replay_events(events: Sequence[Event], control: Optional[ControlConfig] = None,
                  orientation: Optional[OrientationConfig] = None) -> ReplayReport:
    """Re-run the cores on the recorded inputs and compare with the recorded outputs."""
    pipeline = DrivePipeline(orientation, control or ControlConfig(autostart=True))
    report = ReplayReport()
    produced: Dict[float, Tuple[float, float, float]] = {}
    recorded_euler: Dict[float, Tuple[float, ...]] = {}
    for event in sorted(events, key=lambda e: (e.time, _ORDER.get(e.kind, 9))):
        t, v = event.time, event.values
        if event.kind == "cmd_vel":
            pipeline.on_cmd_vel(v[0], v[1], t)
        elif event.kind == "imu":
            result = pipeline.on_imu(v[0], v[1], v[2], v[3], v[4], t)
            if result is not None:
                produced[t] = (result.roll, result.pitch, result.yaw)
        elif event.kind == "odom":
            pipeline.on_odom(v[0], v[1], t)
        elif event.kind == "euler":
            recorded_euler[t] = v
        elif event.kind == "state":
            out = pipeline.tick(t)
            report.state_compared += 1
            report.linear_max_error = max(report.linear_max_error, abs(out.linear - v[0]))
            report.angular_max_error = max(report.angular_max_error, abs(out.angular - v[1]))
            report.lateral_max_error = max(report.lateral_max_error, abs(out.lateral_offset - v[3]))
            if out.phase != event.text:
                report.phase_mismatches += 1
    for t, recorded in recorded_euler.items():
        mine = produced.get(t)
        if mine is None:
            report.euler_missing += 1
            continue
        report.euler_compared += 1
        error = max(abs(angle_diff(a, b)) for a, b in zip(mine, recorded))
        report.euler_max_error = max(report.euler_max_error, error)
    report.euler_missing += len(set(produced) - set(recorded_euler))
    return report


# Within one instant: inputs before outputs, the IMU before the tick that uses it.
_ORDER = {"cmd_vel": 0, "odom": 1, "imu": 2, "yaw_initial": 3, "euler": 4, "state": 5}


