"""The tip-over guard (control.tilt) and how control2's core uses it: a stop within one control period of
crossing a limit, no drive while tilted, the hysteresis, a new goal after a goal's tilt stop."""
import math

import pytest

from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.control.drive import DriveRequest
from dynamic_drive.control.tilt import TiltConfig, TiltGuard
from dynamic_drive.simulation.robots import ROBOTS, tilt_limits

LIMITS = TiltConfig(max_roll=0.5, max_pitch=0.4, tilt_hysteresis=0.05)
PERIOD = 0.02   # s, control2's 50 Hz


def test_the_guard_trips_past_either_limit_and_lets_go_only_inside_by_the_hysteresis():
    guard = TiltGuard(LIMITS)
    assert not guard.update(0.49, -0.39)
    assert guard.update(0.51, 0.0)                 # roll past 0.5
    assert guard.update(0.47, 0.0)                 # back under the limit, not by the hysteresis yet
    assert not guard.update(0.44, 0.0)
    assert guard.update(0.0, -0.41)                # pitch past 0.4, nose up
    assert guard.update(float("nan"), 0.0)         # a non-finite orientation changes nothing
    assert not guard.update(0.0, 0.34)


def test_a_hysteresis_as_large_as_a_limit_is_refused_by_name():
    with pytest.raises(ValueError, match="~tilt_hysteresis"):
        TiltGuard(TiltConfig(max_roll=0.3, max_pitch=0.4, tilt_hysteresis=0.3))


def test_a_goal_stops_the_tick_after_the_tilt_crosses_and_needs_a_new_goal_once_back_inside():
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(mode="pid", speed=0.5, stop_hold=0.1),
                                                   tilt=LIMITS))
    ctrl.on_euler(0.0, 0.0, 0.0, 0.0)
    ctrl.on_odom(0.0, 0.0, 0.0)
    assert ctrl.start(DriveRequest(distance=100.0), 0.0) == ""
    t, roll = 0.0, 0.0
    while roll <= LIMITS.max_roll:                 # the robot rolls onto a steepening cross slope
        out = ctrl.step(t)
        assert out.linear == 0.5, "stopped at roll {:.3f} inside the limit".format(roll)
        t += PERIOD
        roll += 0.013
        ctrl.on_euler(roll, 0.0, 0.0, t)
        ctrl.on_odom(0.5 * t, 0.0, t)
    out = ctrl.step(t)                             # the first tick after the orientation beyond the limit
    assert (out.linear, out.angular, out.stop_reason) == (0.0, 0.0, "tilt")
    end = ctrl.take_end()
    assert end is not None and end.stop_reason == "tilt" and not end.succeeded
    refusal = ctrl.start(DriveRequest(distance=1.0), t)
    assert "tilted" in refusal and "roll" in refusal
    for roll in (0.47, 0.40):                      # back inside: the drive stays ended until a new goal
        t += PERIOD
        ctrl.on_euler(roll, 0.0, 0.0, t)
        ctrl.on_odom(0.5 * t, 0.0, t)
        assert ctrl.step(t).linear == 0.0
    assert ctrl.start(DriveRequest(distance=1.0), t) == ""
    assert ctrl.step(t + PERIOD).linear == 0.5


def test_autostart_holds_while_tilted_and_resumes_inside_the_hysteresis_like_e_stop():
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode="thesis", speed=0.5),
                                                   tilt=LIMITS))
    ctrl.set_yaw_initial(0.0)
    ctrl.on_euler(0.0, 0.6, 0.0, 0.0)             # tilted from the start: autostart does not drive
    assert ctrl.step(0.0).stop_reason == "tilt"
    ctrl.on_euler(0.0, 0.37, 0.0, PERIOD)
    assert ctrl.step(PERIOD).stop_reason == "tilt"
    ctrl.on_euler(0.0, 0.3, 0.0, 2 * PERIOD)
    assert ctrl.step(2 * PERIOD).linear == 0.5


@pytest.mark.parametrize("mode", ["thesis", "pid", "line", "listing"])
def test_every_mode_stops_when_tilted(mode):
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode=mode, speed=0.5),
                                                   tilt=LIMITS))
    ctrl.set_yaw_initial(0.0)
    ctrl.on_euler(-0.55, 0.0, 0.0, 0.0)
    ctrl.on_odom(0.0, 0.0, 0.0)
    out = ctrl.step(0.0)
    assert (out.linear, out.angular, out.stop_reason) == (0.0, 0.0, "tilt")


def test_the_defaults_are_the_huskys_limits_from_its_description():
    roll, pitch = tilt_limits(ROBOTS["husky"])
    assert (TiltConfig().max_roll, TiltConfig().max_pitch) == (round(roll, 2), round(pitch, 2))
    assert math.radians(45.0) < roll / (2.0 / 3.0) < math.radians(55.0)   # its static tip-over roll


def test_the_docs_table_of_tilt_limits_is_the_robots():
    import os

    from dynamic_drive.simulation.robots import tip_over_angles

    docs = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "docs")
    with open(os.path.join(docs, "reliability.md")) as handle:
        text = handle.read()
    for name, spec in ROBOTS.items():
        (tip_roll, tip_pitch), (max_roll, max_pitch) = tip_over_angles(spec), tilt_limits(spec)
        row = "| {} | {:.1f} | {:.1f} | {:.3f} | {} |".format(
            name, math.degrees(tip_roll), math.degrees(tip_pitch), max_roll,
            "{:.3f}".format(max_pitch) if max_pitch > 0.0 else "-")
        assert row in text, row
