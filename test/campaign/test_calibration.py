"""The simulator's calibration checks (campaign.calibration): the parts that are arithmetic, without a run."""
import math

import pytest

from dynamic_drive.campaign.calibration import START_SHIFTS, mean_shift, shifted_start
from dynamic_drive.geometry import along_line, lateral_offset


@pytest.mark.parametrize("yaw", [0.0, 1.2, -2.9])
def test_a_shifted_start_is_left_of_its_line_by_the_shift_and_not_along_it(yaw):
    start = (3.0, -4.0, yaw)
    x, y, turned = shifted_start(start, 0.001, 1e-4)
    assert lateral_offset(x, y, start) == pytest.approx(0.001, abs=1e-12)
    assert along_line(x, y, start) == pytest.approx(0.0, abs=1e-12)
    assert turned == pytest.approx(yaw + 1e-4, abs=1e-15)


def test_the_start_sensitivity_moves_no_start_by_more_than_a_table_could_tell():
    assert START_SHIFTS[0] == (0.0, 0.0)
    assert all(abs(left) <= 0.001 and abs(turn) <= 1e-4 and (left, turn) != (0.0, 0.0)
               for left, turn in START_SHIFTS[1:])
    assert not any(math.isnan(v) for shift in START_SHIFTS for v in shift)


def test_a_doubled_rate_moves_the_finals_mean_only_beyond_two_standard_errors_of_the_starts_spread():
    difference, two_se = mean_shift([1.0, 1.2, 0.8, 1.1, 0.9], [1.1, 1.3, 0.9, 1.2, 1.0])
    assert difference == pytest.approx(0.1) and two_se == pytest.approx(2.0 * math.sqrt(2 * 0.025 / 5))
    assert abs(difference) <= two_se   # within the spread: the same mean
    difference, two_se = mean_shift([1.0, 1.01, 0.99], [2.0, 2.01, 1.99])
    assert abs(difference) > two_se


@pytest.mark.parametrize("location, rate, speed", [("location1", 1000.0, 0.25), ("location2", 1000.0, 0.8053)])
def test_the_sensitivity_check_drives_the_asked_locations_cell_at_its_worlds_rate_and_multiples(
        monkeypatch, capsys, location, rate, speed):
    from dynamic_drive.campaign import calibration

    calls = []
    monkeypatch.setattr(calibration, "teleop_lateral",
                        lambda *args: calls.append(args) or 0.0)
    calibration.main(["--sensitivity", "--location", location])
    assert calls == [(location, speed, rate * factor, iterations) for iterations, factor in calibration.SENSITIVITY]
    assert "| solver iterations | physics Hz | {} Teleop at {:g} m/s".format(
        location.replace("location", "location "), speed) in capsys.readouterr().out
