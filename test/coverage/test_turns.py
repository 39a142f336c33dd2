"""The turns between swaths (coverage.turns): each ends where the next swath starts, heading its way."""
import math

import pytest

from dynamic_drive.coverage.turns import K_TURN, PIVOT, SHUTTLE, U_TURN, fits_u_turn, turn_legs


def heading(points):
    (x0, y0), (x1, y1) = points[-2], points[-1]
    return math.atan2(y1 - y0, x1 - x0)


@pytest.mark.parametrize("travel", [1.0, -1.0])
@pytest.mark.parametrize("offset", [1.4, -1.4])
def test_a_u_turn_is_a_half_circle_of_half_the_spacing_beyond_the_ends(travel, offset):
    (leg,) = turn_legs(U_TURN, (10.0 * travel, 0.0), travel, (10.0 * travel, offset), 0.0)
    assert not leg.reverse
    assert leg.points[0] == (10.0 * travel, 0.0) and leg.points[-1] == pytest.approx((10.0 * travel, offset))
    reach = max(travel * x for x, _ in leg.points) - 10.0
    assert reach == pytest.approx(abs(offset) / 2.0, rel=0.02)   # the arc is sampled every ARC_STEP
    assert math.cos(heading(leg.points)) == pytest.approx(-travel, abs=0.1)   # leaves the other way


@pytest.mark.parametrize("travel", [1.0, -1.0])
def test_a_k_turn_joins_swaths_closer_than_twice_its_radius_with_one_reverse(travel):
    legs = turn_legs(K_TURN, (0.0, 0.0), travel, (0.0, 1.0), 2.0)
    assert [leg.reverse for leg in legs] == [False, True, False]
    assert legs[-1].points[-1] == pytest.approx((0.0, 1.0))
    reversed_leg = legs[1].points
    assert reversed_leg[0][1] > reversed_leg[-1][1]   # backs away from the next swath
    assert not fits_u_turn(1.0, 2.0) and fits_u_turn(4.0, 2.0)


def test_a_shuttle_never_turns_more_than_its_angle_and_reverses_onto_the_next_swath():
    on, back = turn_legs(SHUTTLE, (10.0, 0.0), 1.0, (10.0, 1.5), 0.0)
    assert (on.reverse, back.reverse) == (False, True)
    assert back.points[-1] == pytest.approx((10.0, 1.5))
    (x0, y0), (x1, y1) = back.points
    assert math.atan2(abs(y1 - y0), abs(x1 - x0)) == pytest.approx(0.5)


def test_a_pivot_turn_is_two_right_angles_at_the_further_end():
    (leg,) = turn_legs(PIVOT, (10.0, 0.0), 1.0, (12.0, 1.4), 0.0)
    assert leg.points == [(10.0, 0.0), (12.0, 0.0), (12.0, 1.4)]
