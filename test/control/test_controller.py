"""The control core (control.controller): safety stops, inputs, parameters, and property tests."""
import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dynamic_drive import params
from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.control.drive import AB, HEADING, DriveRequest
from dynamic_drive.params import ParameterError

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)
TIME = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


def active_controller(mode="thesis", **overrides):
    ctrl = StraightLineController(ControllerConfig.from_values(autostart=True, mode=mode, speed=0.5, sensor_timeout=0.2,
                                                               **overrides))
    ctrl.set_yaw_initial(0.0)
    ctrl.on_euler(0.0, 0.0, 0.0, 0.0)
    ctrl.on_odom(0.0, 0.0, 0.0)
    return ctrl


def test_zero_twist_without_data_and_when_data_is_stale_then_resumes():
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, speed=0.5)))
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
    assert back.linear == 0.0 and ctrl.clock.jumps_back == 1
    ctrl.on_euler(0.0, 0.0, 0.0, 3.01)
    assert ctrl.step(3.02).linear == 0.5


def test_nan_inputs_are_ignored():
    ctrl = active_controller()
    ctrl.on_euler(float("nan"), 0.0, 0.0, 0.01)
    ctrl.on_odom(float("nan"), 0.0, 0.01)
    ctrl.set_yaw_initial(float("nan"))
    out = ctrl.step(0.02)
    assert ctrl.inputs.rejected == 3 and math.isfinite(out.angular)


def test_reconfigure_validates_and_rejects_non_live_changes():
    ctrl = active_controller()
    ctrl.reconfigure({"gain": 0.4, "k_slip": 0.5, "speed": 0.3})
    assert (ctrl.config.thesis.gain, ctrl.config.line.k_slip, ctrl.control.speed) == (0.4, 0.5, 0.3)
    assert ctrl.config.value("gain") == 0.4
    with pytest.raises(ParameterError, match="gain"):
        ctrl.reconfigure({"gain": -1.0})
    assert ctrl.config.thesis.gain == 0.4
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
        params.load(ControllerConfig, {name: value})
    assert fragment in str(error.value) and name in str(error.value)


def test_every_default_is_inside_its_own_range():
    for spec in params.specs(ControllerConfig):
        assert spec.check(spec.default) == spec.default, spec.name
    assert params.load(ControllerConfig, {}) == ControllerConfig()


def test_numbers_given_as_strings_by_roslaunch_are_accepted():
    # <param value="1e-5"/> arrives as the string '1e-5' (YAML 1.1 needs a dot for a float).
    assert params.load(ControllerConfig, dict(gain="2e-1")).thesis.gain == 0.2


MODES = st.sampled_from(["thesis", "pid", "line", "listing"])
SPEED = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)
MAX_ANGULAR = st.floats(min_value=0.01, max_value=10.0)


# derandomize: the same examples on every run, so CI is reproducible; new seeds are explored locally with
# --hypothesis-seed=random.
@settings(max_examples=300, deadline=None, derandomize=True)
@given(MODES, SPEED, MAX_ANGULAR,
       st.lists(st.tuples(st.sampled_from(["euler", "odom", "yaw0", "step", "e_stop"]), ANY_FLOAT, ANY_FLOAT,
                          ANY_FLOAT, st.floats(min_value=-0.05, max_value=0.5)), min_size=1, max_size=60))
def test_control_commands_are_finite_and_bounded(mode, speed, max_angular, inputs):
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode=mode, speed=speed,
                                                                         max_angular=max_angular)))
    now = 0.0
    for kind, a, b, c, dt in inputs:
        now += dt           # time mostly forward, sometimes back
        if kind == "euler":
            ctrl.on_euler(a, b, c, now)
        elif kind == "odom":
            ctrl.on_odom(a, b, now)
        elif kind == "yaw0":
            ctrl.set_yaw_initial(a)
        elif kind == "e_stop":
            ctrl.set_e_stop(bool(a == a and a > 0))
        out = ctrl.step(now)
        assert math.isfinite(out.linear) and math.isfinite(out.angular)
        assert abs(out.angular) <= max_angular + 1e-12
        assert abs(out.linear) <= abs(speed) + 1e-12
        assert out.linear in (0.0, speed)


def listing(**overrides):
    settings = dict(mode="listing", speed=0.5, gain=0.2, tolerance=0.1, max_angular_accel=1000.0, autostart=True)
    settings.update(overrides)
    ctrl = StraightLineController(ControllerConfig.from_values(**settings))
    ctrl.set_yaw_initial(0.0)   # where cos(yaw in degrees) is about 1, as on location 1
    return ctrl


