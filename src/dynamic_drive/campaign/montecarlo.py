"""Monte Carlo campaigns: every cell run with N seeds, and each figure's mean, standard deviation and 95 %
confidence interval. ROS-free.

A seed changes the IMU noise and the traction noise (the simulator draws both from it) and jitters the start
pose by the spread of the thesis's own start poses: for each location, the standard deviation of x, y and yaw
over the columns and speeds of its Tables 2-5 (it started each column from where its robot happened to be).
"""
import dataclasses
import math
import random
import statistics
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from dynamic_drive.campaign.grid import RunSpec
from dynamic_drive.campaign.results import RunSummary
from dynamic_drive.campaign.thesis import THESIS_START, column_of
from dynamic_drive.files import atomic_path, atomic_write

FIGURES = (("final_lateral_m", "final lateral deviation, m"), ("rms_lateral_m", "RMS lateral deviation, m"),
           ("max_lateral_m", "largest lateral deviation, m"), ("distance_m", "distance driven along the line, m"))
# Two-sided 95 % Student t quantiles by degrees of freedom (1..30); beyond, the normal's 1.96 is within 2 %.
T95 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
       2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


# Monte Carlo's own variation of the tracks (drive.TrackDisturbance.traction_noise): ours, not Gazebo's, which
# has none; a run with one seed (every campaign but --seeds N) has none either.
MONTE_CARLO_TRACTION_NOISE = 0.002


def start_jitter(location: str, column: str) -> Tuple[float, float, float]:
    """(sigma x m, sigma y m, sigma yaw rad) of the thesis's start poses of one column (Code or Teleop) at
    ``location`` over its speeds (Tables 2-5): each column started its own way."""
    poses = [columns[column] for columns in THESIS_START[location].values()]
    sx, sy, syaw = (statistics.pstdev(values) for values in zip(*poses))
    return sx, sy, syaw


def with_seeds(specs: Sequence[RunSpec], seeds: int, base_seed: int,
               start_of: Callable[[RunSpec], Tuple[float, float, float]]) -> List[RunSpec]:
    """Each cell of ``specs`` (its first repeat) run ``seeds`` times: seed ``base_seed + k`` (the IMU's noise
    and MONTE_CARLO_TRACTION_NOISE), the start pose (``start_of(spec)``: the spec's own, or its location's)
    jittered by :func:`start_jitter` of its column, drawn from that seed; repeat = k."""
    runs: List[RunSpec] = []
    for spec in specs:
        if spec.repeat != 0:
            continue
        x0, y0, yaw0 = start_of(spec)
        sx, sy, syaw = start_jitter(spec.location, column_of(spec.driver))
        params = dict(spec.params, traction_noise=MONTE_CARLO_TRACTION_NOISE)
        for k in range(seeds):
            seed = base_seed + k
            draw = random.Random(seed * 7919 + 17)
            start = (x0 + draw.gauss(0.0, sx), y0 + draw.gauss(0.0, sy), yaw0 + draw.gauss(0.0, syaw))
            runs.append(dataclasses.replace(spec, repeat=k, seed=seed, start=start, params=params))
    return runs


@dataclasses.dataclass
class Estimate:
    """One figure of one cell over its seeds."""

    n: int
    mean: float
    sd: float
    ci95: float   # half-width of the mean's 95 % confidence interval (Student t)

    def text(self) -> str:
        if self.n < 2:
            return "{:+.3f} (n = 1)".format(self.mean)
        return "{:+.3f} ± {:.3f} (sd {:.3f})".format(self.mean, self.ci95, self.sd)


def estimate(values: Sequence[float]) -> Optional[Estimate]:
    """Mean, sd and the 95 % interval's half-width of the finite ``values`` (None without any)."""
    finite = [v for v in values if v is not None and math.isfinite(v)]
    if not finite:
        return None
    n = len(finite)
    mean = statistics.fmean(finite)
    if n < 2:
        return Estimate(n, mean, float("nan"), float("nan"))
    sd = statistics.stdev(finite)
    t = T95[n - 2] if n - 1 <= len(T95) else 1.96
    return Estimate(n, mean, sd, t * sd / math.sqrt(n))


Cell = Tuple[str, str, str, float]   # location, robot, mode, speed


def cells(runs: Sequence[RunSummary]) -> Dict[Cell, List[RunSummary]]:
    grouped: Dict[Cell, List[RunSummary]] = {}
    for run in runs:
        if not run.error:
            grouped.setdefault((run.location, run.robot, run.mode, run.speed), []).append(run)
    return grouped


def markdown(runs: Sequence[RunSummary]) -> str:
    """A table per figure: each cell's mean ± 95 % interval half-width (and sd), over its seeds."""
    grouped = cells(runs)
    parts = []
    for name, title in FIGURES:
        rows = ["| location | robot | mode | speed m/s | {} | n |".format(title), "|---|---|---|---|---|---|"]
        for (location, robot, mode, speed), members in sorted(grouped.items()):
            value = estimate([getattr(r, name) for r in members])
            if value is not None:
                rows.append("| {} | {} | {} | {:g} | {} | {} |".format(location, robot, mode, speed, value.text(),
                                                                     value.n))
        parts.append("### {}\n\n{}".format(title[0].upper() + title[1:], "\n".join(rows)))
    return "\n\n".join(parts) + "\n"


def write(runs: Sequence[RunSummary], out_dir: str) -> None:
    """montecarlo.md and distributions.png in ``out_dir``."""
    import os

    with atomic_write(os.path.join(out_dir, "montecarlo.md")) as handle:
        handle.write("# Monte Carlo: mean ± 95 % confidence interval (sd) over each cell's seeds\n\n" + markdown(runs))
    plot(runs, os.path.join(out_dir, "distributions.png"))


def plot(runs: Sequence[RunSummary], path: str) -> None:
    """The final lateral deviations of each cell's seeds, one panel per mode, a column of points per cell."""

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grouped = cells(runs)
    modes = sorted({mode for (_, _, mode, _) in grouped})
    figure, axes = plt.subplots(1, max(1, len(modes)), figsize=(3.2 * max(1, len(modes)), 4.2), sharey=True,
                                squeeze=False)
    for axis, mode in zip(axes[0], modes):
        keys = sorted(k for k in grouped if k[2] == mode)
        for i, key in enumerate(keys):
            values = [r.final_lateral_m for r in grouped[key] if math.isfinite(r.final_lateral_m)]
            axis.scatter([i] * len(values), values, s=12, alpha=0.6)
            value = estimate(values)
            if value is not None and value.n > 1:
                axis.errorbar([i + 0.25], [value.mean], yerr=[value.ci95], fmt="k_", capsize=3)
        axis.set_xticks(range(len(keys)))
        axis.set_xticklabels(["{}\n{:g}".format(k[0].replace("location", "loc "), abs(k[3])) for k in keys], fontsize=7)
        axis.set_title(mode, fontsize=9)
        axis.grid(alpha=0.3)
    axes[0][0].set_ylabel("final lateral deviation, m (mean ± 95 % CI beside)")
    figure.tight_layout()
    with atomic_path(path) as partial:
        figure.savefig(partial, dpi=90)
    plt.close(figure)
