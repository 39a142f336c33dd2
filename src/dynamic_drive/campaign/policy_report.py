"""line mode under each speed policy (``experiments --speed-policies``): speed_policies.md and speed_policies.png
of a campaign. ROS-free (matplotlib, no display needed).

Every run is line mode on RTK fixes with tilt correction (campaign.grid.POLICY_POSE_SOURCE); the lateral figures
are of the base's true position (ground truth) against the run's line, the sideways speed is the ground truth's
(its twist in base_link) in 1 s means, the time to finish is sim time from the robot's first move until it is
the run's distance along its start line (results.time_to_distance)."""
import math
from typing import Dict, List, Sequence, Tuple

from dynamic_drive.campaign.grid import DEFAULT_SPEED_POLICY, POLICY_POSE_SOURCE, TERRAIN_POLICY
from dynamic_drive.campaign.montecarlo import estimate
from dynamic_drive.campaign.pose_report import save_figure, write_comparison
from dynamic_drive.campaign.results import RunSummary
from dynamic_drive.control.speed_policy import SPEED_POLICIES

# The targets of issue 28, checked in speed_policies.md: with the terrain policy (and RTK), the final lateral
# offset (m) at these locations, and the time to finish against the constant policy's.
TERRAIN_TARGET = 0.05
TIME_TARGET = 1.30
TARGET_LOCATIONS = ("location3", "location4")


def policy_of(run: RunSummary) -> str:
    """A control2 run's speed policy (campaigns from before the policy was recorded ran the default)."""
    return run.speed_policy or DEFAULT_SPEED_POLICY


def policy_runs(runs: Sequence[RunSummary]) -> List[RunSummary]:
    """The line-mode RTK runs of a campaign that ran more than one speed policy (none otherwise)."""
    chosen = [r for r in runs if r.mode == "line" and r.pose_source == POLICY_POSE_SOURCE and not r.sweep]
    return chosen if len({policy_of(r) for r in chosen}) > 1 else []


def _runs_by_policy(runs: Sequence[RunSummary]) -> Dict[Tuple[str, str], List[RunSummary]]:
    """The runs of each (location, policy): one, or one per seed (``--seeds``)."""
    cells: Dict[Tuple[str, str], List[RunSummary]] = {}
    for run in runs:
        cells.setdefault((run.location, policy_of(run)), []).append(run)
    return cells


def _number(value: float, text: str = "{:.3f}") -> str:
    return "-" if math.isnan(value) else text.format(value)


def _mean(values: Sequence[float]) -> float:
    """The mean of the finite ``values`` (NaN without any)."""
    found = estimate(values)
    return found.mean if found is not None else float("nan")


def _figure(values: Sequence[float], text: str) -> str:
    """One figure of a cell: its value, or over seeds its mean +- standard deviation."""
    found = estimate(values)
    if found is None or found.n < 2:
        return _number(_mean(values), text)
    return "{} +- {}".format(_number(found.mean, text), _number(found.sd, text.replace("+", "")))


def _finish(runs: Sequence[RunSummary]) -> float:
    """A cell's mean time to finish, s (NaN when no run of it succeeded)."""
    return _mean([r.finish_s for r in runs if not r.error and r.finish_s > 0.0])


