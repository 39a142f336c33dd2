"""Each control law on its own: its command for one tick, and the state it owns (reset, halt)."""
import math

import pytest

from dynamic_drive import params
from dynamic_drive.control.config import CONTROL_MODES, ControlConfig, ControllerConfig
from dynamic_drive.control.laws import (
    LAWS,
    LINE_MAX_HEADING,
    LawInputs,
    LineLaw,
    ListingLaw,
    PidLaw,
    ThesisLaw,
    carried_share,
    clamp,
)
from dynamic_drive.control.slip import NOT_OBSERVABLE, SlipEstimate
from dynamic_drive.control.states import DEVIATION, RECOVERING, STRAIGHT, TRACKING

CFG = ControllerConfig.from_values(speed=0.5)


def tick(now=1.0, dt=0.02, speed=0.5, roll=0.0, yaw=0.0, yaw_initial=0.0, lateral=0.0, carried=1.0,
         slip_angle=math.nan):
    return LawInputs(now, dt, speed, roll, yaw, yaw_initial, yaw - yaw_initial, lateral, carried, slip_angle)


def ground(forward, wheel, valid=True):
    """A GNSS slip estimate of a base moving ``forward`` m/s over the ground, its wheels at ``wheel`` m/s."""
    return SlipEstimate(0.0, 0.0, 0.0, "gnss", valid, 1.0, forward, wheel)


@pytest.mark.parametrize("forward, wheel, speed, share", [
    (0.5, 0.5, 0.5, 1.0),       # carried along as its wheels turn
    (0.25, 0.5, 0.5, 1.0),      # half the wheels' speed over the ground: still in full
    (0.125, 0.5, 0.5, 0.5),     # a quarter: half of it
    (0.0, 0.5, 0.5, 0.0),       # standing on spinning wheels
    (-0.1, 0.5, 0.5, 0.0),      # sliding back
    (-0.5, 0.5, -0.5, 1.0),     # reversing as commanded
    (0.1, 0.5, -0.5, 0.0),      # reversing uphill, sliding down forwards
])
def test_line_modes_offset_correction_acts_as_far_as_the_ground_carries_the_robot(forward, wheel, speed, share):
    assert carried_share(ground(forward, wheel), speed) == pytest.approx(share)


@pytest.mark.parametrize("estimate", [NOT_OBSERVABLE, ground(0.0, 0.5, valid=False), ground(0.0, 0.01),
                                      ground(float("nan"), 0.5), ground(0.0, float("nan"))])
def test_where_the_ground_velocity_is_not_known_the_correction_acts_in_full(estimate):
    assert carried_share(estimate, 0.5) == 1.0


def test_a_robot_its_wheels_do_not_carry_holds_its_heading_and_its_integral_whatever_its_offset():
    cfg = ControllerConfig.from_values(speed=0.5, k_roll=0.3)
    law = LineLaw()
    law.command(tick(lateral=0.4), cfg)
    learnt = law.integral
    stalled = [law.command(tick(lateral=offset, yaw=0.05, roll=0.1, carried=0.0), cfg) for offset in (0.4, 2.0)]
    assert law.integral == learnt
    # the heading kept is the roll feed-forward's alone; the yaw error is still turned back
    expected = cfg.line.k_heading * (cfg.line.k_roll * math.sin(0.1) - 0.05)
    assert stalled == [(0.5, pytest.approx(expected)), (0.5, pytest.approx(expected))]
    half = LineLaw().command(tick(lateral=0.4, carried=0.5), cfg)[1]
    full = LineLaw().command(tick(lateral=0.4), cfg)[1]
    assert half == pytest.approx(full / 2.0, rel=0.05)


def test_every_mode_has_its_law():
    (mode,) = [spec for spec in params.specs(ControlConfig) if spec.name == "mode"]
    assert set(LAWS) == set(mode.choices) == set(CONTROL_MODES)


def test_pid_integral_is_its_own_and_reset_clears_it():
    law = PidLaw()
    for k in range(50):
        law.command(tick(now=0.02 * k, yaw=0.1), CFG)
    assert law.integral > 0.0
    law.halt()
    assert law.integral > 0.0   # a stale tick keeps what it learnt
    law.reset()
    assert (law.integral, law.yaw_rate_filtered) == (0.0, 0.0) and math.isnan(law.previous_yaw_error)
    assert law.phase == TRACKING