def tick(ctrl, yaw, now):
    ctrl.on_euler(0.0, 0.0, yaw, now)
    return ctrl.step(now)


def test_listing_starts_only_on_exactly_yaw_initial_then_turns_back_bang_bang():
    ctrl = listing()
    out = tick(ctrl, 1e-4, 0.0)     # not equal: the listing's Twist is still zero, nothing detected
    assert (out.linear, out.angular) == (0.0, 0.0)
    out = tick(ctrl, 0.0, 0.02)           # euler_angles snapped it to yaw_initial: straight at speed
    assert (out.linear, out.angular, out.phase) == (0.5, 0.0, "STRAIGHT")
    out = tick(ctrl, 1e-3, 5.0)     # left of the heading at t = 5 s: |cos(yaw deg) v t| ~ 2.5 m > 0.1
    assert out.phase == "RECOVERING" and out.angular == pytest.approx(-0.2 * 0.5)   # right, at gain x speed
    out = tick(ctrl, -1e-3, 5.02)    # overshot: the other way at once
    assert out.angular == pytest.approx(0.2 * 0.5)
    out = tick(ctrl, 0.0, 5.04)           # exactly on heading: the loop's last branch, straight again
    assert (out.linear, out.angular, out.phase) == (0.5, 0.0, "STRAIGHT")


def test_listing_keeps_its_operator_precedence_and_its_unfinished_turn():
    # `yaw > yi or yaw < yi and linear > 0`: reversing, a yaw below yaw_initial is no deviation at all.
    ctrl = listing(speed=-0.5)
    tick(ctrl, 0.0, 0.0)
    out = tick(ctrl, -1e-3, 5.0)
    assert (out.linear, out.angular, out.phase) == (-0.5, 0.0, "STRAIGHT")
    # Early on, |deviation| = |cos(yaw deg) v t| is within tolerance: detected but no recovery loop.
    ctrl = listing()
    tick(ctrl, 0.0, 0.0)
    out = tick(ctrl, 1e-3, 0.1)
    assert (out.angular, out.phase) == (0.0, "DEVIATION")
    # Recovering until |recover| (v t since the deviation) catches up with |deviation| (v t at it): at
    # t = 2 s the deviation is 1 m, so the loop ends near t = 4 s with the command still turning.
    out = tick(ctrl, 1e-3, 2.0)
    assert out.phase == "RECOVERING" and out.angular < 0.0
    out = tick(ctrl, 1e-3, 3.9)
    assert out.phase == "RECOVERING"
    out = tick(ctrl, 1e-3, 4.0)     # balanced: out of the loop, the turn left as it was
    assert out.angular == pytest.approx(-0.1)


def test_listing_stops_like_every_mode():
    ctrl = listing()
    tick(ctrl, 0.0, 0.0)
    assert ctrl.step(1.0).stop_reason == "euler_angles_stale"
    out = tick(ctrl, 1e-3, 1.02)    # its Twist was reset by the stop: nothing moves until on heading
    assert (out.linear, out.angular) == (0.0, 0.0)


def test_listing_takes_the_cosine_of_the_yaw_in_degrees():
    # Location 2 heads +y (yaw_initial 1.5786 rad, "90.45 degrees"): cos(90.45) is -0.79, not cos(1.5786) = -0.008.
    ctrl = listing()
    ctrl.set_yaw_initial(1.5786)
    tick(ctrl, 1.5786, 0.0)
    tick(ctrl, 1.5796, 0.3)
    assert ctrl.law.deviation == pytest.approx(math.cos(1.5796 * 180.0 / math.pi) * 0.5 * 0.3)


def idle_controller(**overrides):
    ctrl = StraightLineController(ControllerConfig.from_values(**dict(dict(mode="pid", speed=0.5, stop_hold=0.5),
                                                                      **overrides)))
    ctrl.on_euler(0.0, 0.0, 0.2, 0.0)
    ctrl.on_odom(1.0, 2.0, 0.0)
    return ctrl


def test_without_autostart_nothing_is_published_until_asked():
    ctrl = idle_controller()
    ctrl.set_yaw_initial(0.2)            # euler_angles' latched yaw_initial starts nothing
    for k in range(10):
        ctrl.on_euler(0.0, 0.0, 0.2, k * 0.02)
        out = ctrl.step(k * 0.02)
        assert not out.publish and (out.linear, out.angular, out.phase) == (0.0, 0.0, "IDLE")


