"""The campaign against the thesis's Tables 6-9 (campaign.validation)."""
import math

import pytest

from dynamic_drive.campaign.results import RunSummary
from dynamic_drive.campaign.thesis import THESIS_FINAL, THESIS_START, thesis_along
from dynamic_drive.campaign.validation import (
    Cell,
    agreements,
    reading_at,
    thesis_lateral,
    thesis_lateral_as_printed,
    validation_markdown,
    validation_rows,
)


def run(location, speed, mode, final, lateral, reading=()):
    return RunSummary("inspection", location, "husky", mode, speed, 0, 0, final=list(final) + [0.0],
                      final_lateral_m=lateral, thesis_reading=list(reading))


def test_the_thesis_lateral_deviation_from_its_own_start_and_final():
    # location 4 at 1.0718, Code: from (-23.0142, -27.5092) along 0.042036 rad to (16.7241, -25.2528)
    dx, dy = 16.7241 + 23.0142, -25.2528 + 27.5092
    assert thesis_lateral("location4", 1.0718, "code") == pytest.approx(-dx * math.sin(0.042036) +
                                                                         dy * math.cos(0.042036))
    # Table 6's own "y expected" took tan of the yaw in degrees: 4e-6 rad -> 2.3e-4 deg -> 50 m x tan = 0.0115
    assert thesis_lateral_as_printed(0.11, "code") == pytest.approx(-0.0106694 - 0.0114602)
    assert thesis_lateral("location1", 0.11, "code") == pytest.approx(-0.0106694 - 0.000001 - 50 * 4e-6, abs=1e-7)


def test_each_cell_beside_ours_read_at_the_thesiss_distance_from_its_start_line():
    thesis_x, thesis_y = THESIS_FINAL["location4"][1.0718]["teleop"]
    start = THESIS_START["location4"][1.0718]["teleop"]
    # Read where the thesis's final is along its line, 0.4 m to its left and right: laterals from that line.
    ahead = (thesis_x, thesis_y)
    runs = [run("location4", 1.0718, "teleop", (0.0, 0.0), 9.9, reading=_left_of(ahead, start, 0.4)),
            run("location4", 1.0718, "teleop", (0.0, 0.0), 9.9, reading=_left_of(ahead, start, -0.2)),
            run("location4", 1.0718, "listing", (16.0, -25.0), 0.1),
            RunSummary("inspection", "location4", "husky", "listing", 1.0718, 1, 1, error="timed out")]
    cells = validation_rows(runs)
    assert [(c.column, c.runs) for c in cells] == [("code", 1), ("teleop", 2)]
    teleop = cells[1]
    assert teleop.lateral == pytest.approx(thesis_lateral("location4", 1.0718, "teleop") + 0.1, abs=1e-9)
    assert teleop.gap == pytest.approx(0.1, abs=1e-9)   # the mean reading is 0.1 m left of the thesis's final
    table = validation_markdown(runs)   # Code: its final (16.0, -25.0) against the thesis's (16.7241, -25.2528)
    assert "| location4 | husky | 1.0718 | Teleop |" in table
    assert ("| distance, locations 2-4 | median 0.77 m, max 0.77 m (n = 1) | median 0.10 m, max 0.10 m (n = 1) |"
            in table)
    assert "Failed runs, left out of the means: location4 listing 1.0718 m/s repeat 1: timed out" in table


def _left_of(point, start, distance):
    _, _, yaw = start
    return [point[0] - distance * math.sin(yaw), point[1] + distance * math.cos(yaw)]


def test_a_run_is_read_where_it_is_as_far_along_as_the_thesiss_final():
    start = (0.0, 0.0, 0.0)
    points = [(0.0, 0.0), (1.0, 0.1), (2.0, 0.3), (3.0, 0.6)]
    assert reading_at(points, start, 1.5) == pytest.approx((1.5, 0.2))
    assert reading_at(points, start, 3.5) is None
    reverse = [(-x, y) for x, y in points]   # location 3 drives backwards: its distances are negative
    assert reading_at(reverse, start, -2.5) == pytest.approx((-2.5, 0.45))
    along = thesis_along("location3", 0.8053, "teleop")
    assert along == pytest.approx(-42.17, abs=0.01)


def cells_with(location, column, thesis, ours):
    return [Cell(location, "husky", speed, column, 1, (0.0, 0.0), (0.0, 0.0), 0.0, t, o)
            for speed, t, o in zip((0.8053, 1.0718, 1.5692), thesis, ours)]


def test_the_criterion_bias_within_two_standard_errors_and_the_same_sign():
    # thesis -1.0, -1.5, -2.0 (sd 0.5); ours -1.2, -1.2, -2.4 (sd 0.693): bias -0.1, SE sqrt(0.25 + 0.48) / sqrt(3)
    rows = agreements(cells_with("location2", "teleop", (-1.0, -1.5, -2.0), (-1.2, -1.2, -2.4)))
    assert len(rows) == 1
    row = rows[0]
    assert row.bias == pytest.approx(-0.1) and row.se == pytest.approx(math.sqrt(0.25 + 0.48) / math.sqrt(3))
    assert row.agrees
    # 2 SE = 0.987 m: a bias of 1.0 m is outside it; the opposite sign never agrees
    assert not agreements(cells_with("location2", "teleop", (-1.0, -1.5, -2.0), (0.0, -0.5, -1.0)))[0].agrees
    assert not agreements(cells_with("location2", "code", (0.1, 0.2, 0.3), (-0.1, -0.2, -0.3)))[0].agrees
    # only locations with all three speeds are judged
    assert agreements(cells_with("location2", "code", (0.1, 0.2), (0.1, 0.2))) == []