def test_line_integral_is_of_the_offset_and_reset_clears_it():
    law = LineLaw()
    for _ in range(10):
        law.command(tick(lateral=0.2), CFG)
    assert law.integral == pytest.approx(10 * 0.2 * 0.02)
    law.reset()
    assert law.integral == 0.0


def test_line_heading_is_clamped_far_off_the_line():
    cfg = ControllerConfig.from_values(speed=0.5, k_heading=1.0, ki_cross=0.0, k_roll=0.0)
    linear, angular = LineLaw().command(tick(lateral=1e6), cfg)
    assert (linear, angular) == (0.5, pytest.approx(-LINE_MAX_HEADING))


def test_thesis_law_turns_back_at_gain_times_speed_and_recovers_beyond_tolerance():
    law = ThesisLaw()
    _, angular = law.command(tick(yaw=0.3), CFG)
    assert law.phase == DEVIATION and angular == pytest.approx(-CFG.thesis.gain * 0.5)
    law.command(tick(yaw=0.0), CFG)
    assert law.phase == STRAIGHT
    law.command(tick(lateral=2.0 * CFG.thesis.tolerance), CFG)
    assert law.phase == RECOVERING
    law.reset()
    assert law.phase == STRAIGHT


def test_listing_halt_forgets_its_loops_but_not_its_phase():
    law = ListingLaw()
    law.command(tick(now=0.0, yaw=0.0), CFG)          # straight: its kept Twist is (speed, 0)
    law.command(tick(now=100.0, yaw=0.01), CFG)       # a deviation at a large clock: into its recovery loop
    assert law.recovering and law.phase == RECOVERING
    law.halt()
    assert (law.command_kept, law.recovering, law.deviation) == ((0.0, 0.0), False, 0.0)
    assert law.phase == RECOVERING
    law.reset()
    assert law.phase == STRAIGHT


@pytest.mark.parametrize("drive_speed", [0.5, -0.5])
def test_line_modes_roll_feed_forward_is_one_heading_uphill_at_any_speed(drive_speed):
    # A slip angle, not a sideways speed to cancel: the same heading when the terrain policy slows the robot
    # (test/simulation/test_contacts.py measures the premise).
    cfg = ControllerConfig.from_values(speed=0.5, k_heading=1.0, max_angular=10.0)
    roll = 0.3
    for speed in (drive_speed, drive_speed / 4):
        angular = LineLaw().command(tick(dt=0.0, speed=speed, roll=roll), cfg)[1]
        assert angular == pytest.approx(math.copysign(cfg.line.k_roll * math.sin(roll), drive_speed)), speed


@pytest.mark.parametrize("speed", [0.5, -0.5, 0.1])
@pytest.mark.parametrize("slip_angle", [0.1, -0.2])
def test_line_modes_slip_feed_forward_heads_the_ground_velocity_along_the_line(speed, slip_angle):
    # The yaw error the law turns to (k_heading 1, on the line, no integral): there the base's ground velocity,
    # its commanded speed along the base and |speed| tan(slip angle) to its left, has no component across the
    # line, in either direction of travel; the roll feed-forward is replaced, not added to.
    cfg = ControllerConfig.from_values(speed=0.5, k_heading=1.0, max_angular=10.0, k_slip=1.0)
    target = LineLaw().command(tick(dt=0.0, speed=speed, roll=0.3, slip_angle=slip_angle), cfg)[1]
    sideways = abs(speed) * math.tan(slip_angle)
    assert speed * math.sin(target) + sideways * math.cos(target) == pytest.approx(0.0, abs=1e-12)
    assert LineLaw().command(tick(dt=0.0, speed=speed, roll=0.3, slip_angle=slip_angle, carried=0.5),
                             cfg)[1] == pytest.approx(target / 2.0)
    assert LineLaw().command(tick(dt=0.0, speed=speed, slip_angle=slip_angle),
                             params.replace(cfg, k_slip=0.0))[1] == 0.0


def test_clamp_limits_both_ways_and_takes_a_nan_to_the_limit():
    assert (clamp(0.3, 1.0), clamp(1.5, 1.0), clamp(-1.5, 1.0), clamp(-1.0, 1.0)) == (0.3, 1.0, -1.0, -1.0)
    assert clamp(math.nan, 1.0) == 1.0 and clamp(math.inf, 1.0) == 1.0 and clamp(-math.inf, 1.0) == -1.0
