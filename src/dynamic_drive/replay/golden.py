"""``record_golden``: the replay test bags under test/bags/, made from the simulator deterministically.

Each bag is one :func:`lockstep_run` (simulator and cores in lockstep, seeded), written with rosbags;
``hostile.bag`` is made from :func:`dynamic_drive.replay.events.hostile_events`. Run it when a change to the
cores is intended, then commit the bags: the replay tests compare the cores against them.
"""
import argparse
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

from dynamic_drive import params
from dynamic_drive.control.config import ControllerConfig
from dynamic_drive.pipeline import DrivePipeline
from dynamic_drive.replay.event_bags import write_events
from dynamic_drive.replay.events import Event, hostile_events
from dynamic_drive.teleop import TELEOP


@dataclass(frozen=True)
class GoldenRun:
    """One golden bag: who drives (Teleop or a control2 mode) where, how fast (m/s), how long (s), which seed,
    and the track bias (rad/s) that gives the controller a drift to correct (the Husky has none of its own)."""

    world: str
    location: str
    driver: str
    speed: float
    seconds: float
    seed: int
    yaw_rate_bias: float = 7.8e-4
    control_params: Dict[str, Any] = field(default_factory=dict)   # control2 parameters beyond mode and speed
    e_stop: Optional[Tuple[float, float]] = None    # s: e_stop true from the first to the second
    imu_gap: Optional[Tuple[float, float]] = None   # s: the IMU publishes nothing in between (a stalled driver)

    def controller(self) -> Optional[ControllerConfig]:
        """control2's configuration of the run (None for Teleop), as the replay tests rebuild it."""
        if self.driver == TELEOP:
            return None
        return params.load(ControllerConfig, dict(self.control_params, mode=self.driver, speed=self.speed,
                                                  autostart=True, rate=RATE))


# s of clock at the golden runs' first step: rosbag's C++ reader (rosbag play) refuses messages at time 0. Small,
# because listing mode's "distances" grow with the clock (docs/thesis.md).
CLOCK_START = 0.01
# The IMU's and control2's rate in the golden runs, Hz: a whole number of physics steps in every world (500 Hz on
# the inspection world, 1000 Hz on the others).
RATE = 50.0
# stale_imu's sensor_timeout, s: the IMU's last sample before the stall is 0.20 s old at one tick and 0.22 s
# at the next, so 5 % less stops a tick earlier and 5 % more a tick later.
STALE_TIMEOUT = 0.21
# A track difference of 0.05 rad/s (a worn track) drives the flat runs off their line within seconds.
WORN = 0.05
# On the inspection slopes the Husky's tyres hold (Coulomb friction below mu x N): a track difference of
# 0.02 rad/s gives slope_thesis a drift that takes it through RECOVERING and REALIGNING in 30 s.
SLOPE_BIAS = 0.02
# flat_listing's tolerance, m: its recoveries end when the listing's "distances" balance within it, and they
# grow at about the speed, 0.5 m/s; 5 % of 0.4 m moves that end by two control ticks (5 % of 0.1 m by half one).
LISTING_TOLERANCE = 0.4
GOLDEN: Dict[str, GoldenRun] = {
    "flat_thesis": GoldenRun("empty", "location1", "thesis", 0.5, 15.0, 1),
    "slope_thesis": GoldenRun("inspection", "location4", "thesis", 1.0, 30.0, 4, yaw_rate_bias=SLOPE_BIAS),
    "reverse_thesis": GoldenRun("empty", "location1", "thesis", -0.5, 15.0, 5, yaw_rate_bias=WORN),
    "e_stop": GoldenRun("empty", "location1", "thesis", 0.5, 15.0, 8, yaw_rate_bias=WORN, e_stop=(8.0, 9.0)),
    "flat_pid": GoldenRun("empty", "location1", "pid", 0.5, 15.0, 6, yaw_rate_bias=WORN),
    "stale_imu": GoldenRun("empty", "location1", "pid", 0.5, 15.0, 9, yaw_rate_bias=WORN, imu_gap=(6.0, 7.0),
                           control_params={"sensor_timeout": STALE_TIMEOUT}),
    "inspection_line": GoldenRun("synthetic_inspection", "location4", "line", 1.0718, 15.0, 2),
    "flat_listing": GoldenRun("empty", "location1", "listing", 0.5, 15.0, 7, yaw_rate_bias=WORN,
                              control_params={"tolerance": LISTING_TOLERANCE}),
    "flat_teleop": GoldenRun("empty", "location1", TELEOP, 0.5, 15.0, 3),
}
# What each controlled golden bag exercises, and the control2 parameters its branches depend on: the replay
# tests show that a 5 % change of each makes the replay differ from the recording.
BRANCHES: Dict[str, Tuple[str, Tuple[str, ...]]] = {
    "flat_thesis": ("thesis mode on the flat: STRAIGHT and DEVIATION", ("speed",)),
    "slope_thesis": ("thesis mode on Clearpath's inspection slopes with a track difference: DEVIATION -> "
                     "RECOVERING -> REALIGNING", ("gain", "tolerance")),
    "reverse_thesis": ("thesis mode in reverse: the recovery heading's sign flips", ("gain", "speed")),
    "e_stop": ("an e-stop for 1 s while correcting: STOPPED (e_stop), then the turn ramps up again",
               ("max_angular_accel",)),
    "flat_pid": ("pid mode: TRACKING against a worn track", ("kp", "ki")),
    "stale_imu": ("the IMU stalls for 1 s: STOPPED (euler_angles_stale) after sensor_timeout, then TRACKING",
                  ("sensor_timeout",)),
    "inspection_line": ("line mode on a heightmap: cross-track and roll feed-forward", ("k_cross", "ki_cross")),
    "flat_listing": ("listing mode (Annex B tick by tick): DEVIATION and RECOVERING cycles", ("gain", "tolerance")),
}


