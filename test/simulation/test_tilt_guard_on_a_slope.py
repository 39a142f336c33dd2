"""The tip-over guard on a simulated robot (issue 28): the Husky, driven by control2's core through the
pipeline the nodes use, climbs onto a ramp steeper than its ~max_pitch, stops on the first control tick after
its IMU shows it past the limit, and never drives again until it is back inside the limit and a new goal
arrives."""
import math

import pytest

from dynamic_drive import params
from dynamic_drive.campaign.calibration import quiet_config
from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.drive import DriveRequest
from dynamic_drive.control.tilt import TiltConfig
from dynamic_drive.orientation import euler_from_quaternion
from dynamic_drive.pipeline import DrivePipeline
from dynamic_drive.simulation.terrain import load_world
from dynamic_drive.simulation.world import Simulation

PERIOD = 0.04   # s, a 25 Hz control2 (the campaign's rate)
# A ramp along +x rising 1.6 m from x = 3 to 7 m: a smoothstep, steepest (0.6, 31 deg) at x = 5 m. The limit is
# lowered below that for the test; the Husky's own (0.62 rad) is beyond what it can climb on mu 1.
RAMP_WORLD = """
name: tilt_ramp
size: [24.0, 8.0]
center: [4.0, 0.0]
cell: 0.1
features:
  - {type: ramp, x0: 0.0, y0: 0.0, angle: 0.0, start: 3.0, end: 7.0, rise: 1.6}
locations:
  ramp: {x: 0.0, y: 0.0, yaw: 0.0, distance: 15.0, direction: forward}
"""
LIMITS = TiltConfig(max_pitch=0.3, tilt_hysteresis=0.05)


class Drive:
    """control2's core on the simulated Husky: one control tick per PERIOD, the IMU and odometry each tick."""

    def __init__(self, sim: Simulation) -> None:
        self.sim = sim
        self.pipeline = DrivePipeline(controller=ControllerConfig(
            control=params.load(ControlConfig, {"mode": "pid", "speed": 0.5}), tilt=LIMITS))
        self.steps = int(round(PERIOD * sim.physics_rate))
        self.command = (0.0, 0.0)
        self.pitch = 0.0   # rad, of the last orientation the core was given

    def tick(self):
        sim, pipeline = self.sim, self.pipeline
        sim.step(self.steps)
        now = sim.time
        reading = sim.imu()
        self.pitch = euler_from_quaternion(*reading.orientation)[1]
        pipeline.on_cmd_vel(*self.command, now)
        pipeline.on_imu(*reading.orientation, reading.orientation_covariance[0], now)
        odometry = sim.odometry
        pipeline.on_odom(odometry.x, odometry.y, now, odometry.yaw)
        out = pipeline.tick(now)
        self.command = (out.linear, out.angular)
        sim.set_cmd_vel(*self.command)
        return out

    def start(self, distance: float) -> str:
        return self.pipeline.controller.start(DriveRequest(distance=distance), self.sim.time)


@pytest.fixture(scope="module")
def ramp(tmp_path_factory):
    path = tmp_path_factory.mktemp("worlds") / "tilt_ramp.yaml"
    path.write_text(RAMP_WORLD)
    sim = Simulation(quiet_config(world=str(path), robot="husky"), terrain=load_world(str(path)))
    yield sim
    sim.close()


def test_the_husky_stops_on_the_tick_after_it_tilts_past_its_limit_and_waits_for_a_new_goal(ramp):
    drive = Drive(ramp)
    for _ in range(int(1.0 / PERIOD)):                 # at rest: euler_angles takes its initial yaw
        drive.tick()
    assert drive.start(distance=12.0) == ""
    driving = 0
    out = drive.tick()
    while abs(drive.pitch) <= LIMITS.max_pitch:        # climbing: the drive runs while inside the limit
        assert out.stop_reason != "tilt", "stopped at pitch {:.4f}, inside the limit".format(drive.pitch)
        driving += out.linear > 0.0
        assert ramp.time < 30.0, "never reached the steep part (x = {:.2f} m)".format(ramp.position()[0])
        out = drive.tick()
    assert driving > 100 and ramp.position()[0] > 3.0  # it did drive, onto the ramp
    # the tick the first orientation past the limit reached the core: stopped, a zero Twist
    assert (out.linear, out.angular, out.stop_reason) == (0.0, 0.0, "tilt")
    end = drive.pipeline.controller.take_end()
    assert end is not None and end.stop_reason == "tilt"
    stopped_at = ramp.position()
    for _ in range(int(3.0 / PERIOD)):                 # held on the ramp: nothing moves, a new goal is refused
        assert drive.tick().linear == 0.0
    assert abs(drive.pitch) > LIMITS.max_pitch - LIMITS.tilt_hysteresis   # still tilted
    assert "tilted" in drive.start(distance=5.0)
    assert math.dist(ramp.position()[:2], stopped_at[:2]) < 0.3   # it braked where it stopped, no runaway
    ramp.put_down(0.0, 0.0, 0.0)                       # carried back to level ground
    for _ in range(int(2.0 / PERIOD)):                 # level again: still no drive without a new goal
        assert drive.tick().linear == 0.0
    assert abs(drive.pitch) < 0.05
    assert drive.start(distance=1.0) == ""
    assert any(drive.tick().linear > 0.0 for _ in range(5))
