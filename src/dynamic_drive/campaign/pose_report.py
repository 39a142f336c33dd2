"""line mode's accuracy by pose source (``experiments --poses``): pose_sources.md and pose_sources.png of a
campaign. ROS-free (matplotlib, no display needed).

Every figure is of the base's true position (ground truth) against the run's line, whatever the controller was
fed; the pose source is what control2 was given (campaign.grid.POSE_SOURCES)."""
import math
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from dynamic_drive.campaign.grid import DEFAULT_SPEED_POLICY, POSE_SOURCES
from dynamic_drive.campaign.results import RunSummary
from dynamic_drive.files import atomic_path, atomic_write

# The targets of issue 27, checked in pose_sources.md: RTK with tilt correction, final lateral offset, m.
RTK_TARGET = 0.10
RTK_STRETCH = 0.05
RTK_TARGET_LOCATIONS = ("location3", "location4")
LABELS = {"odom": "EKF odometry (odometry/filtered)", "gnss-rtk": "GNSS RTK, tilt corrected",
          "gnss-rtk-untilted": "GNSS RTK, no tilt correction", "gnss-float": "GNSS RTK float, tilt corrected",
          "gnss-sps": "GNSS SPS, tilt corrected", "ground_truth": "ground truth (no robot has it)"}


def pose_runs(runs: Sequence[RunSummary]) -> List[RunSummary]:
    """The control2 runs of a campaign that ran more than one pose source (none otherwise)."""
    controlled = [r for r in runs if r.pose_source and not r.sweep
                  and r.speed_policy in ("", DEFAULT_SPEED_POLICY)]   # the other policies: policy_report
    return controlled if len({r.pose_source for r in controlled}) > 1 else []


def _runs_by_pose_source(runs: Sequence[RunSummary]) -> Dict[Tuple[str, str], RunSummary]:
    return {(r.location, r.pose_source): r for r in runs}


def pose_markdown(runs: Sequence[RunSummary]) -> str:
    """Per location and pose source: final, largest and RMS lateral offset of the base from its line (m), and
    the RTK target's verdict."""
    cells = _runs_by_pose_source(runs)
    locations = sorted({r.location for r in runs})
    sources = [s for s in POSE_SOURCES if any(r.pose_source == s for r in runs)]
    lines = ["| location | pose source | mode | speed m/s | final lateral m | largest lateral m | RMS lateral m |",
             "|---|---|---|---|---|---|---|"]
    # Each run starts on the thesis's start pose and the simulator ends it at the true distance (runner): one
    # that ends otherwise (its sim-time cap, a failure) is listed, not tabled.
    failed = []
    for location in locations:
        for source in sources:
            run = cells.get((location, source))
            if run is None:
                continue
            if run.error:
                failed.append("{} {}: {}".format(location, source, run.error))
                continue
            lines.append("| {} | {} | {} | {:g} | {:+.3f} | {:.3f} | {:.3f} |".format(
                location, LABELS.get(source, source), run.mode, abs(run.speed), run.final_lateral_m,
                run.max_lateral_m, run.rms_lateral_m))
    verdicts = []
    for location in RTK_TARGET_LOCATIONS:
        run = cells.get((location, "gnss-rtk"))
        if run is None or run.error:
            verdicts.append("{}: no RTK run".format(location))
            continue
        final = abs(run.final_lateral_m)
        verdict = ("met, stretch met" if final <= RTK_STRETCH else "met" if final <= RTK_TARGET else "NOT met")
        verdicts.append("{}: |final| {:.3f} m, target {:.2f} m (stretch {:.2f}): {}".format(
            location, final, RTK_TARGET, RTK_STRETCH, verdict))
    out = "\n".join(lines) + "\n"
    out += "\nRTK with tilt correction against the target: " + "; ".join(verdicts) + ".\n"
    out += slip_markdown([cells[key] for key in sorted(cells) if not cells[key].error])
    if failed:
        out += "\nFailed runs, not in the table: " + "; ".join(failed) + "\n"
    return out