def lockstep_run(run: GoldenRun, imu_rate: float = RATE) -> List[Event]:
    """Drive the simulator with the cores in lockstep for ``run.seconds`` and return every message as an Event.

    Teleop is a constant cmd_vel at ``run.speed``. The IMU is sampled at ``imu_rate``; control2 ticks at its
    ``rate`` right after the IMU sample of the same instant. Deterministic for a seed.
    """
    from dynamic_drive.simulation.drive import TrackDisturbance
    from dynamic_drive.simulation.world import SimConfig, Simulation  # pybullet only when generating

    sim = Simulation(SimConfig(world=run.world, location=run.location, seed=run.seed,
                               disturbance=TrackDisturbance(yaw_rate_bias=run.yaw_rate_bias)))
    controller = run.controller()
    control_rate = RATE if controller is None else controller.control.rate
    pipeline = DrivePipeline(controller=controller)
    pipeline.add_mount("base_link", "imu_link", (0.0, 0.0, 0.0, 1.0))
    # The simulator's IMU frame and its mount, as it publishes them on /tf_static (identity: the IMU is level).
    events: List[Event] = [Event(CLOCK_START, "tf_static", (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0), "base_link",
                                 frame="imu_link")]
    steps_per_imu = int(round(sim.physics_rate / imu_rate))
    steps_per_tick = int(round(sim.physics_rate / control_rate))
    if steps_per_imu * imu_rate != sim.physics_rate or steps_per_tick * control_rate != sim.physics_rate:
        raise ValueError("the IMU's and control2's rates must divide the physics rate {} Hz".format(
            sim.physics_rate))
    total = int(round(run.seconds * sim.physics_rate))
    command = (run.speed, 0.0) if controller is None else (0.0, 0.0)
    e_stop = False
    try:
        for step in range(total + 1):
            t = round(CLOCK_START + step / sim.physics_rate, 9)
            since = t - CLOCK_START
            if run.e_stop is not None and (run.e_stop[0] <= since < run.e_stop[1]) != e_stop:
                e_stop = not e_stop
                events.append(Event(t, "e_stop", (1.0 if e_stop else 0.0,)))
                pipeline.on_e_stop(e_stop)
            if step % steps_per_imu == 0:
                reading = sim.imu()
                (x, y, _), _ = sim.pose()
                events.append(Event(t, "odom", (x, y)))
                pipeline.on_odom(x, y, t)
                stalled = run.imu_gap is not None and run.imu_gap[0] <= since < run.imu_gap[1]
                if not stalled:
                    q = reading.orientation
                    events.append(Event(t, "imu", (q[0], q[1], q[2], q[3], reading.orientation_covariance[0]),
                                        frame="imu_link"))
                    result = pipeline.on_imu_message("imu_link", q[0], q[1], q[2], q[3],
                                                     reading.orientation_covariance[0], t)
                    if result is not None:
                        if result.yaw_initial_captured:
                            events.append(Event(t, "yaw_initial", (result.yaw_initial,)))
                        events.append(Event(t, "euler", (result.roll, result.pitch, result.yaw, result.yaw_measured),
                                            frame="base_link"))
            if step % steps_per_tick == 0:
                if controller is not None:
                    out = pipeline.tick(t)
                    command = (out.linear, out.angular)
                    events.append(Event(t, "state", (out.linear, out.angular, out.yaw_error, out.lateral_offset,
                                                     out.distance), out.phase, reason=out.stop_reason))
                events.append(Event(t, "cmd_vel", command))
                pipeline.on_cmd_vel(command[0], command[1], t)
                sim.set_cmd_vel(*command)
            sim.step()
    finally:
        sim.close()
    return events


def default_dir() -> str:
    """The package's test/bags folder."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "test", "bags"))


def main(argv: Optional[List[str]] = None) -> None:
    """Entry point of ``rosrun dynamic_drive record_golden``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=default_dir(), help="folder (default: the package's test/bags)")
    parser.add_argument("--only", default="", help="comma-separated names: " + ", ".join(list(GOLDEN) + ["hostile"]))
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    wanted = set(args.only.split(",")) if args.only else set(GOLDEN) | {"hostile"}
    for name, run in GOLDEN.items():
        if name in wanted:
            path = os.path.join(args.out, name + ".bag")
            print("{}: {} messages -> {}".format(name, write_events(path, lockstep_run(run), compress=True), path))
    if "hostile" in wanted:
        path = os.path.join(args.out, "hostile.bag")
        print("hostile: {} messages -> {}".format(write_events(path, hostile_events(), compress=True), path))
