"""control2's GNSS pose source (control.gnss_pose): the mast's lever arm removed, odometry between fixes, and
every bad fix refused by name."""
import math

import pytest

from dynamic_drive.control.gnss_pose import (
    COVARIANCE_UNKNOWN,
    INVALID_POSITION,
    JUMP,
    NO_FIX,
    NO_FRAME,
    NO_TRANSFORM,
    NOT_NEWER,
    SIGMA_TOO_LARGE,
    FixInput,
    GnssPose,
    GnssPoseConfig,
)
from dynamic_drive.geodesy import LocalEnu
from dynamic_drive.simulation.gnss import WORLD_DATUM

DATUM = LocalEnu(*WORLD_DATUM)
MAST = (0.0, 0.0, 0.755)


def fix_at(east, north, up=0.0, stamp=1.0, **changes):
    latitude, longitude, altitude = DATUM.to_geodetic(east, north, up)
    fields = dict(stamp=stamp, arrival=stamp + 0.05, frame="navsat_link", status=2, latitude=latitude,
                  longitude=longitude, altitude=altitude, variance_east=1e-4, variance_north=1e-4, covariance_type=2)
    fields.update(changes)
    return FixInput(**fields)


def pose(tilt=True):
    gnss = GnssPose(GnssPoseConfig(gnss_max_sigma=0.5, gnss_max_speed=3.0, gnss_tilt_correction=tilt))
    gnss.on_attitude(0.0, 0.0, 0.0, 0.0)
    return gnss


def test_the_mast_lean_on_a_cross_slope_is_taken_out_with_tilt_correction_only():
    roll = math.atan(0.22)   # location 4's 22 % cross slope: the left side up, the mast leans right (-y)
    lean = MAST[2] * math.sin(roll)
    for tilt, expected in ((True, 0.0), (False, -lean)):
        gnss = pose(tilt)
        assert gnss.on_fix(fix_at(0.0, 0.0, MAST[2], stamp=1.0), MAST) == ""   # level: the frame's origin
        assert gnss.position() == pytest.approx((0.0, 0.0), abs=1e-9)
        # The base stays; rolled, the antenna is where the leaning mast puts it.
        gnss.on_attitude(roll, 0.0, 0.0, 1.05)
        assert gnss.on_fix(fix_at(0.0, -lean, MAST[2] * math.cos(roll), stamp=1.1), MAST) == ""
        east, north = gnss.position()
        assert east == pytest.approx(0.0, abs=1e-6) and north == pytest.approx(expected, abs=1e-6)


def test_the_lever_arm_is_turned_by_the_attitude_at_the_fixs_stamp_not_at_its_arrival():
    gnss = pose()
    assert gnss.on_fix(fix_at(0.0, 0.0, MAST[2], stamp=0.9), MAST) == ""   # level: the frame's origin
    # The mast rocks: rolled right, then level 0.05 s later, when the fix measured while it leant arrives.
    roll = 0.1
    gnss.on_attitude(roll, 0.0, 0.0, 1.0)
    gnss.on_attitude(0.0, 0.0, 0.0, 1.05)
    lean = MAST[2] * math.sin(roll)
    assert gnss.on_fix(fix_at(0.0, -lean, MAST[2] * math.cos(roll), stamp=1.0), MAST) == ""
    assert gnss.position() == pytest.approx((0.0, 0.0), abs=1e-6)   # the base, not the antenna's lean
    # between attitudes, the attitude in between; the yaw, too, for the slip estimate's heading
    gnss.on_attitude(0.0, 0.0, 0.2, 1.15)
    assert gnss.yaw_at(1.1) == pytest.approx(0.1)
    assert gnss.yaw_at(0.0) == pytest.approx(0.0) and gnss.yaw_at(9.0) == pytest.approx(0.2)
    # the clock going back forgets the history
    gnss.on_attitude(0.0, 0.0, -0.3, 0.5)
    assert gnss.yaw_at(1.1) == pytest.approx(-0.3)