def test_a_drive_covers_its_distance_then_holds_zero_for_stop_hold_then_goes_silent():
    ctrl = idle_controller()
    assert ctrl.start(DriveRequest(distance=1.0, speed=-0.4), 0.0) == ""
    out = ctrl.step(0.0)
    assert out.publish and out.linear == -0.4 and ctrl.state == "DRIVING"
    ctrl.on_odom(1.0 - 0.98 * math.cos(0.2), 2.0 - 0.98 * math.sin(0.2), 0.02)   # 0.98 m back along 0.2 rad
    ctrl.on_euler(0.0, 0.0, 0.2, 0.02)
    assert ctrl.step(0.02).linear == -0.4
    ctrl.on_odom(1.0 - 1.01 * math.cos(0.2), 2.0 - 1.01 * math.sin(0.2), 0.04)
    ctrl.on_euler(0.0, 0.0, 0.2, 0.04)
    out = ctrl.step(0.04)
    assert (out.linear, out.angular, out.stop_reason, out.publish) == (0.0, 0.0, "distance_reached", True)
    end = ctrl.take_end()
    assert end.succeeded and end.distance == pytest.approx(1.01) and ctrl.take_end() is None
    assert ctrl.step(0.5).publish and ctrl.step(0.5).linear == 0.0      # holding zero until 0.04 + 0.5
    assert not ctrl.step(0.55).publish and ctrl.state == "IDLE"


def test_a_cancel_stops_at_once_and_a_new_request_replaces_the_drive():
    ctrl = idle_controller()
    ctrl.start(DriveRequest(distance=10.0), 0.0)
    assert ctrl.step(0.0).linear == 0.5
    ctrl.on_euler(0.0, 0.0, 0.3, 0.01)
    assert ctrl.start(DriveRequest(distance=5.0, line=HEADING, heading=-1.0), 0.01) == ""   # replaces it
    assert ctrl.step(0.02).yaw_error == pytest.approx(0.3 + 1.0)
    ctrl.stop("cancelled", 0.03)
    out = ctrl.step(0.04)
    assert (out.linear, out.angular, out.stop_reason) == (0.0, 0.0, "cancelled") and out.publish
    assert ctrl.take_end().stop_reason == "cancelled"


@pytest.mark.parametrize("request_, fragment", [
    (DriveRequest(distance=float("nan")), "NaN"),
    (DriveRequest(distance=0.0), "distance must be > 0"),
    (DriveRequest(distance=1.0, speed=6.0), "above the limit"),
    (DriveRequest(distance=1.0, line=AB, a=(1.0, 1.0), b=(1.0, 1.0)), "needs line mode"),
    (DriveRequest(distance=1.0, line=7), "is not HEADING_NOW"),
])
def test_every_bad_request_is_refused_with_a_reason_and_never_driven(request_, fragment):
    ctrl = idle_controller()
    assert fragment in ctrl.start(request_, 0.0)
    assert not ctrl.step(0.0).publish and ctrl.state == "IDLE"
    line = idle_controller(mode="line")
    assert "a != b" in line.start(DriveRequest(distance=1.0, line=AB, a=(1.0, 1.0), b=(1.0, 1.0)), 0.0)
    ctrl.set_e_stop(True)
    assert ctrl.start(DriveRequest(distance=1.0), 0.0) == "e_stop is on"
    assert "autostart" in idle_controller(autostart=True).start(DriveRequest(distance=1.0), 0.0)


def test_line_mode_holds_a_line_in_an_odom_frame_rotated_from_the_imus():
    """A stock EKF with imu0_differential starts odom yaw at 0: here odom is the world turned by 0.7 rad."""
    def drive(odom_heading_known):
        rotation = 0.7
        ctrl = StraightLineController(ControllerConfig(control=ControlConfig(mode="line", speed=0.5)))
        x = y = 0.0
        yaw = 0.4                        # the IMU's (world) heading
        cos_r, sin_r = math.cos(rotation), math.sin(rotation)
        worst = 0.0
        for k in range(int(60 / 0.02)):
            t = k * 0.02
            odom_x, odom_y = cos_r * x - sin_r * y, sin_r * x + cos_r * y
            ctrl.on_euler(0.0, 0.0, yaw, t)
            ctrl.on_odom(odom_x, odom_y, t, yaw + rotation if odom_heading_known else None)
            if k == 0:
                assert ctrl.start(DriveRequest(distance=25.0), t) == ""
            out = ctrl.step(t)
            if ctrl.state != "DRIVING":
                break
            yaw += (out.angular + 8.8e-4) * 0.02                     # one track slipping (the kinematic model's)
            x += out.linear * math.cos(yaw) * 0.02 - 0.01 * math.sin(yaw) * 0.02   # and sliding sideways
            y += out.linear * math.sin(yaw) * 0.02 + 0.01 * math.cos(yaw) * 0.02
            worst = max(worst, abs(-x * math.sin(0.4) + y * math.cos(0.4)))
        assert ctrl.take_end().succeeded
        return worst
    assert drive(odom_heading_known=True) < 0.05
    assert drive(odom_heading_known=False) > 1.0      # taking odom for the IMU's reference: a wrong line


