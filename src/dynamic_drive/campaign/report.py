"""The report of a campaign: the tables in the shape of the thesis's Tables 2-9 with its numbers beside ours,
the deviation summary, and the plots (Figs 5.4-5.12 style). ROS-free (matplotlib, no display needed).
"""
import json
import math
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from dynamic_drive.campaign.grid import DEFAULT_POSE_SOURCE, rates_text
from dynamic_drive.campaign.policy_report import write_policy_report
from dynamic_drive.campaign.pose_report import write_pose_report
from dynamic_drive.campaign.results import RunSummary, finite_mean, load_summary
from dynamic_drive.campaign.thesis import THESIS_FINAL, THESIS_LOCATIONS, THESIS_TABLE
from dynamic_drive.campaign.validation import plot_validation, validation_markdown, validation_rows
from dynamic_drive.control.config import CONTROL_MODES
from dynamic_drive.files import atomic_write
from dynamic_drive.simulation.terrain import load_world
from dynamic_drive.teleop import TELEOP

COLUMNS = CONTROL_MODES + (TELEOP,)   # the order of the drivers in every table and plot
COLOURS = {TELEOP: "tab:red", "thesis": "tab:green", "pid": "tab:blue", "line": "tab:purple", "listing": "tab:orange"}


def _fmt(value: Optional[float], digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    return "{:.{}f}".format(value, digits)


def deviation_markdown(runs: Sequence[RunSummary]) -> str:
    """Final lateral deviation (m) by robot, location, speed and mode: the mean, and the range and count where
    repeated (the summary table of docs/results/campaign/README.md)."""
    ok = [r for r in runs if not r.error and not r.sweep]
    lines = ["| robot | location | speed m/s | " + " | ".join(COLUMNS) + " |", "|---" * (3 + len(COLUMNS)) + "|"]
    def order(key: Tuple[str, str, float]) -> Tuple[bool, str, str, float]:
        robot, location, speed = key   # the thesis's robots first, then the others, each by location and speed
        thesis_robot = THESIS_LOCATIONS[location][1] if location in THESIS_LOCATIONS else ""
        return robot != thesis_robot, location, robot, speed

    for robot, location, speed in sorted({(r.robot, r.location, abs(r.speed)) for r in ok}, key=order):
        cells = []
        for mode in COLUMNS:
            values = [r.final_lateral_m for r in ok
                      if (r.robot, r.location, abs(r.speed), r.mode) == (robot, location, speed, mode)]
            if not values:
                cells.append("-")
            elif len(values) == 1:
                cells.append("{:+.3f}".format(values[0]))
            else:
                cells.append("{:+.3f} ({:+.3f}..{:+.3f}, n={})".format(sum(values) / len(values), min(values),
                                                                       max(values), len(values)))
        lines.append("| {} | {} | {:g} | {} |".format(robot, location, speed, " | ".join(cells)))
    return "\n".join(lines)


def tables_markdown(runs: Sequence[RunSummary]) -> str:
    """A deviation summary, then tables in the shape of the thesis's Tables 2-9 with its numbers beside ours."""
    out = []
    ok = [r for r in runs if not r.error and not r.sweep]
    if ok:
        out.append("### Final lateral deviation from the intended line, m (mean, range and count if repeated)\n")
        out.append(deviation_markdown(runs))
        out.append("")
    for robot_name, location in sorted({(r.robot, r.location) for r in ok}):
        at = [r for r in ok if r.location == location and r.robot == robot_name]
        speeds = sorted({abs(r.speed) for r in at})
        modes = [m for m in COLUMNS if any(r.mode == m for r in at)]
        initial_table, final_table = THESIS_TABLE.get(location, (None, None))
        world = at[0].world
        robot = ", robot " + at[0].robot
        out.append("### {} ({} world{})\n".format(location, world, robot))
        header = "| | " + " | ".join("{} {} m/s".format(m, s) for s in speeds for m in modes) + " |"
        out.append("Initial positions (thesis Table {}) and final positions (thesis Table {}), means over repeats:\n"
                   .format(initial_table or "-", final_table or "-"))
        out.append(header)
        out.append("|---" * (1 + len(speeds) * len(modes)) + "|")
        labels = ("x initial", "y initial", "yaw initial", "x final", "y final", "x expected (line eq.)",
                  "y expected (line eq.)", "thesis x final", "thesis y final", "final lateral m", "RMS lateral m",
                  "distance m")
        rows: Dict[str, List[str]] = {k: [] for k in labels}
        for s in speeds:
            for m in modes:
                group = [r for r in at if abs(r.speed) == s and r.mode == m]
                thesis = THESIS_FINAL.get(location, {}).get(s, {}).get(TELEOP if m == TELEOP else "code")
                rows["x initial"].append(_fmt(finite_mean([r.start[0] for r in group]), 4))
                rows["y initial"].append(_fmt(finite_mean([r.start[1] for r in group]), 4))
                rows["yaw initial"].append(_fmt(finite_mean([r.start[2] for r in group]), 6))
                rows["x final"].append(_fmt(finite_mean([r.final[0] for r in group]), 4))
                rows["y final"].append(_fmt(finite_mean([r.final[1] for r in group]), 4))
                for axis, label in ((0, "x expected (line eq.)"), (1, "y expected (line eq.)")):
                    expected = [r.expected_final["line_equation"][axis] for r in group]
                    rows[label].append(_fmt(finite_mean(expected), 4))
                rows["thesis x final"].append(_fmt(thesis[0] if thesis and m in ("thesis", TELEOP) else None, 4))
                rows["thesis y final"].append(_fmt(thesis[1] if thesis and m in ("thesis", TELEOP) else None, 4))
                rows["final lateral m"].append(_fmt(finite_mean([r.final_lateral_m for r in group])))
                rows["RMS lateral m"].append(_fmt(finite_mean([r.rms_lateral_m for r in group])))
                rows["distance m"].append(_fmt(finite_mean([r.distance_m for r in group]), 1))
        for name, cells in rows.items():
            out.append("| {} | {} |".format(name, " | ".join(cells)))
        out.append("")
    sweeps = [r for r in runs if r.sweep and not r.error]
    for sweep, figure in (("gain", "Fig 5.4: recovery gain"), ("deadband", "Fig 5.5: yaw deadband")):
        for mode in COLUMNS:
            group = sorted((r for r in sweeps if r.sweep == sweep and r.mode == mode), key=lambda r: r.sweep_value)
            if not group:
                continue
            out.append("### Sweep of the thesis's {} ({}, {}, {} mode, {} m/s)\n".format(
                figure, group[0].location, group[0].robot, mode, abs(group[0].speed)))
            out.append("| {} | final lateral m | RMS lateral m | max lateral m |".format(sweep))
            out.append("|---|---|---|---|")
            for r in group:
                out.append("| {:g} | {} | {} | {} |".format(r.sweep_value, _fmt(r.final_lateral_m),
                                                         _fmt(r.rms_lateral_m), _fmt(r.max_lateral_m)))
            out.append("")
    failed = [r for r in runs if r.error]
    if failed:
        out.append("### Failed runs\n")
        for r in failed:
            out.append("- {} {} {} {} m/s repeat {}: {}".format(r.world, r.location, r.mode, r.speed, r.repeat,
                                                                r.error))
        out.append("")
    return "\n".join(out)


def plot_runs(runs: Sequence[RunSummary], out_dir: str, terrain_loader: Optional[Callable[[str], Any]] = None
              ) -> List[str]:
    """Figs 5.6-5.12 style PNGs: every location's paths over the terrain's contours with the intended line,
    the expected and final points and a zoom of the end; and a bar chart of final deviation by mode."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = COLOURS
    written = []
    ok = [r for r in runs if not r.error and r.trajectory and not r.sweep]
    for robot_name, location in sorted({(r.robot, r.location) for r in ok}):
        at = [r for r in ok if r.location == location and r.robot == robot_name]
        fig, (ax, zoom) = plt.subplots(1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [3, 2]})
        terrain = terrain_loader(at[0].world) if terrain_loader else None
        for axis in (ax, zoom):
            if terrain is not None:
                contour = axis.contourf(terrain.xs, terrain.ys, terrain.heights.T, levels=20, cmap="terrain", alpha=0.5)
            x0, y0, yaw0 = at[0].start
            reach = max(r.distance_m for r in at) * 1.1
            sign = -1.0 if at[0].speed < 0 else 1.0
            axis.plot([x0, x0 + sign * reach * math.cos(yaw0)], [y0, y0 + sign * reach * math.sin(yaw0)], "k--",
                      lw=1, label="intended line")
            for r in at:
                xs, ys = zip(*r.trajectory)
                axis.plot(xs, ys, color=colours.get(r.mode, "k"), lw=1.2,
                          label="{} {:.2f} m/s".format(r.mode, abs(r.speed)))
                axis.plot(*r.final[:2], "o", color=colours.get(r.mode, "k"), ms=4)
                axis.plot(*r.expected_final["line_equation"], "x", color=colours.get(r.mode, "k"), ms=6)
            for column, marker in (("code", "s"), (TELEOP, "^")):   # the thesis's own finals (Tables 7-9)
                finals = [cell[column] for cell in THESIS_FINAL.get(location, {}).values()
                          if cell[column][0] is not None]
                if finals:
                    axis.plot([f[0] for f in finals], [f[1] for f in finals], marker, color="k", mfc="none", ms=7,
                              label="thesis's {} finals".format("Code" if column == "code" else "Teleop"))
            axis.set_aspect("equal", adjustable="datalim")
            axis.set_xlabel("x [m]")
            axis.set_ylabel("y [m]")
        ends = [r.final[:2] for r in at]
        cx = sum(e[0] for e in ends) / len(ends)
        cy = sum(e[1] for e in ends) / len(ends)
        span = max(0.5, max(max(abs(e[0] - cx), abs(e[1] - cy)) for e in ends) * 1.4)
        zoom.set_xlim(cx - span, cx + span)
        zoom.set_ylim(cy - span, cy + span)
        zoom.set_title("end of the run (o final, x expected; open: the thesis's)")
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        ax.legend(unique.values(), unique.keys(), fontsize=7, loc="best")
        ax.set_title("{}: {} world".format(location, at[0].world))
        if terrain is not None:
            fig.colorbar(contour, ax=zoom, label="height [m]")
        suffix = "" if robot_name == THESIS_LOCATIONS.get(location, ("", robot_name))[1] else "_" + robot_name
        path = os.path.join(out_dir, "trajectories_{}{}.png".format(location, suffix))
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    for sweep in ("gain", "deadband"):
        swept = [r for r in runs if r.sweep == sweep and not r.error and r.trajectory]
        modes = [m for m in COLUMNS if any(r.mode == m for r in swept)]
        if not modes:
            continue
        fig, axes = plt.subplots(len(modes), 1, figsize=(10, 4.2 * len(modes)), squeeze=False)
        for ax, mode in zip(axes[:, 0], modes):
            for r in sorted((r for r in swept if r.mode == mode), key=lambda r: r.sweep_value):
                xs, ys = zip(*r.trajectory)
                ax.plot(xs, ys, lw=1.1, label="{} {:g}".format(sweep, r.sweep_value))
            ax.axhline(0.0, color="k", ls="--", lw=0.8)
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m] (lateral)")
            ax.legend(fontsize=7, ncol=2)
            ax.set_title("{} mode: trajectories by {} (thesis Fig {})".format(mode, sweep,
                                                                            "5.4" if sweep == "gain" else "5.5"))
        fig.tight_layout()
        path = os.path.join(out_dir, "sweep_{}.png".format(sweep))
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    if ok:
        fig, ax = plt.subplots(figsize=(9, 4.5))
        ok = [r for r in ok if r.robot == THESIS_LOCATIONS.get(r.location, ("", r.robot))[1]] or ok
        keys = sorted({(r.location, r.mode) for r in ok})
        locations = sorted({k[0] for k in keys})
        modes = [m for m in (TELEOP,) + CONTROL_MODES if any(k[1] == m for k in keys)]   # Teleop first
        width = 0.8 / max(1, len(modes))
        for i, mode in enumerate(modes):
            values = [finite_mean([abs(r.final_lateral_m) for r in ok if r.location == loc and r.mode == mode]) or 0.0
                      for loc in locations]
            ax.bar([j + i * width for j in range(len(locations))], values, width, label=mode, color=colours[mode])
        ax.set_xticks([j + width * (len(modes) - 1) / 2 for j in range(len(locations))])
        ax.set_xticklabels(locations)
        ax.set_yscale("log")
        ax.set_ylabel("|final lateral deviation| [m]")
        ax.legend()
        ax.set_title("Final deviation from the intended line, by mode (log scale)")
        fig.tight_layout()
        path = os.path.join(out_dir, "deviation_by_mode.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def write_report(out_dir: str, runs: Optional[List[RunSummary]] = None) -> str:
    """``tables.md`` and the plots of the campaign in ``out_dir``, of ``runs`` (default: its summary.json);
    returns the tables."""
    runs = load_summary(out_dir) if runs is None else runs
    header = "Campaign results"
    config_path = os.path.join(out_dir, "campaign.json")
    if os.path.exists(config_path):
        with open(config_path) as handle:
            config = json.load(handle)
        header += " ({}, seed {}; {}; {} physics; {} runs in {:.0f} s wall, {} jobs, {}; commit {})".format(
            config["kind"], config["seed"], rates_text(config["rates"]), config.get("physics_engine", "bullet"),
            config["runs"], config["wall_s"], config["jobs"], config["date"], config.get("commit") or "unknown")
    # The thesis-shaped tables are of the runs on the robot's own odometry (and Teleop); pose_sources.md compares
    # the pose sources where a campaign ran several.
    on_odometry = [r for r in runs if r.pose_source in ("", DEFAULT_POSE_SOURCE)]
    tables = tables_markdown(on_odometry)
    write_pose_report(runs, out_dir, header)
    write_policy_report(runs, out_dir, header)
    with atomic_write(os.path.join(out_dir, "tables.md")) as handle:
        handle.write("# {}\n\n{}".format(header, tables))
    cells = validation_rows(on_odometry)
    if cells:
        with atomic_write(os.path.join(out_dir, "validation.md")) as handle:
            handle.write("# Against the thesis's Tables 6-9: {}\n\n{}\n".format(header,
                                                                              validation_markdown(on_odometry)))
        plot_validation(cells, os.path.join(out_dir, "validation.png"))
    plot_runs(on_odometry, out_dir, load_world)
    return tables
