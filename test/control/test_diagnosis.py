"""control2's /diagnostics status from its core (control.diagnosis): the worst condition sets the level, and
every condition at that level is named."""
import dataclasses

from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.control.diagnosis import ERROR, OK, WARN, diagnose
from dynamic_drive.control.drive import DriveRequest
from dynamic_drive.control.gnss_pose import GnssPoseConfig
from dynamic_drive.control.slip import NOT_OBSERVABLE, SlipEstimate
from dynamic_drive.control.tilt import TiltConfig

SLIDING = SlipEstimate(0.3, 0.3, 0.0, "gnss", True)   # faster sideways than the default ~slip_warn
STALLED = SlipEstimate(0.0, 0.0, 0.9, "gnss", True, 1.0, 0.05, 0.5)   # over the ground at a tenth of its wheels


def driving(**config):
    core = StraightLineController(dataclasses.replace(ControllerConfig.from_values(mode="pid", speed=0.5, **config),
                                                      tilt=TiltConfig(max_roll=0.5)))
    core.on_euler(0.0, 0.0, 0.0, 0.0)
    assert core.start(DriveRequest(distance=10.0), 0.0) == ""
    core.step(0.0)
    return core


def test_idle_is_ok_and_says_what_it_knows():
    core = StraightLineController(ControllerConfig())
    status = diagnose(core, 1.0, "", "", NOT_OBSERVABLE)
    assert (status.level, status.message) == (OK, "idle")
    values = dict(status.values)
    assert values["euler_angles age (s)"] == "never" and values["goal"] == "none"
    assert values["slip"].endswith("(odometry, not valid)")
    assert "gnss fixes accepted" not in values


def test_stale_input_while_driving_is_an_error_that_a_warning_does_not_hide():
    core = driving()
    assert diagnose(core, 0.1, "", "g1", NOT_OBSERVABLE).level == OK
    status = diagnose(core, 5.0, "", "g1", SLIDING)   # the orientation is 5 s old, and it slides
    assert status.level == ERROR
    assert status.message == "driving on stale input: euler_angles"
    assert dict(status.values)["goal"] == "g1"


def test_sliding_and_tilted_are_warnings_named_together():
    core = driving()
    core.on_euler(0.6, 0.0, 0.0, 0.05)
    status = diagnose(core, 0.1, "", "", SLIDING)
    assert status.level == WARN
    assert "sliding sideways at 0.30 m/s" in status.message and "tilted beyond" in status.message
    assert dict(status.values)["tilt"].startswith("beyond the limits")


def test_a_gnss_core_reports_its_fixes():
    core = StraightLineController(ControllerConfig(control=ControlConfig(mode="line", pose_source="gnss"),
                                                   gnss=GnssPoseConfig()))
    values = dict(diagnose(core, 1.0, "gnss_stale", "", NOT_OBSERVABLE).values)
    assert values["gnss fixes accepted"] == "0" and values["gnss fixes refused: no_fix"] == "0"
    assert values["stop reason"] == "gnss_stale" and values["gnss sigma (m)"] == "none"


def test_a_robot_the_ground_does_not_carry_is_a_warning_that_says_what_line_mode_does_about_it():
    assert diagnose(driving(), 0.1, "", "", SLIDING).message.count("not carried") == 0
    status = diagnose(driving(), 0.1, "", "", STALLED)
    assert status.level == WARN
    assert status.message == "not carried by the ground: +0.05 m/s along its heading on wheels turning at 0.50 m/s"
    line = StraightLineController(ControllerConfig(control=ControlConfig(mode="line", speed=0.5)))
    line.on_euler(0.0, 0.0, 0.0, 0.0)
    line.on_odom(0.0, 0.0, 0.0)
    assert line.start(DriveRequest(distance=10.0), 0.0) == ""
    line.step(0.0)
    status = diagnose(line, 0.1, "", "", STALLED)
    assert status.level == WARN and status.message.endswith("; line mode's offset correction at 20%")
