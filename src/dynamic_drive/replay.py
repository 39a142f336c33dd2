"""Record and replay runs through the ROS-free cores: the offline half of the bag regression tests. ROS-free.

A run is a time-ordered list of :class:`Event` s (what a bag holds, as plain numbers):

* ``imu``: ``(x, y, z, w, covariance0)`` of ``imu/data``
* ``cmd_vel``: ``(linear_x, angular_z)``
* ``euler``: ``(roll, pitch, yaw)`` published by euler_angles for the IMU message of the same stamp
* ``state``: one control2 tick ``(linear, angular, yaw_error, lateral_offset, distance)`` and phase
* ``yaw_initial``: ``(yaw_initial,)``; ``odom``: ``(x, y)`` (ground truth)

:func:`lockstep_run` makes such a run from the simulator and the two cores in lockstep (deterministic for a
seed: this is how the golden bags are made). :func:`replay` feeds a run's inputs (imu, cmd_vel, odom) into
fresh cores in recorded order, ticking control2 at the recorded tick times, and compares what comes out with
the recorded outputs.
"""
import math
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

from dynamic_drive.angles import angle_diff
from dynamic_drive.heading_control import StraightLineController, default_config
from dynamic_drive.orientation import OrientationConfig, OrientationFilter


@dataclass
class Event:
    """One message of a run, received at ``time`` (s). ``stamp`` is its header stamp when that differs
    (a bag's receive times only go forward; stamps can jump back)."""

    time: float
    kind: str
    values: Tuple[float, ...]
    text: str = ""                  # phase of a state event
    stamp: Optional[float] = None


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


def _euler_config(params: Dict[str, Any]) -> OrientationConfig:
    return OrientationConfig(deadband=params.get("deadband", 1e-5),
                             hold_when_stopped=params.get("hold_when_stopped", True),
                             cmd_timeout=params.get("cmd_timeout", 0.5))


def replay(events: Sequence[Event], control_params: Dict[str, Any], euler_params: Optional[Dict[str, Any]] = None
           ) -> ReplayReport:
    """Re-run the cores on the recorded inputs and compare with the recorded outputs."""
    orientation = OrientationFilter(_euler_config(euler_params or {}))
    controller = StraightLineController(default_config(**control_params))
    report = ReplayReport()
    produced: Dict[float, Tuple[float, float, float]] = {}
    recorded_euler: Dict[float, Tuple[float, ...]] = {}
    for event in sorted(events, key=lambda e: (e.time, _ORDER.get(e.kind, 9))):
        t, v = event.time, event.values
        if event.kind == "cmd_vel":
            orientation.on_cmd_vel(v[0], v[1], t)
        elif event.kind == "imu":
            result = orientation.on_imu(v[0], v[1], v[2], v[3], v[4], t)
            if result is not None:
                produced[t] = (result.roll, result.pitch, result.yaw)
                if result.yaw_initial_captured:
                    controller.set_yaw_initial(result.yaw_initial)
                controller.on_euler(result.roll, result.pitch, result.yaw, t)
        elif event.kind == "odom":
            controller.on_odom(v[0], v[1], t)
        elif event.kind == "euler":
            recorded_euler[t] = v
        elif event.kind == "state":
            out = controller.step(t)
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


def lockstep_run(world: str, location: str, mode: Optional[str], speed: float, seconds: float, seed: int = 0,
                 control_params: Optional[Dict[str, Any]] = None, imu_rate: float = 50.0, control_rate: float = 50.0
                 ) -> List[Event]:
    """Drive the simulator with the cores in lockstep for ``seconds`` and return every message as an Event.

    ``mode`` None is Teleop (a constant cmd_vel at ``speed``). The IMU is sampled at ``imu_rate``; control2
    ticks at ``control_rate`` right after the IMU sample of the same instant. Deterministic for a seed.
    """
    from dynamic_drive.simulation.world import SimConfig, Simulation  # pybullet only when generating

    sim = Simulation(SimConfig(world=world, location=location, seed=seed))
    params = dict(control_params or {})
    params.update(speed=speed, mode=mode or "thesis", rate=control_rate)
    orientation = OrientationFilter()
    controller = StraightLineController(default_config(**params))
    events: List[Event] = []
    steps_per_imu = int(round(sim.config.physics_rate / imu_rate))
    steps_per_tick = int(round(sim.config.physics_rate / control_rate))
    total = int(round(seconds * sim.config.physics_rate))
    command = (speed, 0.0) if mode is None else (0.0, 0.0)
    try:
        for step in range(total + 1):
            t = round(step / sim.config.physics_rate, 9)
            if step % steps_per_imu == 0:
                reading = sim.imu()
                (x, y, _), _ = sim.pose()
                events.append(Event(t, "odom", (x, y)))
                controller.on_odom(x, y, t)
                q = reading.orientation
                events.append(Event(t, "imu", (q[0], q[1], q[2], q[3], reading.orientation_covariance[0])))
                result = orientation.on_imu(q[0], q[1], q[2], q[3], reading.orientation_covariance[0], t)
                if result is not None:
                    events.append(Event(t, "euler", (result.roll, result.pitch, result.yaw)))
                    if result.yaw_initial_captured:
                        events.append(Event(t, "yaw_initial", (result.yaw_initial,)))
                        controller.set_yaw_initial(result.yaw_initial)
                    controller.on_euler(result.roll, result.pitch, result.yaw, t)
            if step % steps_per_tick == 0:
                if mode is not None:
                    out = controller.step(t)
                    command = (out.linear, out.angular)
                    events.append(Event(t, "state", (out.linear, out.angular, out.yaw_error, out.lateral_offset,
                                                     out.distance), out.phase))
                events.append(Event(t, "cmd_vel", command))
                orientation.on_cmd_vel(command[0], command[1], t)
                sim.set_cmd_vel(*command)
            sim.step()
    finally:
        sim.close()
    return events


def hostile_events(seconds: float = 20.0, rate: float = 50.0) -> List[Event]:
    """A stream of bad input (NaN, inf, zero and non-unit quaternions, missing covariance, the +-pi seam,
    header stamps jumping back) mixed with valid messages, with no recorded outputs: for robustness replays.
    (Receive time jumping back is what ``rosbag play -l`` adds on top.)"""
    events: List[Event] = []
    n = int(seconds * rate)
    stamp = 100.0
    for k in range(n):
        t = 100.0 + k / rate
        yaw = math.pi - 0.002 + 0.004 * math.sin(k / 25.0)   # wobbles across the +-pi seam
        q = (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))
        cov0 = 2.6e-7
        kind = k % 10
        if kind == 1:
            q = (float("nan"), 0.0, 0.0, 1.0)
        elif kind == 2:
            q = (0.0, 0.0, float("inf"), 1.0)
        elif kind == 3:
            q = (0.0, 0.0, 0.0, 0.0)
        elif kind == 4:
            q = tuple(2.0 * c for c in q)
        elif kind == 5:
            cov0 = -1.0
        elif kind == 6:
            q = tuple(1.0004 * c for c in q)     # slightly off: normalised, accepted
        if k == n // 2:
            stamp -= 30.0                        # the driver's clock jumps back 30 s
        events.append(Event(t, "imu", q + (cov0,), stamp=stamp))
        events.append(Event(t, "cmd_vel", (float("nan"), 0.0) if k % 50 == 7 else (0.5, 0.0)))
        stamp += 1.0 / rate
    return events