def test_an_unlimited_drive_is_for_enable_only():
    ctrl = idle_controller()
    assert "NaN or infinite" in ctrl.start(DriveRequest(distance=math.inf), 0.0)
    assert ctrl.start(DriveRequest(distance=math.inf), 0.0, unlimited=True) == ""
    assert ctrl.step(0.0).linear == 0.5


def test_the_drawn_line_is_the_drives_from_its_start_and_none_when_idle():
    from dynamic_drive.control.controller import StraightLineController
    from dynamic_drive.control.drive import DriveRequest

    core = StraightLineController()
    assert core.line() is None
    core.on_euler(0.0, 0.0, 0.3, 0.0)
    core.on_odom(5.0, 6.0, 0.0, 0.3)
    assert core.start(DriveRequest(12.0, speed=-0.4), 0.0) == ""
    (origin, direction, length) = core.line()
    assert origin == (5.0, 6.0) and direction == pytest.approx(0.3) and length == -12.0
    core.stop("cancelled", 0.1)
    assert core.line() is None


def test_thesis_mode_recovers_along_the_heading_from_which_its_turn_back_lands_on_the_line():
    # Off the line by more than tolerance, thesis mode heads back at sqrt(2 gain |offset|) (below
    # max_recovery_heading), approached at 1 / THESIS_HEADING_TIME_CONSTANT: with a yaw error near that heading
    # the command shows the heading itself, unclamped by the turn rate gain x speed.
    from dynamic_drive.control.laws import THESIS_HEADING_TIME_CONSTANT

    gain, speed = 0.2, 0.5
    ctrl = active_controller(gain=gain, max_angular_accel=1000.0)
    now, yaw, out = 0.0, 0.3, None
    while out is None or out.lateral_offset < 0.2:   # drift left of the line at 0.3 rad
        now += 0.02
        ctrl.on_euler(0.0, 0.0, yaw, now)
        out = ctrl.step(now)
    for _ in range(3):
        now += 0.02
        yaw = -0.27   # turned back towards the line, close to the recovery heading
        ctrl.on_euler(0.0, 0.0, yaw, now)
        out = ctrl.step(now)
        assert out.phase == "RECOVERING" and out.lateral_offset > 0.1
        heading = -math.sqrt(2.0 * gain * out.lateral_offset)
        expected = max(-gain * speed, min(gain * speed, (heading - yaw) / THESIS_HEADING_TIME_CONSTANT))
        assert abs(expected) < gain * speed   # not at the turn-rate limit: the heading shows
        assert out.angular == pytest.approx(expected, abs=1e-12)


def test_line_mode_never_heads_more_than_1_2_rad_off_its_line():
    # Far off the line the Stanley heading atan(k_cross e / (k_soft + |v|)) nears 90 degrees; it is held to
    # 1.2 rad, and the command is k_heading x that heading (max_angular raised so that it shows).
    ctrl = active_controller(mode="line", max_angular=10.0, max_angular_accel=1000.0, ki_cross=0.0, k_roll=0.0)
    ctrl.step(0.0)
    ctrl.on_odom(1.0, 100.0, 0.02)   # 100 m left of the line along +x
    ctrl.on_euler(0.0, 0.0, 0.0, 0.02)
    out = ctrl.step(0.02)
    assert out.lateral_offset == pytest.approx(100.0)
    assert out.angular == pytest.approx(-2.0 * 1.2)


