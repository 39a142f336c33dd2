"""The campaign against the thesis's Tables 6-9 (campaign.validation)."""
import math

import pytest

from dynamic_drive.campaign.results import RunSummary
from dynamic_drive.campaign.thesis import THESIS_FINAL
from dynamic_drive.campaign.validation import (
    thesis_lateral,
    thesis_lateral_as_printed,
    validation_markdown,
    validation_rows,
)


def run(location, speed, mode, final, lateral):
    return RunSummary("inspection", location, "husky", mode, speed, 0, 0, final=list(final) + [0.0],
                      final_lateral_m=lateral)


def test_the_thesis_lateral_deviation_from_its_own_start_and_final():
    # location 4 at 1.0718, Code: from (-23.0142, -27.5092) along 0.042036 rad to (16.7241, -25.2528)
    dx, dy = 16.7241 + 23.0142, -25.2528 + 27.5092
    assert thesis_lateral("location4", 1.0718, "code") == pytest.approx(-dx * math.sin(0.042036) +
                                                                         dy * math.cos(0.042036))
    # Table 6's own "y expected" took tan of the yaw in degrees: 4e-6 rad -> 2.3e-4 deg -> 50 m x tan = 0.0115
    assert thesis_lateral_as_printed(0.11, "code") == pytest.approx(-0.0106694 - 0.0114602)
    assert thesis_lateral("location1", 0.11, "code") == pytest.approx(-0.0106694 - 0.000001 - 50 * 4e-6, abs=1e-7)


def test_each_cell_beside_ours_and_the_distance_between_the_finals():
    thesis_x, thesis_y = THESIS_FINAL["location4"][1.0718]["teleop"]
    runs = [run("location4", 1.0718, "teleop", (thesis_x + 0.3, thesis_y + 0.4), -0.5),
            run("location4", 1.0718, "teleop", (thesis_x + 0.3, thesis_y + 0.4), -0.7),
            run("location4", 1.0718, "listing", (16.0, -25.0), 0.1),
            RunSummary("inspection", "location4", "husky", "listing", 1.0718, 1, 1, error="timed out")]
    cells = validation_rows(runs)
    assert [(c.column, c.runs) for c in cells] == [("code", 1), ("teleop", 2)]
    assert cells[1].gap == pytest.approx(0.5) and cells[1].lateral == pytest.approx(-0.6)
    table = validation_markdown(runs)   # Code: (16.0, -25.0) against the thesis's (16.7241, -25.2528)
    assert "| location4 | husky | 1.0718 | Teleop |" in table
    assert ("| distance, locations 2-4 | median 0.77 m, max 0.77 m (n = 1) | median 0.50 m, max 0.50 m (n = 1) |"
            in table)
