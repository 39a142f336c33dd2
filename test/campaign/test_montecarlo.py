"""Monte Carlo campaigns (campaign.montecarlo): seeds and start jitter per cell, the statistics, the outputs."""
import math
import statistics

import pytest

from dynamic_drive.campaign.grid import RunSpec
from dynamic_drive.campaign.montecarlo import estimate, markdown, plot, start_jitter, with_seeds
from dynamic_drive.campaign.results import RunSummary


def test_the_jitter_is_the_thesiss_own_start_spread():
    sx, sy, syaw = start_jitter("location3")
    assert 0.003 < sx < 0.02 and 0.01 < sy < 0.05 and 0.02 < syaw < 0.06   # Table 4's columns differ that much
    assert start_jitter("location1")[0] < 1e-5                            # Table 2: all from the origin


def test_every_cell_gets_n_seeds_with_their_own_jittered_starts():
    cell = RunSpec("inspection", "location4", "husky", "thesis", 1.0718, 0, 5, 39.0)
    second_repeat = RunSpec("inspection", "location4", "husky", "thesis", 1.0718, 1, 6, 39.0)
    runs = with_seeds([cell, second_repeat], 10, 100, lambda spec: (1.0, 2.0, 0.1))
    assert [r.seed for r in runs] == list(range(100, 110)) and [r.repeat for r in runs] == list(range(10))
    xs = [r.start[0] for r in runs]
    assert len(set(xs)) == 10 and abs(statistics.fmean(xs) - 1.0) < 0.05
    assert with_seeds([cell], 3, 100, lambda spec: (1.0, 2.0, 0.1)) == runs[:3]   # a seed draws the same start


def test_mean_sd_and_the_95_percent_interval():
    value = estimate([1.0, 2.0, 3.0, float("nan")])
    assert (value.n, value.mean, value.sd) == (3, 2.0, 1.0)
    assert value.ci95 == pytest.approx(4.303 / math.sqrt(3))   # Student t, 2 degrees of freedom
    many = estimate([float(k % 7) for k in range(100)])
    assert many.ci95 == pytest.approx(1.96 * many.sd / 10.0)
    assert estimate([]) is None and math.isnan(estimate([1.0]).ci95)


def test_the_tables_and_the_plot(tmp_path):
    runs = [RunSummary("empty", "location1", "turtlebot3", mode, 0.25, k, k, final_lateral_m=0.01 * k + offset,
                       rms_lateral_m=0.01, max_lateral_m=0.02, distance_m=50.0)
            for mode, offset in (("thesis", 0.0), ("teleop", 4.0)) for k in range(5)]
    text = markdown(runs)
    assert "| location1 | turtlebot3 | teleop | 0.25 | +4.020 ± 0.020 (sd 0.016) | 5 |" in text
    assert text.count("### ") == 4
    plot(runs, str(tmp_path / "distributions.png"))
    assert (tmp_path / "distributions.png").stat().st_size > 5000
