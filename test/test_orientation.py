"""The orientation core (orientation): tf agreement, bad input, deadband and hold, property tests."""
import math
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tf import transformations

from dynamic_drive.geometry import angle_diff
from dynamic_drive.orientation import (
    NO_ORIENTATION,
    NON_FINITE,
    NORM_OFF,
    ZERO_NORM,
    OrientationConfig,
    OrientationFilter,
    check_quaternion,
    euler_from_quaternion,
)

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)
TIME = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


def quat(roll: float, pitch: float, yaw: float) -> tuple:
    return tuple(transformations.quaternion_from_euler(roll, pitch, yaw, axes="sxyz"))


def random_quaternions(count: int, seed: int):
    rng = random.Random(seed)
    for _ in range(count):
        q = [rng.gauss(0.0, 1.0) for _ in range(4)]
        n = math.sqrt(sum(c * c for c in q))
        yield tuple(c / n for c in q)


def assert_same_euler(q: tuple) -> None:
    """Same angles as tf; within ~1e-6 rad of gimbal lock, where roll and yaw are ill-conditioned on their
    own, the same rotation (the two triples' matrices agree) and the same pitch."""
    expected = transformations.euler_from_quaternion(q, axes="sxyz")
    got = euler_from_quaternion(*q)
    if abs(abs(expected[1]) - math.pi / 2) > 1e-6 or max(abs(angle_diff(g, e)) for e, g in zip(expected, got)) < 1e-9:
        for e, g in zip(expected, got):
            assert abs(angle_diff(g, e)) < 1e-9, (q, expected, got)
    else:
        assert got[1] == pytest.approx(expected[1], abs=1e-9)
        # Both lose digits there (atan2 of two ~1e-12 entries; tf's own rotation error reaches ~4e-4): ours
        # must be about as close to the true rotation as tf's (bitwise equal where numpy sums like we do).
        m_true = transformations.quaternion_matrix(q)
        err_tf = abs(transformations.euler_matrix(*expected, axes="sxyz") - m_true).max()
        err_ours = abs(transformations.euler_matrix(*got, axes="sxyz") - m_true).max()
        assert err_ours <= max(2.0 * err_tf, 1e-3), (q, expected, got, err_tf, err_ours)


def test_matches_tf_on_random_quaternions():
    for q in random_quaternions(5000, seed=1):
        assert_same_euler(q)


def test_matches_tf_near_gimbal_lock():
    rng = random.Random(2)
    for _ in range(2000):
        pitch = math.copysign(math.pi / 2 - 10 ** rng.uniform(-12, -2), rng.uniform(-1, 1))
        q = quat(rng.uniform(-math.pi, math.pi), pitch, rng.uniform(-math.pi, math.pi))
        assert_same_euler(q)
    for sign in (1, -1):
        assert_same_euler(quat(0.3, sign * math.pi / 2, -1.1))   # exactly at the lock


def test_matches_tf_at_the_pi_seam():
    for k in range(-50, 51):
        yaw = math.pi + k * 1e-7
        q = quat(0.01, -0.02, yaw)
        assert_same_euler(q)
        assert -math.pi <= euler_from_quaternion(*q)[2] <= math.pi


@pytest.mark.parametrize("q, cov0, reason", [
    ((float("nan"), 0, 0, 1), 0.0, NON_FINITE),
    ((0, float("inf"), 0, 1), 0.0, NON_FINITE),
    ((0, 0, 0, 0), 0.0, ZERO_NORM),
    ((0, 0, 0, 2.0), 0.0, NORM_OFF),
    ((0, 0, 0, 0.5), 0.0, NORM_OFF),
    ((0, 0, 0, 1), -1.0, NO_ORIENTATION),
])
def test_bad_quaternions_are_rejected_and_counted(q, cov0, reason):
    core = OrientationFilter()
    assert core.on_imu(*q, cov0, now=1.0) is None
    assert core.rejected[reason] == 1
    assert core.dropped == 1 and core.yaw_initial is None
    assert check_quaternion(*q, cov0)[1] == reason


def test_slightly_non_unit_quaternion_is_normalised():
    q = quat(0.1, 0.2, 0.3)
    scaled = tuple(c * 1.02 for c in q)
    result = OrientationFilter().on_imu(*scaled, 0.0, now=0.0)
    assert result is not None
    assert (result.roll, result.pitch, result.yaw_measured) == pytest.approx((0.1, 0.2, 0.3), abs=1e-12)


def test_first_valid_message_captures_yaw_initial_and_reset_recaptures():
    core = OrientationFilter()
    assert core.on_imu(0, 0, 0, 0, 0.0, now=0.0) is None        # invalid first: nothing captured
    first = core.on_imu(*quat(0, 0, 0.5), 0.0, now=0.1)
    assert first.yaw_initial_captured and first.yaw_initial == pytest.approx(0.5)
    second = core.on_imu(*quat(0, 0, 0.7), 0.0, now=0.2)
    assert not second.yaw_initial_captured and second.yaw_initial == pytest.approx(0.5)
    core.request_reset()
    third = core.on_imu(*quat(0, 0, 0.7), 0.0, now=0.3)
    assert third.yaw_initial_captured and third.yaw_initial == pytest.approx(0.7)


