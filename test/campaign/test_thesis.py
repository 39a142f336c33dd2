"""The thesis's formulas for where a run ends (campaign.thesis)."""
import math

import pytest

from dynamic_drive.campaign.thesis import expected_by_dead_reckoning, expected_by_line_equation


def test_expected_positions_match_the_thesis_equations():
    start = (0.0, 0.0, 0.000004)             # Table 2's yaw initial
    # Line equation at the final x: y = tan(yaw0) * x + b.
    assert expected_by_line_equation(start, 50.0, 3.0) == pytest.approx((50.0, 50.0 * math.tan(0.000004)))
    # Location 2 runs along +y: the line is evaluated at the final y instead (tan -> inf).
    x, y = expected_by_line_equation((57.0039, 12.9985, 1.5786), 58.0, 90.0)
    assert y == 90.0 and x == pytest.approx(57.0039 + 77.0015 / math.tan(1.5786))
    assert expected_by_dead_reckoning((1.0, 1.0, 0.0), -0.5, 10.0) == pytest.approx((-4.0, 1.0))