def gnss_controller(lever=(0.0, 0.0, 0.755), control=None, **overrides):
    from dynamic_drive.geodesy import LocalEnu

    datum = LocalEnu(40.2069, -8.4254, 60.0)
    from dynamic_drive.control.gnss_pose import GnssPoseConfig

    config = ControllerConfig.from_values(autostart=True, mode="line", speed=0.5, pose_source="gnss",
                                          sensor_timeout=0.2, **(control or {}))
    ctrl = StraightLineController(dataclasses.replace(config, gnss=GnssPoseConfig(**overrides)))
    ctrl.set_yaw_initial(0.0)

    def fix(east, north, now, variance=1e-4):
        from dynamic_drive.control.gnss_pose import FixInput

        latitude, longitude, altitude = datum.to_geodetic(east, north, lever[2])
        return ctrl.on_fix(FixInput(now, now, "navsat_link", 2, latitude, longitude, altitude, variance, variance,
                                    2), lever)
    return ctrl, fix


def test_the_antennas_lever_arm_turns_with_the_measured_yaw_not_the_held_one():
    # The robot stands, turned 0.5 rad from its yaw_initial, its antenna 0.3 m behind the base: the thesis's
    # hold publishes yaw = yaw_initial (0) while commanded to stand. Turned by that held yaw the antenna's
    # offset would put the base 0.15 m off where it stands, and the slip estimate would see it move sideways.
    lever, heading = (-0.3, 0.0, 0.755), 0.5
    antenna = (lever[0] * math.cos(heading), lever[0] * math.sin(heading))
    ctrl, fix = gnss_controller(lever)
    standing = None
    for k in range(60):
        now = 0.02 * k
        held = heading if k < 30 else 0.0   # the hold begins half-way
        ctrl.on_euler(0.0, 0.0, held, now, heading)
        if k % 5 == 0:
            assert fix(antenna[0], antenna[1], now) == ""
            standing = standing or ctrl.gnss.position()   # (the frame's origin is the first fix's antenna)
    assert ctrl.gnss.position() == pytest.approx(standing, abs=1e-6)
    slip = ctrl.slip_estimate(1.18)
    assert slip.valid and slip.lateral_velocity == pytest.approx(0.0, abs=1e-6)


def test_line_mode_on_gnss_holds_the_line_of_the_fixes_and_stops_when_they_stop():
    from dynamic_drive.control.states import GNSS_STALE

    ctrl, fix = gnss_controller()
    ctrl.on_euler(0.0, 0.0, 0.0, 0.0)
    assert ctrl.step(0.0).stop_reason == GNSS_STALE   # no fix yet
    assert fix(0.0, 0.0, 0.05) == ""
    ctrl.on_euler(0.0, 0.0, 0.0, 0.06)
    assert ctrl.step(0.06).linear == 0.5
    # The fixes say it is 0.2 m left of its line (north of the east-pointing line): it steers right.
    assert fix(0.05, 0.2, 0.1) == ""
    ctrl.on_euler(0.0, 0.0, 0.0, 0.1)
    out = ctrl.step(0.1)
    assert out.lateral_offset == pytest.approx(0.2, abs=1e-6) and out.angular < 0.0
    ctrl.on_euler(0.0, 0.0, 0.0, 0.4)
    assert ctrl.step(0.4).stop_reason == GNSS_STALE   # 0.3 s without a fix
    assert ctrl.stale_inputs(0.4) == ("fix",)


@pytest.mark.parametrize("ground_speed", [0.5, 0.0])
def test_line_mode_on_gnss_steers_back_to_its_line_only_while_the_ground_carries_it(ground_speed):
    # The fixes put the robot 0.2 m left of its line after 1.5 s of driving; odometry (its wheels) says 0.5 m/s
    # along it. Moving over the ground as fast, it steers back right; standing on its spinning wheels (a stall
    # on a climb), turning would move it nowhere but sideways: it holds its heading.
    ctrl, fix = gnss_controller()
    out = None
    for k in range(76):
        now = 0.02 * k
        ctrl.on_euler(0.0, 0.0, 0.0, now)
        ctrl.on_odom(0.5 * now, 0.0, now)
        if k % 5 == 0:
            assert fix(ground_speed * now, 0.2 * min(now, 0.1) / 0.1, now) == ""
        out = ctrl.step(now)
    assert out.linear == 0.5 and out.lateral_offset == pytest.approx(0.2, abs=1e-6)
    slip = ctrl.slip_estimate(1.5)
    assert slip.valid and slip.forward_velocity == pytest.approx(ground_speed, abs=1e-6)
    if ground_speed:
        assert out.angular < -0.1
    else:
        assert out.angular == pytest.approx(0.0, abs=1e-9)