def slip_markdown(runs: Sequence[RunSummary]) -> str:
    """control2's side-slip estimate by location and pose source (control.slip), against the ground truth's
    sideways speed in 1 s means (results.slip_error); empty where no run has estimates."""
    rows = [r for r in runs if not math.isnan(r.slip_valid_share)]   # NaN: the bag had no estimates
    if not rows:
        return ""
    lines = ["", "Side slip (control2's ~slip) against the ground truth's sideways speed, in 1 s means:", "",
             "| location | pose source | estimates valid | largest sideways speed m/s | error RMS m/s |",
             "|---|---|---|---|---|"]
    for run in rows:
        lines.append("| {} | {} | {:.0%} | {} | {} |".format(
            run.location, LABELS.get(run.pose_source, run.pose_source), run.slip_valid_share,
            "-" if math.isnan(run.slip_max) else "{:.3f}".format(run.slip_max),
            "-" if math.isnan(run.slip_rms_error) else "{:.3f}".format(run.slip_rms_error)))
    return "\n".join(lines) + "\n"


def plot_pose_sources(runs: Sequence[RunSummary], path: str) -> None:
    """Final and largest lateral offset by pose source, a panel per location."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = _runs_by_pose_source(runs)
    locations = sorted({r.location for r in runs})
    sources = [s for s in POSE_SOURCES if any(r.pose_source == s for r in runs)]
    figure, axes = plt.subplots(1, len(locations), figsize=(4.2 * len(locations), 4.0), sharey=True, squeeze=False)
    for axis, location in zip(axes[0], locations):
        finals: List[float] = []
        largest: List[float] = []
        for source in sources:
            run: Optional[RunSummary] = cells.get((location, source))
            ok = run is not None and not run.error   # as in the table
            finals.append(abs(run.final_lateral_m) if ok and run is not None else 0.0)
            largest.append(run.max_lateral_m if ok and run is not None else 0.0)
        positions = range(len(sources))
        axis.bar([p - 0.2 for p in positions], largest, 0.4, label="largest", color="tab:gray")
        axis.bar([p + 0.2 for p in positions], finals, 0.4, label="|final|", color="tab:purple")
        axis.axhline(RTK_TARGET, color="tab:red", lw=0.8, ls="--", label="RTK target")
        axis.set_xticks(list(positions))
        axis.set_xticklabels([s.replace("gnss-", "") for s in sources], rotation=35, fontsize=8)
        axis.set_yscale("log")
        axis.set_title("{}: line mode, lateral offset of the base".format(location), fontsize=9)
        axis.grid(alpha=0.3, axis="y")
    save_figure(figure, axes[0][0], "m (ground truth against the run's line)", path)


def save_figure(figure: Any, first_axis: Any, ylabel: str, path: str) -> None:
    """A panel figure finished (the first panel's y label and legend) and written to ``path`` whole."""
    import matplotlib.pyplot as plt

    first_axis.set_ylabel(ylabel)
    first_axis.legend(fontsize=7)
    figure.tight_layout()
    with atomic_path(path) as partial:
        figure.savefig(partial, dpi=90)
    plt.close(figure)


def write_comparison(out_dir: str, name: str, title: str, chosen: Sequence[RunSummary],
                     markdown: Callable[[Sequence[RunSummary]], str],
                     plot: Callable[[Sequence[RunSummary], str], None]) -> bool:
    """NAME.md (``title`` and the ``markdown`` of the ``chosen`` runs) and NAME.png (their ``plot``) in
    ``out_dir``, unless none was chosen; whether it wrote them."""
    if not chosen:
        return False
    with atomic_write(os.path.join(out_dir, name + ".md")) as handle:
        handle.write("# {}\n\n{}".format(title, markdown(chosen)))
    plot(chosen, os.path.join(out_dir, name + ".png"))
    return True


def write_pose_report(runs: Sequence[RunSummary], out_dir: str, header: str) -> bool:
    """pose_sources.md and .png in ``out_dir`` when ``runs`` compare pose sources; whether it wrote them."""
    return write_comparison(out_dir, "pose_sources", "line mode by pose source: " + header, pose_runs(runs),
                            pose_markdown, plot_pose_sources)