def test_between_fixes_odometry_moves_the_last_fix_on_from_its_stamp():
    gnss = pose()
    gnss.on_odom(0.9, 5.0, 5.0, None)
    gnss.on_odom(1.0, 5.0, 5.0, None)
    assert gnss.on_fix(fix_at(0.0, 0.0, MAST[2]), MAST) == ""
    gnss.on_odom(1.5, 5.5, 5.0, None)   # half a metre on along odometry's x (= east: it shares the heading)
    assert gnss.position() == pytest.approx((0.5, 0.0), abs=1e-6)


def test_odometrys_own_heading_is_turned_into_the_imus():
    gnss = pose()
    gnss.on_attitude(0.0, 0.0, math.pi / 2.0, 0.0)   # heading north in ENU
    gnss.on_odom(1.0, 0.0, 0.0, 0.0)            # while odometry says its own x
    assert gnss.on_fix(fix_at(0.0, 0.0, MAST[2]), MAST) == ""
    gnss.on_odom(2.0, 1.0, 0.0, 0.0)
    assert gnss.position() == pytest.approx((0.0, 1.0), abs=1e-6)


@pytest.mark.parametrize("changes, lever, reason", [
    (dict(latitude=math.nan), MAST, INVALID_POSITION),
    (dict(latitude=95.0), MAST, INVALID_POSITION),
    (dict(frame=""), MAST, NO_FRAME),
    ({}, None, NO_TRANSFORM),
    (dict(status=-1), MAST, NO_FIX),
    (dict(covariance_type=0), MAST, COVARIANCE_UNKNOWN),
    (dict(variance_east=-1.0), MAST, "bad_covariance"),
    (dict(variance_north=math.nan), MAST, "bad_covariance"),
    (dict(variance_east=1.0), MAST, SIGMA_TOO_LARGE),
])
def test_a_bad_fix_is_refused_and_counted_by_its_reason(changes, lever, reason):
    gnss = pose()
    assert gnss.on_fix(fix_at(0.0, 0.0, **changes), lever) == reason
    assert gnss.refused[reason] == 1 and gnss.position() is None


def test_a_fix_before_any_attitude_is_refused_as_such():
    gnss = GnssPose(GnssPoseConfig())
    assert gnss.on_fix(fix_at(0.0, 0.0), MAST) == "no_attitude"


def test_time_going_backwards_and_a_jump_are_refused():
    gnss = pose()
    assert gnss.on_fix(fix_at(0.0, 0.0, MAST[2], stamp=10.0), MAST) == ""
    assert gnss.on_fix(fix_at(0.1, 0.0, MAST[2], stamp=9.0), MAST) == NOT_NEWER
    assert gnss.on_fix(fix_at(50.0, 0.0, MAST[2], stamp=10.2), MAST) == JUMP   # 50 m in 0.2 s
    assert gnss.on_fix(fix_at(0.3, 0.0, MAST[2], stamp=10.2), MAST) == ""      # 1.5 m/s: a robot can
    assert gnss.position() == pytest.approx((0.3, 0.0), abs=1e-6)


@pytest.mark.parametrize("distance, refused", [(1.15, False), (1.25, True)])
def test_a_jump_is_what_the_speed_limit_and_three_sigma_of_both_fixes_cannot_reach(distance, refused):
    # gnss_max_speed 3 m/s over 0.2 s and 3 sigma of each 0.1 m fix: 0.6 + 0.6 = 1.2 m reach.
    gnss = pose()
    sigma = dict(variance_east=0.01, variance_north=0.01)
    assert gnss.on_fix(fix_at(0.0, 0.0, MAST[2], stamp=10.0, **sigma), MAST) == ""
    assert gnss.on_fix(fix_at(distance, 0.0, MAST[2], stamp=10.2, **sigma), MAST) == (JUMP if refused else "")
