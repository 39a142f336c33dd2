"""A simple kinematic robot to exercise the controller core without physics. ROS-free.

Unicycle in the plane (REP-103, m, rad, s) following cmd_vel through a first-order lag, with the
disturbances that make an uncontrolled skid-steer robot drift: a constant yaw-rate bias (one track slipping;
about 8.8e-4 rad/s reproduces the thesis's Teleop drift in Table 6: docs/worlds.md) and a lateral slip velocity
(sliding sideways on a cross slope: invisible to a heading controller). The IMU yaw carries seeded gaussian
noise. The cores are wired by :class:`dynamic_drive.pipeline.DrivePipeline`, as the nodes are.

``python -m dynamic_drive.campaign.kinematic`` prints the 50 m table of docs/simulator.md.
"""
import argparse
import math
import random
from dataclasses import dataclass, field
from typing import Any, List, Optional

from dynamic_drive import params
from dynamic_drive.control.config import ControllerConfig
from dynamic_drive.pipeline import DrivePipeline
from dynamic_drive.teleop import DRIVERS, TELEOP


@dataclass
class KinematicDisturbance:
    """What pushes the kinematic robot off its line."""

    yaw_rate_bias: float = 8.8e-4   # rad/s added to the achieved yaw rate
    lateral_slip: float = 0.0       # m/s sideways (to the robot's left positive), e.g. sliding down a slope
    yaw_noise: float = 2e-4         # rad, standard deviation of the IMU yaw noise
    lag: float = 0.1                # s, first-order lag from command to achieved velocity


@dataclass
class RunResult:
    """Trajectory (x, y in m) and the final offsets from the line y = 0 along +x."""

    xs: List[float] = field(default_factory=list)
    ys: List[float] = field(default_factory=list)
    final_lateral: float = 0.0
    max_lateral: float = 0.0
    sim_time: float = 0.0
    max_abs_angular: float = 0.0


def _yaw_quaternion(yaw: float) -> tuple:
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def simulate(
    driver: str,
    distance: float = 50.0,
    speed: float = 0.25,
    disturbance: Optional[KinematicDisturbance] = None,
    seed: int = 0,
    rate: float = 50.0,
    physics_dt: float = 0.01,
    **overrides: Any,
) -> RunResult:
    """Drive ``distance`` metres along +x from the origin; ``driver`` is one of DRIVERS ("teleop": a constant
    cmd_vel). ``overrides``: control2 parameters."""
    if driver not in DRIVERS:
        raise ValueError("driver {!r}: one of {}".format(driver, ", ".join(DRIVERS)))
    dist = disturbance or KinematicDisturbance()
    rng = random.Random(seed)
    teleop = driver == TELEOP
    controller = None if teleop else params.load(ControllerConfig, dict(overrides, speed=speed, mode=driver,
                                                                        rate=rate, autostart=True))
    pipeline = DrivePipeline(controller=controller)
    x = y = yaw = 0.0
    v = w = 0.0
    cmd_v, cmd_w = (speed, 0.0)
    t = 0.0
    result = RunResult()
    steps_per_tick = max(1, round(1.0 / (rate * physics_dt)))
    step = 0
    travelled = 0.0
    max_time = 4.0 * distance / abs(speed) + 10.0
    while travelled < distance and t < max_time:
        if step % steps_per_tick == 0:
            noisy_yaw = yaw + rng.gauss(0.0, dist.yaw_noise)
            qx, qy, qz, qw = _yaw_quaternion(noisy_yaw)
            pipeline.on_cmd_vel(cmd_v, cmd_w, t)
            pipeline.on_imu(qx, qy, qz, qw, 0.0, t)
            if not teleop:
                pipeline.on_odom(x, y, t)
                out = pipeline.tick(t)
                cmd_v, cmd_w = out.linear, out.angular
                result.max_abs_angular = max(result.max_abs_angular, abs(cmd_w))
        alpha = physics_dt / (dist.lag + physics_dt)
        v += alpha * (cmd_v - v)
        w += alpha * (cmd_w - w)
        yaw += (w + (dist.yaw_rate_bias if v != 0.0 else 0.0)) * physics_dt
        dx = v * math.cos(yaw) - dist.lateral_slip * math.sin(yaw)
        dy = v * math.sin(yaw) + dist.lateral_slip * math.cos(yaw)
        x += dx * physics_dt
        y += dy * physics_dt
        travelled = x if speed > 0 else -x
        t += physics_dt
        step += 1
        if step % 10 == 0:
            result.xs.append(x)
            result.ys.append(y)
        result.max_lateral = max(result.max_lateral, abs(y))
    result.final_lateral = y
    result.sim_time = t
    return result


def main(argv: Optional[List[str]] = None) -> None:
    """Print final lateral offsets after a 50 m run for every mode, with and without lateral slip."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--distance", type=float, default=50.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    cases = [("no slip", KinematicDisturbance()), ("lateral slip 0.01 m/s", KinematicDisturbance(lateral_slip=0.01))]
    print("| speed m/s | disturbance | " + " | ".join(DRIVERS) + " |")
    print("|---" * (2 + len(DRIVERS)) + "|")
    for speed in (0.11, 0.25, 1.0, -0.25):
        for label, dist in cases:
            cells = []
            for driver in DRIVERS:
                res = simulate(driver, args.distance, speed, dist, seed=args.seed)
                cells.append(f"{res.final_lateral:+.3f}")
            print("| {} | {} | {} |".format(speed, label, " | ".join(cells)))


if __name__ == "__main__":
    main()
