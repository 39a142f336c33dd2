"""``record_golden``: the replay test bags under test/bags/, made from the simulator deterministically.

Each bag is one :func:`lockstep_run` (simulator and cores in lockstep, seeded), written with rosbags;
``hostile.bag`` is made from :func:`dynamic_drive.replay.events.hostile_events`. Run it when a change to the
cores is intended, then commit the bags: the replay tests compare the cores against them.
"""
import argparse
import os
from dataclasses import dataclass
from typing import Dict, List, Optional

from dynamic_drive import params
from dynamic_drive.heading_control import ControlConfig
from dynamic_drive.pipeline import DrivePipeline
from dynamic_drive.replay.bagio import write_events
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

    def control(self) -> Optional[ControlConfig]:
        """control2's configuration of the run (None for Teleop), as the replay tests rebuild it."""
        if self.driver == TELEOP:
            return None
        return params.load(ControlConfig, {"mode": self.driver, "speed": self.speed, "autostart": True})


GOLDEN: Dict[str, GoldenRun] = {
    "flat_thesis": GoldenRun("empty", "location1", "thesis", 0.5, 15.0, 1),
    "inspection_line": GoldenRun("synthetic_inspection", "location4", "line", 1.0718, 15.0, 2),
    "flat_teleop": GoldenRun("empty", "location1", TELEOP, 0.5, 15.0, 3),
}


def lockstep_run(run: GoldenRun, imu_rate: float = 50.0, control_rate: float = 50.0) -> List[Event]:
    """Drive the simulator with the cores in lockstep for ``run.seconds`` and return every message as an Event.

    Teleop is a constant cmd_vel at ``run.speed``. The IMU is sampled at ``imu_rate``; control2 ticks at
    ``control_rate`` right after the IMU sample of the same instant. Deterministic for a seed.
    """
    from dynamic_drive.simulation.drive import TrackDisturbance
    from dynamic_drive.simulation.world import SimConfig, Simulation  # pybullet only when generating

    sim = Simulation(SimConfig(world=run.world, location=run.location, seed=run.seed,
                               disturbance=TrackDisturbance(yaw_rate_bias=run.yaw_rate_bias)))
    control = run.control()
    if control is not None:
        control = params.replace(control, rate=control_rate)
    pipeline = DrivePipeline(control=control)
    events: List[Event] = []
    steps_per_imu = int(round(sim.config.physics_rate / imu_rate))
    steps_per_tick = int(round(sim.config.physics_rate / control_rate))
    total = int(round(run.seconds * sim.config.physics_rate))
    command = (run.speed, 0.0) if control is None else (0.0, 0.0)
    try:
        for step in range(total + 1):
            t = round(step / sim.config.physics_rate, 9)
            if step % steps_per_imu == 0:
                reading = sim.imu()
                (x, y, _), _ = sim.pose()
                events.append(Event(t, "odom", (x, y)))
                pipeline.on_odom(x, y, t)
                q = reading.orientation
                events.append(Event(t, "imu", (q[0], q[1], q[2], q[3], reading.orientation_covariance[0])))
                result = pipeline.on_imu(q[0], q[1], q[2], q[3], reading.orientation_covariance[0], t)
                if result is not None:
                    events.append(Event(t, "euler", (result.roll, result.pitch, result.yaw)))
                    if result.yaw_initial_captured:
                        events.append(Event(t, "yaw_initial", (result.yaw_initial,)))
            if step % steps_per_tick == 0:
                if control is not None:
                    out = pipeline.tick(t)
                    command = (out.linear, out.angular)
                    events.append(Event(t, "state", (out.linear, out.angular, out.yaw_error, out.lateral_offset,
                                                     out.distance), out.phase))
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
            print("{}: {} messages -> {}".format(name, write_events(path, lockstep_run(run)), path))
    if "hostile" in wanted:
        path = os.path.join(args.out, "hostile.bag")
        print("hostile: {} messages -> {}".format(write_events(path, hostile_events()), path))