def test_deadband_snaps_to_yaw_initial_exactly_and_only_inside():
    core = OrientationFilter(OrientationConfig(deadband=1e-5))
    y0 = core.on_imu(*quat(0, 0, 1.0), 0.0, now=0.0).yaw_initial
    inside = core.on_imu(*quat(0, 0, 1.0 + 0.9e-5), 0.0, now=0.1)
    outside = core.on_imu(*quat(0, 0, 1.0 + 1.1e-5), 0.0, now=0.2)
    assert inside.snapped and inside.yaw == y0
    assert not outside.snapped and outside.yaw == pytest.approx(1.0 + 1.1e-5, abs=1e-12)


def test_deadband_works_across_the_pi_seam():
    core = OrientationFilter(OrientationConfig(deadband=1e-3))
    y0 = core.on_imu(*quat(0, 0, math.pi - 2e-4), 0.0, now=0.0).yaw_initial
    across = core.on_imu(*quat(0, 0, -math.pi + 2e-4), 0.0, now=0.1)   # 4e-4 rad away, across the seam
    assert across.snapped and across.yaw == y0
    far = core.on_imu(*quat(0, 0, -math.pi + 5e-3), 0.0, now=0.2)
    assert not far.snapped


def test_zero_deadband_only_snaps_exact_equality():
    core = OrientationFilter(OrientationConfig(deadband=0.0))
    core.on_imu(*quat(0, 0, 0.2), 0.0, now=0.0)
    assert not core.on_imu(*quat(0, 0, 0.2 + 1e-9), 0.0, now=0.1).snapped


def test_hold_while_commanded_to_stand_still_with_timeout():
    core = OrientationFilter(OrientationConfig(deadband=0.0, cmd_timeout=0.5))
    core.on_imu(*quat(0, 0, 0.0), 0.0, now=0.0)
    # No cmd_vel ever received: the measured yaw is published.
    assert core.on_imu(*quat(0, 0, 0.3), 0.0, now=0.1).yaw == pytest.approx(0.3)
    core.on_cmd_vel(0.0, 0.0, now=1.0)
    held = core.on_imu(*quat(0, 0, 0.3), 0.0, now=1.2)
    assert held.held and held.yaw == 0.0 and held.yaw_measured == pytest.approx(0.3)
    # The stop command is older than cmd_timeout: no longer held.
    assert not core.on_imu(*quat(0, 0, 0.3), 0.0, now=1.6).held
    # A turn-in-place (angular only) is not "standing still".
    core.on_cmd_vel(0.0, 0.5, now=2.0)
    assert not core.on_imu(*quat(0, 0, 0.3), 0.0, now=2.1).held
    core.on_cmd_vel(0.2, 0.0, now=3.0)
    assert not core.on_imu(*quat(0, 0, 0.3), 0.0, now=3.1).held


def test_hold_can_be_disabled():
    core = OrientationFilter(OrientationConfig(deadband=0.0, hold_when_stopped=False))
    core.on_imu(*quat(0, 0, 0.0), 0.0, now=0.0)
    core.on_cmd_vel(0.0, 0.0, now=0.0)
    assert core.on_imu(*quat(0, 0, 0.3), 0.0, now=0.1).yaw == pytest.approx(0.3)


def test_nan_cmd_vel_is_ignored():
    core = OrientationFilter()
    assert not core.on_cmd_vel(float("nan"), 0.0, now=0.0)
    assert core.cmd_rejected == 1
    assert not core.commanded_to_stand_still(0.1)


def test_time_going_backwards_keeps_yaw_initial_and_forgets_future_commands():
    core = OrientationFilter(OrientationConfig(deadband=0.0))
    core.on_imu(*quat(0, 0, 0.4), 0.0, now=100.0)
    core.on_cmd_vel(0.0, 0.0, now=100.0)
    after_loop = core.on_imu(*quat(0, 0, 0.6), 0.0, now=5.0)   # bag looped: time went back
    assert core.time_jumps_back == 1
    assert after_loop.yaw_initial == pytest.approx(0.4)
    assert not after_loop.held                                   # the "future" stop command is forgotten
    assert after_loop.yaw == pytest.approx(0.6)


def test_never_outputs_nan_on_random_garbage():
    rng = random.Random(3)
    core = OrientationFilter()
    specials = [float("nan"), float("inf"), -float("inf"), 0.0, 1e300, -1e-300]
    for i in range(3000):
        q = [rng.choice(specials) if rng.random() < 0.2 else rng.uniform(-2, 2) for _ in range(4)]
        result = core.on_imu(*q, rng.choice([0.0, -1.0, 0.01]), now=i * 0.01)
        if result is not None:
            assert all(math.isfinite(v) for v in (result.roll, result.pitch, result.yaw))
    assert core.accepted + core.dropped == 3000


# derandomize: the same examples on every run, so CI is reproducible; new seeds are explored locally with
# --hypothesis-seed=random.
@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.lists(st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, TIME, ANY_FLOAT, ANY_FLOAT),
                min_size=1, max_size=30))
def test_orientation_outputs_are_finite_angles(messages):
    core = OrientationFilter()
    for x, y, z, w, cov0, now, lin, ang in messages:
        core.on_cmd_vel(lin, ang, now)
        out = core.on_imu(x, y, z, w, cov0, now)
        if out is not None:
            for angle in (out.roll, out.pitch, out.yaw, out.yaw_initial):
                assert math.isfinite(angle) and abs(angle) <= math.pi + 1e-12
