"""What a track covered (coverage.measure): the swept share, the overlap, the missed patches."""
import pytest

from dynamic_drive.coverage.field import read_field
from dynamic_drive.coverage.measure import measure

FIELD = read_field("POLYGON((0 0, 10 0, 10 4, 0 4, 0 0))")


def test_two_passes_a_tool_width_apart_cover_the_field_without_overlap():
    covered = measure(FIELD, [[(0.0, 1.0), (10.0, 1.0)], [(10.0, 3.0), (0.0, 3.0)]], 2.0)
    assert covered.share == pytest.approx(1.0) and covered.overlap == pytest.approx(0.0, abs=1e-9)
    assert covered.missed == []


def test_passes_that_overlap_by_half_count_it_and_leave_the_rest_missed():
    covered = measure(FIELD, [[(0.0, 1.0), (10.0, 1.0)], [(10.0, 2.0), (0.0, 2.0)]], 2.0)
    assert covered.share == pytest.approx(0.75)
    assert covered.overlap == pytest.approx(0.25)   # 10 m^2 of 40 m^2 swept twice
    assert sum(p.area for p in covered.missed) == pytest.approx(10.0)


def test_nothing_driven_covers_nothing():
    covered = measure(FIELD, [], 2.0)
    assert covered.share == 0.0 and covered.missed[0].area == pytest.approx(40.0)
