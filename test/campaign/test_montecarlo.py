"""Monte Carlo campaigns (campaign.montecarlo): seeds and start jitter per cell, the statistics, the outputs."""
import math
import statistics

import pytest

from dynamic_drive.campaign.grid import RunSpec
from dynamic_drive.campaign.montecarlo import estimate, markdown, plot, start_jitter, with_seeds
from dynamic_drive.campaign.results import RunSummary


def test_the_jitter_is_each_columns_own_start_spread():
    # Table 4: Code's yaws spread over 0.0053 rad, Teleop's over 0.0014; pooled, the columns' offset would
    # make 0.037 rad of it.
    code, teleop = start_jitter("location3", "code"), start_jitter("location3", "teleop")
    assert code[2] == pytest.approx(0.0053, abs=5e-4) and teleop[2] == pytest.approx(0.0014, abs=3e-4)
    assert start_jitter("location1", "teleop")[0] < 1e-5                   # Table 2: all from the origin


def test_seeded_runs_get_monte_carlos_traction_noise_and_single_runs_none():
    from dynamic_drive.campaign.montecarlo import MONTE_CARLO_TRACTION_NOISE
    from dynamic_drive.simulation.drive import TrackDisturbance

    cell = RunSpec("inspection", "location4", "husky", "teleop", 1.0718, 0, 5, 39.0)
    assert all(r.params["traction_noise"] == MONTE_CARLO_TRACTION_NOISE
               for r in with_seeds([cell], 3, 0, lambda spec: (1.0, 2.0, 0.1)))
    assert TrackDisturbance().traction_noise == 0.0 and "traction_noise" not in cell.params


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