def policy_markdown(runs: Sequence[RunSummary]) -> str:
    """Per location and speed policy: final and largest lateral offset (m), the largest sideways speed (m/s, the
    ground truth's and control2's estimate), the time to finish (s, and against the constant policy's), and the
    targets' verdicts. A cell of several seeds gives mean +- standard deviation over its successful runs, and its
    verdicts are on the mean |final| and the mean times."""
    cells = _runs_by_policy(runs)
    seeds = max((len(cell) for cell in cells.values()), default=1)
    lines = ["| location | speed policy | final lateral m | largest lateral m | largest sideways speed m/s "
             "(truth / estimate) | time to finish s | against constant |" + (" runs |" if seeds > 1 else ""),
             "|---|---|---|---|---|---|---|" + ("---|" if seeds > 1 else "")]
    failed = []
    for location in sorted({r.location for r in runs}):
        constant = _finish(cells.get((location, DEFAULT_SPEED_POLICY), []))
        for policy in SPEED_POLICIES:
            cell = cells.get((location, policy), [])
            failed += ["{} {}{}: {}".format(location, policy, " seed {}".format(r.seed) if seeds > 1 else "",
                                            r.error) for r in cell if r.error]
            done = [r for r in cell if not r.error]
            if not done:
                continue
            finish = _finish(done)
            ratio = finish / constant if constant > 0.0 else float("nan")
            lines.append("| {} | {} | {} | {} | {} / {} | {} | {} |{}".format(
                location, policy, _figure([r.final_lateral_m for r in done], "{:+.3f}"),
                _figure([r.max_lateral_m for r in done], "{:.3f}"),
                _figure([r.true_slip_max for r in done], "{:.3f}"), _figure([r.slip_max for r in done], "{:.3f}"),
                _figure([r.finish_s for r in done], "{:.1f}"), _number(ratio, "{:.2f}x"),
                " {} of {} |".format(len(done), len(cell)) if seeds > 1 else ""))
    verdicts = []
    for location in TARGET_LOCATIONS:
        terrain = [r for r in cells.get((location, TERRAIN_POLICY), []) if not r.error]
        constant = _finish(cells.get((location, DEFAULT_SPEED_POLICY), []))
        if not terrain or math.isnan(constant):
            verdicts.append("{}: no pair of runs".format(location))
            continue
        final = _mean([abs(r.final_lateral_m) for r in terrain])
        ratio = _finish(terrain) / constant
        verdicts.append("{}: {}|final| {:.3f} m (target {:.2f}: {}), {:.2f}x the constant policy's time (target "
                        "{:.2f}x: {})".format(location, "mean " if seeds > 1 else "", final, TERRAIN_TARGET,
                                              "met" if final <= TERRAIN_TARGET else "NOT met", ratio, TIME_TARGET,
                                              "met" if ratio <= TIME_TARGET else "NOT met"))
    out = "\n".join(lines) + "\n\nThe terrain policy against the targets: " + "; ".join(verdicts) + ".\n"
    if failed:
        out += "\nFailed runs, not in the table: " + "; ".join(failed) + "\n"
    return out


def plot_policies(runs: Sequence[RunSummary], path: str) -> None:
    """Lateral offset against time to finish, a panel per location: each policy's final (filled) and largest
    (open) offset at its time, a point per run (per seed), the targets dashed (time: 1.3 x the constant policy's
    mean)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = _runs_by_policy(runs)
    locations = sorted({r.location for r in runs})
    colours = dict(zip(SPEED_POLICIES, ("tab:blue", "tab:orange")))
    figure, axes = plt.subplots(1, len(locations), figsize=(4.2 * len(locations), 3.8), sharey=True, squeeze=False)
    for axis, location in zip(axes[0], locations):
        for policy in SPEED_POLICIES:
            done = [r for r in cells.get((location, policy), []) if not r.error and not math.isnan(r.finish_s)]
            if not done:
                continue
            axis.scatter([r.finish_s for r in done], [abs(r.final_lateral_m) for r in done], color=colours[policy],
                         label="{} |final|".format(policy))
            axis.scatter([r.finish_s for r in done], [r.max_lateral_m for r in done], facecolors="none",
                         edgecolors=colours[policy], label="{} largest".format(policy))
        constant = _finish(cells.get((location, DEFAULT_SPEED_POLICY), []))
        if not math.isnan(constant):
            axis.axvline(TIME_TARGET * constant, color="tab:gray", lw=0.8, ls=":",
                         label="{:.0%} of constant's time".format(TIME_TARGET))
        axis.axhline(TERRAIN_TARGET, color="tab:red", lw=0.8, ls="--", label="terrain target")
        axis.set_yscale("log")
        axis.set_xlabel("time to finish, s (sim)")
        axis.set_title("{}: line mode on RTK".format(location), fontsize=9)
        axis.grid(alpha=0.3)
    save_figure(figure, axes[0][0], "lateral offset of the base, m", path)


def write_policy_report(runs: Sequence[RunSummary], out_dir: str, header: str) -> bool:
    """speed_policies.md and .png in ``out_dir`` when ``runs`` compare speed policies; whether it wrote them."""
    return write_comparison(out_dir, "speed_policies", "line mode by speed policy: " + header, policy_runs(runs),
                            policy_markdown, plot_policies)
