"""The side-slip estimate (control.slip) and control2's core giving it from its GNSS fixes."""
import math

import pytest

from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.control.gnss_pose import FixInput, GnssPoseConfig
from dynamic_drive.control.slip import SlipConfig, SlipEstimator
from dynamic_drive.geodesy import LocalEnu
from dynamic_drive.simulation.gnss import WORLD_DATUM

DATUM = LocalEnu(*WORLD_DATUM)
RATE = 10.0   # fixes per s


def sliding(estimator, heading, forward, left, wheel, seconds=2.0):
    """Feed ``estimator`` a base moving at ``forward`` and ``left`` m/s in its own frame along ``heading`` rad,
    its wheels' odometry at ``wheel`` m/s; returns the last stamp."""
    c, s = math.cos(heading), math.sin(heading)
    for k in range(int(seconds * RATE) + 1):
        t = 1.0 + k / RATE
        east, north = (forward * c - left * s) * t, (forward * s + left * c) * t
        estimator.on_fix(t, east, north, heading, (wheel * c * t, wheel * s * t))
    return t


def test_a_base_sliding_sideways_on_a_heading_gives_its_lateral_speed_angle_and_wheel_slip():
    estimator = SlipEstimator(SlipConfig(slip_window=1.0))
    now = sliding(estimator, heading=0.3, forward=1.0, left=0.2, wheel=1.25)
    estimate = estimator.estimate(now + 0.05, max_age=0.2)
    assert estimate.valid and estimate.source == "gnss"
    assert estimate.lateral_velocity == pytest.approx(0.2, abs=1e-9)
    assert estimate.slip_angle == pytest.approx(math.atan2(0.2, 1.0), abs=1e-9)
    assert estimate.longitudinal_slip == pytest.approx((1.25 - 1.0) / 1.25, abs=1e-9)
    assert (estimate.forward_velocity, estimate.wheel_speed) == (pytest.approx(1.0, abs=1e-9),
                                                                pytest.approx(1.25, abs=1e-9))
    # the mean over the fixes of the last second (2.0 .. 3.0 s) describes its middle, not the newest fix
    assert estimate.stamp == pytest.approx(now - 0.5, abs=1e-9)


def test_in_reverse_the_slip_angle_keeps_its_side():
    estimator = SlipEstimator(SlipConfig())
    now = sliding(estimator, heading=-2.0, forward=-0.8, left=-0.1, wheel=0.8)
    estimate = estimator.estimate(now, max_age=0.2)
    assert estimate.slip_angle == pytest.approx(-math.atan2(0.1, 0.8), abs=1e-9)
    assert estimate.longitudinal_slip == pytest.approx(0.0, abs=1e-9)
    assert estimate.forward_velocity == pytest.approx(-0.8, abs=1e-9)   # signed: backwards


def test_stale_or_too_few_fixes_are_not_an_estimate():
    estimator = SlipEstimator(SlipConfig(slip_window=1.0))
    assert not estimator.estimate(0.0, 0.2).valid
    estimator.on_fix(1.0, 0.0, 0.0, 0.0, None)
    estimator.on_fix(1.3, 0.3, 0.0, 0.0, None)            # spans 0.3 s of a 1 s window
    assert not estimator.estimate(1.3, 0.2).valid
    now = sliding(estimator, 0.0, 1.0, 0.0, 1.0)
    assert estimator.estimate(now, 0.2).valid
    assert not estimator.estimate(now + 0.5, 0.2).valid   # the last fix 0.5 s old
    estimator.on_fix(now + 0.1, float("nan"), 0.0, 0.0, None)   # ignored
    estimator.on_fix(now - 1.0, 0.0, 0.0, 0.0, None)            # not after the last: ignored
    assert estimator.estimate(now, 0.2).valid


def test_without_gnss_the_core_says_slip_is_not_observable():
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, pose_source="odom")))
    estimate = ctrl.slip_estimate(1.0)
    assert (estimate.valid, estimate.source) == (False, "odometry")


def test_the_core_estimates_slip_from_the_fixes_it_accepts():
    ctrl = StraightLineController(ControllerConfig(
        control=ControlConfig(autostart=True, pose_source="gnss", sensor_timeout=0.3),
        gnss=GnssPoseConfig(gnss_max_sigma=0.5, gnss_max_speed=3.0)))
    heading, mast = 0.5, (0.0, 0.0, 0.7)
    for k in range(21):
        t = 1.0 + k / RATE
        along, left = 0.6 * t, 0.15 * t   # 0.6 m/s forward, 0.15 m/s to the left
        east = along * math.cos(heading) - left * math.sin(heading)
        north = along * math.sin(heading) + left * math.cos(heading)
        ctrl.on_euler(0.0, 0.0, heading, t)
        ctrl.on_odom(0.6 * t, 0.0, t, 0.0)
        latitude, longitude, altitude = DATUM.to_geodetic(east, north, mast[2])
        fix = FixInput(stamp=t, arrival=t + 0.05, frame="navsat_link", status=2, latitude=latitude,
                       longitude=longitude, altitude=altitude, variance_east=1e-4, variance_north=1e-4,
                       covariance_type=2)
        assert ctrl.on_fix(fix, mast) == ""
    estimate = ctrl.slip_estimate(t + 0.05)
    assert estimate.valid and estimate.lateral_velocity == pytest.approx(0.15, abs=1e-6)
    assert estimate.longitudinal_slip == pytest.approx(0.0, abs=1e-6)


def test_the_fixes_displacement_is_read_against_the_heading_at_the_middle_of_the_window():
    # The base goes straight east at 1 m/s while its heading swings from -0.2 to +0.2 rad across the window (a
    # turn that has not yet bent the path): against the window's mean heading, 0, that is no sideways motion.
    # Read against its first (or last) heading it would be 0.2 m/s of slip.
    estimator = SlipEstimator(SlipConfig(slip_window=1.0))
    for k in range(11):
        t = 1.0 + k / RATE
        estimator.on_fix(t, t, 0.0, -0.2 + 0.4 * k / 10, None)
    estimate = estimator.estimate(2.0, max_age=0.2)
    assert estimate.valid
    assert estimate.lateral_velocity == pytest.approx(0.0, abs=1e-9)
    assert estimate.forward_velocity == pytest.approx(1.0, abs=1e-9)
