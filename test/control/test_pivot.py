"""A turn in place to a heading (a PIVOT drive, DriveStraight's line 3): the coverage turns' corners. It turns
the short way at ~pivot_rate, never moves forward, stops within ~pivot_tolerance, and stops as a drive stops."""
import math

import pytest

from dynamic_drive import params
from dynamic_drive.control.config import ControllerConfig
from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.control.drive import PIVOT, DriveRequest
from dynamic_drive.control.states import HEADING_REACHED, PIVOTING, STOPPED
from dynamic_drive.geometry import angle_diff

DT = 0.02


def turn(heading, start_yaw=0.0, mode="pid", seconds=20.0, **values):
    """Drive a pivot on a robot whose yaw follows the command exactly; (its outputs, the final yaw)."""
    core = StraightLineController(params.replace(ControllerConfig(), mode=mode, **values))
    yaw, t = start_yaw, 0.0
    core.on_euler(0.0, 0.0, yaw, t)
    assert core.start(DriveRequest(0.0, line=PIVOT, heading=heading), t) == ""
    outputs = []
    while t < seconds:
        t += DT
        core.on_euler(0.0, 0.0, yaw, t)
        out = core.step(t)
        outputs.append(out)
        yaw += out.angular * DT
        if out.phase == STOPPED:
            break
    return outputs, yaw, core


@pytest.mark.parametrize("mode", ["thesis", "pid", "line", "listing"])
@pytest.mark.parametrize("heading", [1.2, -2.0, math.pi / 2])
def test_a_pivot_reaches_its_heading_in_place_in_every_mode(mode, heading):
    outputs, yaw, core = turn(heading, mode=mode)
    assert outputs[-1].stop_reason == HEADING_REACHED
    assert abs(angle_diff(yaw, heading)) <= ControllerConfig().pivot.pivot_tolerance + 1e-9
    assert all(out.linear == 0.0 for out in outputs)
    assert {out.phase for out in outputs[:-1]} == {PIVOTING}
    assert max(abs(out.angular) for out in outputs) <= ControllerConfig().pivot.pivot_rate + 1e-9
    assert core.take_end().succeeded


def test_a_pivot_turns_the_short_way_across_pi():
    outputs, _, _ = turn(-3.0, start_yaw=3.0)   # 0.28 rad anticlockwise, not 6 rad clockwise
    assert all(out.angular >= 0.0 for out in outputs) and len(outputs) * DT < 3.0


def test_a_pivot_stops_on_e_stop_and_refuses_a_nan_heading():
    core = StraightLineController(params.replace(ControllerConfig(), mode="pid"))
    core.on_euler(0.0, 0.0, 0.0, 0.0)
    assert "NaN" in core.start(DriveRequest(0.0, line=PIVOT, heading=float("nan")), 0.0)
    assert core.start(DriveRequest(0.0, line=PIVOT, heading=1.0), 0.0) == ""
    core.set_e_stop(True)
    core.on_euler(0.0, 0.0, 0.0, DT)
    out = core.step(DT)
    assert (out.phase, out.stop_reason, out.angular) == (STOPPED, "e_stop", 0.0)


def test_a_pivot_without_fresh_orientation_stops():
    core = StraightLineController(params.replace(ControllerConfig(), mode="pid"))
    core.on_euler(0.0, 0.0, 0.0, 0.0)
    assert core.start(DriveRequest(0.0, line=PIVOT, heading=1.0), 0.0) == ""
    out = core.step(1.0)   # euler_angles silent for 1 s, beyond ~sensor_timeout
    assert out.stop_reason == "euler_angles_stale"


def test_a_goal_after_standing_still_starts_from_the_measured_yaw_not_the_held_one():
    """euler_angles holds its published yaw at yaw_initial while the robot stands (between a mission's goals):
    a pivot and the next line start from the IMU's own yaw."""
    core = StraightLineController(params.replace(ControllerConfig(), mode="pid"))
    core.on_euler(0.0, 0.0, 0.0, 0.0, 1.0)   # held at yaw_initial 0, truly headed 1.0 rad
    assert core.start(DriveRequest(0.0, line=PIVOT, heading=1.0), 0.0) == ""
    core.on_euler(0.0, 0.0, 0.0, DT, 1.0)
    assert core.step(DT).stop_reason == HEADING_REACHED   # already there
    core.on_euler(0.0, 0.0, 0.0, 2.0, 1.0)
    assert core.start(DriveRequest(5.0), 2.0) == ""          # along the heading it has now
    assert core.progress.heading == pytest.approx(1.0)
