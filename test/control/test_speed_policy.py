"""The terrain speed policy (control.speed_policy) and control2's core driving with it."""
import math

import pytest

from dynamic_drive.control.config import ControlConfig, ControllerConfig
from dynamic_drive.control.controller import StraightLineController
from dynamic_drive.control.drive import DriveRequest
from dynamic_drive.control.speed_policy import MEASURES, SpeedPolicyConfig, TerrainSpeed
from dynamic_drive.control.tilt import TiltConfig
from dynamic_drive.params import ParameterError

TERRAIN = SpeedPolicyConfig(speed_policy="terrain", min_speed=0.2, pitch_up_start=0.1, pitch_up_full=0.5,
                            pitch_down_start=0.0, pitch_down_full=0.2, roll_start=0.1, roll_full=0.3,
                            slip_start=0.05, slip_full=0.25, roughness_start=0.0, roughness_full=0.02,
                            speed_accel=100.0)


def test_constant_is_the_drives_speed_whatever_the_terrain():
    law = TerrainSpeed(SpeedPolicyConfig())
    assert law.speed(1.0, 0.5, -0.5, 1.0, 0.02) == 1.0


@pytest.mark.parametrize("roll, pitch, slip, expected", [
    (0.0, 0.0, 0.0, 1.0),                       # level: the drive's speed
    (0.0, -0.05, 0.0, 1.0),                     # climbing, short of pitch_up_start: still the drive's speed
    (0.0, -0.3, 0.0, 1.0 - 0.8 * 0.5),          # climbing (nose up, forward) half way from start to full
    (0.0, 0.1, 0.0, 1.0 - 0.8 * 0.5),           # descending half way to pitch_down_full (a tighter limit)
    (0.2, 0.0, 0.0, 1.0 - 0.8 * 0.5),           # rolled half way from roll_start to roll_full
    (-0.45, 0.0, 0.0, 0.2),                     # rolled past roll_full: min_speed
    (0.1, -0.1, 0.2, 1.0 - 0.8 * 0.75),         # the smallest factor wins: the slip's
])
def test_each_measure_scales_the_speed_down_to_min_speed_and_the_smallest_factor_wins(roll, pitch, slip, expected):
    law = TerrainSpeed(TERRAIN)
    assert law.speed(1.0, roll, pitch, slip, 0.02) == pytest.approx(expected)


@pytest.mark.parametrize("measure", MEASURES)
def test_a_start_not_below_its_full_is_refused_naming_it(measure):
    full = getattr(SpeedPolicyConfig(), measure + "_full")
    bad = SpeedPolicyConfig(speed_policy="terrain", **{measure + "_start": full})
    with pytest.raises(ParameterError, match="~{}_start".format(measure)):
        StraightLineController(ControllerConfig(control=ControlConfig(speed=1.0), speed_policy=bad))


def test_the_tilt_defaults_reach_min_speed_inside_the_tip_over_guard_but_a_climb_never_slows():
    """docs/reliability.md: a guard stop across a slope or downhill comes at a crawl, and a slope the robot holds
    well costs no speed; a climb costs none before the guard stops it."""
    law, guard = SpeedPolicyConfig(), TiltConfig()
    assert law.roll_full < guard.max_roll and law.pitch_down_full < guard.max_pitch
    assert law.roll_start <= guard.max_roll / 2 and law.pitch_down_start <= guard.max_pitch / 2
    assert law.pitch_up_start >= guard.max_pitch
    terrain = TerrainSpeed(SpeedPolicyConfig(speed_policy="terrain"))
    climbing = -guard.max_pitch   # nose up, driving forward, as steep as the guard lets it
    assert terrain.speed(1.0, 0.0, climbing, 0.0, 10.0) == 1.0
    assert terrain.speed(-1.0, 0.0, guard.max_pitch, 0.0, 10.0) == -1.0   # climbing in reverse


def test_in_reverse_climbing_is_nose_down_and_the_sign_stays():
    law = TerrainSpeed(TERRAIN)
    assert law.speed(-1.0, 0.0, 0.3, 0.0, 0.02) == pytest.approx(-(1.0 - 0.8 * 0.5))   # uphill backwards