def sliding_east(sigma, k_slip, tilt_correction=True):
    """Driving east at 0.5 m/s on its wheels for 1.5 s, level, while fixes of ``sigma`` (m) see the robot slide
    north (left) at 0.05 m/s: the last tick's output and slip estimate."""
    ctrl, fix = gnss_controller(control={"k_slip": k_slip}, gnss_tilt_correction=tilt_correction)
    for k in range(76):
        now = 0.02 * k
        ctrl.on_euler(0.0, 0.0, 0.0, now)
        ctrl.on_odom(0.5 * now, 0.0, now)
        if k % 5 == 0:
            assert fix(0.5 * now, 0.05 * now, now, sigma ** 2) == ""
        out = ctrl.step(now)
    return out, ctrl.slip_estimate(1.5)


@pytest.mark.parametrize("sigma, tilt_correction, trusted", [
    (0.01, True, True), (0.02, True, True), (0.03, True, False), (0.3, True, False), (0.01, False, False)])
def test_line_mode_on_gnss_takes_out_the_slip_angle_only_from_precise_tilt_corrected_fixes(sigma, tilt_correction,
                                                                                          trusted):
    # With fixes as precise as RTK's the heading turns right by the slip angle, atan2(0.05, 0.5), on top of the
    # offset's correction (the same with and without it: the difference is the feed-forward alone); with a float
    # solution's, or without the tilt correction (the mast's lean would read as slip), the roll feed-forward
    # (level here: none) stays.
    out, slip = sliding_east(sigma, 1.0, tilt_correction)
    without, _ = sliding_east(sigma, 0.0, tilt_correction)
    assert slip.valid and slip.slip_angle == pytest.approx(math.atan2(0.05, 0.5), abs=1e-6)
    assert out.lateral_offset == without.lateral_offset > 0.0 and without.angular < 0.0
    k_heading = ControllerConfig().line.k_heading
    assert out.angular - without.angular == pytest.approx(-k_heading * math.atan2(0.05, 0.5) if trusted else 0.0,
                                                          abs=1e-3)


def test_gnss_fallback_drives_on_odometry_from_the_last_fix():
    ctrl, fix = gnss_controller(gnss_fallback="odom")
    ctrl.on_euler(0.0, 0.0, 0.0, 0.0)
    ctrl.on_odom(10.0, 10.0, 0.0)
    assert fix(0.0, 0.0, 0.0) == ""
    ctrl.step(0.0)
    for k in range(1, 30):   # 0.58 s of odometry only, 0.5 m/s east
        now = 0.02 * k
        ctrl.on_euler(0.0, 0.0, 0.0, now)
        ctrl.on_odom(10.0 + 0.5 * now, 10.0, now)
        out = ctrl.step(now)
    assert out.stop_reason == "" and out.distance == pytest.approx(0.5 * 0.58, abs=1e-6)
    assert ctrl.stale_inputs(0.58) == ()


def test_a_stale_position_dead_reckons_on_from_the_last_fresh_one_not_from_the_start():
    # The robot goes at 0.3 m/s where 0.5 is commanded (slip): dead reckoning from the start would have it 10 m
    # along after 20 s; odometry says 6. When odometry then stops, the drive goes on from 6 m.
    from dynamic_drive.control.drive import DriveRequest

    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(mode="pid", speed=0.5, sensor_timeout=0.2)))
    ctrl.on_euler(0.0, 0.0, 0.0, 0.0)
    ctrl.on_odom(0.0, 0.0, 0.0, 0.0)
    assert ctrl.start(DriveRequest(distance=10.0), 0.0) == ""
    t = 0.0
    while t < 20.0:
        t = round(t + 0.02, 6)
        ctrl.on_euler(0.0, 0.0, 0.0, t)
        ctrl.on_odom(0.3 * t, 0.0, t, 0.0)
        assert ctrl.step(t).stop_reason == ""
    for _ in range(20):   # 0.4 s more, odometry silent: pid mode drives on its heading
        t = round(t + 0.02, 6)
        ctrl.on_euler(0.0, 0.0, 0.0, t)
        out = ctrl.step(t)
        assert out.stop_reason == "" and out.linear == 0.5
    # 6 m where the odometry last was, while it is still fresh (0.2 s), then 0.5 m/s for the 0.2 s since
    assert out.distance == pytest.approx(6.0 + 0.5 * 0.2, abs=0.02)



def test_a_drive_config_alone_is_refused_with_what_to_pass_instead():
    with pytest.raises(TypeError, match=r"ControllerConfig\(control=\.\.\.\)"):
        StraightLineController(ControlConfig(mode="pid"))
