"""The driven line on its own (control.line_progress): its start and direction from a request, progress read
from the position where it is fresh, dead-reckoned where it is not."""
import math

import pytest

from dynamic_drive.control.drive import AB, HEADING, HEADING_NOW, DriveRequest
from dynamic_drive.control.gnss_pose import GnssPoseConfig
from dynamic_drive.control.inputs import LatestInputs
from dynamic_drive.control.line_progress import LineProgress
from dynamic_drive.control.position import PositionSource
from dynamic_drive.control.slip import SlipConfig


def line_at(x=0.0, y=0.0):
    inputs = LatestInputs()
    inputs.on_odom(x, y, 0.0, None)
    return inputs, LineProgress(PositionSource(inputs, "odom", GnssPoseConfig(), SlipConfig()))


def test_an_ab_line_runs_from_a_to_b_and_a_heading_line_from_the_position():
    _, line = line_at()
    line.begin(DriveRequest(5.0, line=AB, a=(1.0, 1.0), b=(1.0, 3.0)), 0.3, None, (7.0, 7.0))
    assert line.origin == (1.0, 1.0) and line.direction == pytest.approx(math.pi / 2)
    assert line.heading == pytest.approx(math.pi / 2)
    line.begin(DriveRequest(5.0, line=HEADING, heading=0.4), 0.3, None, (7.0, 7.0))
    assert (line.origin, line.heading, line.direction) == ((7.0, 7.0), 0.4, 0.4)
    line.begin(DriveRequest(5.0, line=HEADING_NOW), 0.3, None, None)
    assert (line.origin, line.heading) == (None, 0.3)


def test_odometrys_own_yaw_reference_turns_the_line_in_odom_not_its_heading():
    _, line = line_at()
    # the IMU says 0.3 where odometry says 0.1: a line along the IMU's 0.5 runs along 0.3 in odom
    line.begin(DriveRequest(5.0, line=HEADING, heading=0.5), 0.3, 0.1, (0.0, 0.0))
    assert line.heading == 0.5 and line.direction == pytest.approx(0.3)
    line.begin(DriveRequest(5.0, line=AB, a=(0.0, 0.0), b=(1.0, 0.0)), 0.3, 0.1, (0.0, 0.0))
    assert line.direction == 0.0 and line.heading == pytest.approx(0.2)


def test_fresh_progress_is_measured_and_stale_progress_reckons_on_from_it():
    inputs, line = line_at()
    line.heading = 0.0
    line.anchor()
    inputs.on_odom(3.0, 0.4, 1.0, None)
    frame, distance, lateral = line.progress(True, True)
    assert frame == pytest.approx((3.0, 0.4)) and (distance, lateral) == pytest.approx((3.0, 0.4))
    assert line.progress(True, False)[2] == 0.0   # not measured: the (still zero) reckoned offset
    line.dead_reckon(0.5, math.pi / 6, 2.0)       # 1 m at 30 degrees off the line
    frame, distance, lateral = line.progress(False, True)
    assert frame is None
    assert distance == pytest.approx(3.0 + math.cos(math.pi / 6)) and lateral == pytest.approx(0.5)


def test_restart_forgets_the_start_and_the_reckoning_but_keeps_the_heading():
    _, line = line_at(2.0, 2.0)
    line.heading = 1.0
    line.anchor()
    line.dead_reckon(1.0, 0.0, 1.0)
    line.restart()
    assert (line.origin, line.direction, line.reckoned_distance, line.fresh_along) == (None, None, 0.0, None)
    assert line.heading == 1.0 and line.progress(False, True)[1:] == (0.0, 0.0)
