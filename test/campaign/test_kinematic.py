"""Every mode against the kinematic robot (campaign.kinematic, through the real cores)."""
import math
import random

import pytest

from dynamic_drive.campaign.kinematic import KinematicDisturbance, simulate
from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.controller import StraightLineController

SLIP = KinematicDisturbance(lateral_slip=0.01)   # 1 cm/s sideways: a cross slope


@pytest.fixture(scope="module")
def teleop_50m():
    return simulate("teleop", 50.0, 0.25, seed=0)


def test_uncontrolled_robot_drifts_metres(teleop_50m):
    assert abs(teleop_50m.final_lateral) > 2.0


@pytest.mark.parametrize("mode", ["thesis", "pid"])
@pytest.mark.parametrize("speed", [0.11, 0.25, 1.0])
def test_heading_modes_are_ten_times_better_than_no_control(mode, speed):
    teleop = simulate("teleop", 50.0, speed, seed=1)
    controlled = simulate(mode, 50.0, speed, seed=1)
    assert abs(controlled.final_lateral) * 10 < abs(teleop.final_lateral)
    assert controlled.max_lateral < 0.2


@pytest.mark.parametrize("speed", [0.25, 1.0, -0.5])
def test_line_mode_holds_centimetres_even_with_lateral_slip(speed):
    result = simulate("line", 50.0, speed, SLIP, seed=2)
    assert abs(result.final_lateral) < 0.05
    assert simulate("pid", 50.0, speed, SLIP, seed=2).final_lateral != pytest.approx(result.final_lateral, abs=0.1)


@pytest.mark.parametrize("mode", ["thesis", "pid"])
def test_reverse_driving_is_corrected_too(mode):
    teleop = simulate("teleop", 30.0, -0.25, seed=3)
    controlled = simulate(mode, 30.0, -0.25, seed=3)
    assert abs(controlled.final_lateral) * 10 < abs(teleop.final_lateral)


def test_pid_has_no_steady_state_yaw_error_under_constant_disturbance():
    bias = 0.02   # rad/s: one track clearly slipping
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode="pid", speed=0.5)))
    ctrl.set_yaw_initial(0.0)
    yaw, t = 0.0, 0.0
    for _ in range(3000):   # 60 s at 50 Hz
        ctrl.on_euler(0.0, 0.0, yaw, t)
        out = ctrl.step(t)
        yaw += (out.angular + bias) * 0.02
        t += 0.02
    assert abs(yaw) < 1e-4
    assert out.angular == pytest.approx(-bias, rel=0.01)


def test_thesis_mode_recovers_at_gain_times_speed():
    cfg = ControllerConfig.from_values(autostart=True, mode="thesis", speed=0.5, gain=0.2, tolerance=0.1)
    ctrl = StraightLineController(cfg)
    ctrl.set_yaw_initial(0.0)
    angulars, phases = [], set()
    yaw, t = 0.3, 0.0    # the robot was knocked 0.3 rad left: the offset builds up while it turns back
    for _ in range(1500):
        ctrl.on_euler(0.0, 0.0, yaw, t)
        out = ctrl.step(t)
        angulars.append(out.angular)
        phases.add(out.phase)
        yaw += out.angular * 0.02
        t += 0.02
    assert max(abs(a) for a in angulars) <= 0.2 * 0.5 + 1e-12
    assert {"DEVIATION", "RECOVERING", "REALIGNING", "STRAIGHT"} <= phases
    assert abs(out.lateral_offset) < 0.1 and out.phase == "STRAIGHT"


@pytest.mark.parametrize("mode", ["thesis", "pid", "line"])
def test_heading_near_the_pi_seam_behaves_like_any_other(mode):
    """Driving along yaw = pi: the yaw reading flips between +pi and -pi, the command must not."""
    dist = KinematicDisturbance(yaw_rate_bias=0.002)
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode=mode, speed=0.5)))
    rng = random.Random(4)
    x = y = 0.0
    yaw, t = math.pi, 0.0
    ctrl.set_yaw_initial(math.pi)
    for _ in range(2500):
        measured = math.atan2(math.sin(yaw), math.cos(yaw)) + rng.gauss(0.0, 1e-4)
        ctrl.on_euler(0.0, 0.0, math.atan2(math.sin(measured), math.cos(measured)), t)
        ctrl.on_odom(x, y, t)
        out = ctrl.step(t)
        assert abs(out.angular) < 0.5
        yaw += (out.angular + dist.yaw_rate_bias) * 0.02
        x += 0.5 * math.cos(yaw) * 0.02
        y += 0.5 * math.sin(yaw) * 0.02
        t += 0.02
    assert abs(y) < 0.15     # line along -x through the origin: y is the lateral offset
