"""control2's core: each mode against the kinematic robot, the safety stops, and parameter validation."""
import math
import random

import pytest

from dynamic_drive.heading_control import CONTROL_SPECS, StraightLineController, default_config
from dynamic_drive.kinematic import Disturbance, simulate
from dynamic_drive.params import ParameterError, validate

SLIP = Disturbance(lateral_slip=0.01)   # 1 cm/s sideways: a cross slope


@pytest.fixture(scope="module")
def teleop_50m():
    return simulate(None, 50.0, 0.25, seed=0)


def test_uncontrolled_robot_drifts_metres(teleop_50m):
    assert abs(teleop_50m.final_lateral) > 2.0


@pytest.mark.parametrize("mode", ["thesis", "pid"])
@pytest.mark.parametrize("speed", [0.11, 0.25, 1.0])
def test_heading_modes_are_ten_times_better_than_no_control(mode, speed):
    teleop = simulate(None, 50.0, speed, seed=1)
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
    teleop = simulate(None, 30.0, -0.25, seed=3)
    controlled = simulate(mode, 30.0, -0.25, seed=3)
    assert abs(controlled.final_lateral) * 10 < abs(teleop.final_lateral)


def test_pid_has_no_steady_state_yaw_error_under_constant_disturbance():
    bias = 0.02   # rad/s: one track clearly slipping
    ctrl = StraightLineController(default_config(mode="pid", speed=0.5))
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
    cfg = default_config(mode="thesis", speed=0.5, gain=0.2, tolerance=0.1)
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
    dist = Disturbance(yaw_rate_bias=0.002)
    ctrl = StraightLineController(default_config(mode=mode, speed=0.5))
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


def active_controller(mode="thesis", **overrides):
    ctrl = StraightLineController(default_config(mode=mode, speed=0.5, sensor_timeout=0.2, **overrides))
    ctrl.set_yaw_initial(0.0)
    ctrl.on_euler(0.0, 0.0, 0.0, 0.0)
    ctrl.on_odom(0.0, 0.0, 0.0)
    return ctrl


def test_zero_twist_without_data_and_when_data_is_stale_then_resumes():
    ctrl = StraightLineController(default_config(speed=0.5))
    assert ctrl.step(0.0).stop_reason == "no_yaw_initial"
    ctrl = active_controller()
    assert ctrl.step(0.1).linear == 0.5
    stale = ctrl.step(0.35)
    assert (stale.linear, stale.angular, stale.stop_reason) == (0.0, 0.0, "euler_angles_stale")
    ctrl.on_euler(0.0, 0.0, 0.0, 0.4)
    assert ctrl.step(0.41).linear == 0.5


def test_line_mode_needs_fresh_odom():
    ctrl = active_controller("line")
    assert ctrl.step(0.1).linear == 0.5
    ctrl.on_euler(0.0, 0.0, 0.0, 0.5)
    assert ctrl.step(0.5).stop_reason == "odom_stale"


def test_e_stop_is_latched_until_released():
    ctrl = active_controller()
    ctrl.set_e_stop(True)
    for k in range(3):
        ctrl.on_euler(0.0, 0.0, 0.0, 0.02 * k)
        assert ctrl.step(0.02 * k).stop_reason == "e_stop"
    ctrl.set_e_stop(False)
    assert ctrl.step(0.06).linear == 0.5


def test_distance_stop_is_final():
    ctrl = active_controller(distance=1.0)
    t = 0.0
    for _ in range(400):
        ctrl.on_euler(0.0, 0.0, 0.0, t)
        out = ctrl.step(t)
        t += 0.02
    assert out.stop_reason == "distance_reached" and out.distance >= 1.0
    assert out.distance < 1.05


def test_distance_uses_odom_when_it_has_it():
    ctrl = active_controller(distance=2.0)
    ctrl.on_odom(1.0, 0.0, 0.01)
    ctrl.on_euler(0.0, 0.0, 0.0, 0.01)
    assert ctrl.step(0.01).linear == 0.5
    ctrl.on_odom(3.5, 0.0, 0.03)   # the line starts where control started: x = 1
    ctrl.on_euler(0.0, 0.0, 0.0, 0.03)
    assert ctrl.step(0.03).stop_reason == "distance_reached"


def test_time_jumping_back_waits_for_fresh_data():
    ctrl = active_controller()
    ctrl.on_euler(0.0, 0.0, 0.0, 100.0)
    assert ctrl.step(100.0).linear == 0.5
    back = ctrl.step(3.0)                       # bag looped
    assert back.linear == 0.0 and ctrl.clock_jumps_back == 1
    ctrl.on_euler(0.0, 0.0, 0.0, 3.01)
    assert ctrl.step(3.02).linear == 0.5


def test_nan_inputs_are_ignored():
    ctrl = active_controller()
    ctrl.on_euler(float("nan"), 0.0, 0.0, 0.01)
    ctrl.on_odom(float("nan"), 0.0, 0.01)
    ctrl.set_yaw_initial(float("nan"))
    out = ctrl.step(0.02)
    assert ctrl.rejected_inputs == 3 and math.isfinite(out.angular)


def test_reconfigure_validates_and_rejects_non_live_changes():
    ctrl = active_controller()
    ctrl.reconfigure({"gain": 0.4})
    assert ctrl.config["gain"] == 0.4
    with pytest.raises(ParameterError, match="gain"):
        ctrl.reconfigure({"gain": -1.0})
    assert ctrl.config["gain"] == 0.4
    with pytest.raises(ValueError, match="rate"):
        ctrl.reconfigure({"rate": 10.0})


@pytest.mark.parametrize("name, value, fragment", [
    ("gain", -0.1, "~gain = -0.1"),
    ("gain", 0.0, "(0.0, 5.0]"),
    ("rate", 0.0, "~rate"),
    ("mode", "fast", "'thesis', 'pid', 'line'"),
    ("speed", float("nan"), "not finite"),
    ("distance", -1.0, "[0.0, inf)"),
    ("sensor_timeout", "x", "not a number"),
    ("sensor_timeout", True, "not a number"),
])
def test_bad_parameters_name_themselves_and_their_range(name, value, fragment):
    with pytest.raises(ParameterError) as error:
        default_config(**{name: value})
    assert fragment in str(error.value) and name in str(error.value)


def test_defaults_are_valid_and_as_documented():
    cfg = validate(CONTROL_SPECS, {})
    assert (cfg["gain"], cfg["tolerance"], cfg["rate"], cfg["sensor_timeout"], cfg["mode"]) == (
        0.2, 0.1, 50.0, 0.2, "thesis")


def test_numbers_given_as_strings_by_roslaunch_are_accepted():
    # <param value="1e-5"/> arrives as the string '1e-5' (YAML 1.1 needs a dot for a float).
    assert default_config(gain="2e-1")["gain"] == 0.2