def test_a_shaking_attitude_is_rough_ground():
    law = TerrainSpeed(TERRAIN)
    for k in range(25):   # 1 s at 25 Hz, roll flipping by 0.02 rad each time
        law.on_attitude(0.01 if k % 2 else -0.01, 0.0, k * 0.04)
    assert law.roughness() == pytest.approx(0.02)
    assert law.speed(1.0, 0.0, 0.0, 0.0, 0.02) == pytest.approx(0.2)
    law.on_attitude(float("nan"), 0.0, 1.0)   # ignored
    assert law.roughness() == pytest.approx(0.02)


def test_the_same_instant_again_is_no_change_and_a_clock_gone_back_starts_the_window_anew():
    law = TerrainSpeed(TERRAIN)
    law.on_attitude(0.0, 0.0, 0.0)
    for _ in range(30):   # a simulator holding its start republishes the t = 0 reading: nothing new
        law.on_attitude(0.0, 0.0, 0.0)
    law.on_attitude(0.02, 0.0, 0.04)
    assert law.roughness() == pytest.approx(0.02)   # one change of 0.02 rad, not diluted by the repeats
    law.on_attitude(0.5, 0.5, 0.01)   # the clock went back: no change measured across the jump
    law.on_attitude(0.5, 0.5, 0.05)
    assert law.roughness() == 0.0


@pytest.mark.parametrize("rate", [10.0, 25.0, 50.0, 100.0, 30.0])
def test_the_roughness_of_the_same_shaking_is_the_same_at_any_imu_rate(rate):
    # roll and pitch swaying at 1 Hz by 0.05 and 0.03 rad: over 0.04 s steps the RMS change is the sway's RMS rate
    # times the step; between consecutive orientations a 100 Hz IMU would see a quarter of a 25 Hz one's.
    law = TerrainSpeed(TERRAIN)
    for k in range(int(3.0 * rate) + 1):
        t = 1.0 + k / rate
        law.on_attitude(0.05 * math.sin(2.0 * math.pi * t), 0.03 * math.cos(2.0 * math.pi * t), t)
    rms_rate = 2.0 * math.pi * math.sqrt((0.05 ** 2 + 0.03 ** 2) / 2.0)   # rad/s, of the sway's two angles
    assert law.roughness() == pytest.approx(rms_rate * TERRAIN.roughness_step, rel=0.05)


def test_at_an_imu_period_equal_to_the_step_every_orientation_begins_a_change():
    law = TerrainSpeed(TERRAIN)
    for k in range(26):   # 25 Hz stamps through floats, as a bag's or a clock's are
        law.on_attitude(0.001 * k, 0.0, round(1e9 * (0.7 + k * 0.04)) / 1e9)
    assert len(law._changes) == 25 and law.roughness() == pytest.approx(0.001)


def test_the_speed_changes_no_faster_than_speed_accel():
    law = TerrainSpeed(SpeedPolicyConfig(speed_policy="terrain", min_speed=0.2, roll_full=0.3, speed_accel=0.5))
    assert law.speed(1.0, 0.0, 0.0, 0.0, 0.02) == 1.0
    assert law.speed(1.0, 0.5, 0.0, 0.0, 0.02) == pytest.approx(1.0 - 0.5 * 0.02)
    law.reset()                                   # a new drive starts from its target
    assert law.speed(1.0, 0.5, 0.0, 0.0, 0.02) == pytest.approx(0.2)


def test_a_min_speed_above_the_drives_is_refused_naming_it():
    with pytest.raises(ParameterError, match="~min_speed"):
        StraightLineController(ControllerConfig(control=ControlConfig(speed=0.1), speed_policy=TERRAIN))
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(speed=0.5, mode="pid"), speed_policy=TERRAIN))
    ctrl.on_euler(0.0, 0.0, 0.0, 0.0)
    assert "~min_speed" in ctrl.start(DriveRequest(distance=1.0, speed=0.1), 0.0)


@pytest.mark.parametrize("mode", ["thesis", "pid", "line", "listing"])
def test_every_mode_drives_slower_up_a_slope_with_the_terrain_policy(mode):
    ctrl = StraightLineController(ControllerConfig(control=ControlConfig(autostart=True, mode=mode, speed=1.0),
                                                   speed_policy=TERRAIN))
    ctrl.set_yaw_initial(0.0)
    t = 0.0
    for _ in range(5):
        ctrl.on_euler(0.0, -0.3, 0.0, t)   # climbing
        ctrl.on_odom(t, 0.0, t)
        out = ctrl.step(t)
        t += 0.02
    assert out.linear == pytest.approx(0.6) and math.isfinite(out.angular)
