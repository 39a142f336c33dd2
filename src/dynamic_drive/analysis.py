"""Analysis of straight-line runs: deviation from the intended line, the thesis's expected final positions,
and the tables and plots of its chapter 5. ROS-free (runs are lists of samples, read from bags elsewhere).

World frame (x, y) in m, yaw in rad. The intended line passes through the start position along the start yaw
(``yaw_initial``); the lateral deviation is positive to the left of it, looking along the start yaw.
"""
import csv
import json
import math
import os
from dataclasses import asdict, dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

# The thesis's average measurements (Tables 2-9) to print next to ours. Speeds in m/s.
THESIS_FINAL = {
    # location: {speed: {"code": (x, y), "teleop": (x, y)}}; None where the table gives no value
    "location1": {0.11: {"code": (None, -0.0106694), "teleop": (None, 10.07538)},
                  0.15: {"code": (None, 0.047632), "teleop": (None, 7.013503)},
                  0.25: {"code": (None, 0.1571106), "teleop": (None, 3.650052)}},
    "location2": {0.8053: {"code": (58.2942, 90.5890), "teleop": (57.8994, 90.1814)},
                  1.0718: {"code": (58.2614, 90.4875), "teleop": (57.3758, 90.3627)},
                  1.5692: {"code": (56.7408, 90.5192), "teleop": (57.3790, 90.1819)}},
    "location3": {0.8053: {"code": (-24.6379, -6.8446), "teleop": (-26.1948, -10.2306)},
                  1.0718: {"code": (-25.8931, -6.8523), "teleop": (-25.4987, -10.2604)},
                  1.5692: {"code": (-25.2574, -6.8496), "teleop": (-21.9918, -12.3971)}},
    "location4": {0.8053: {"code": (16.0029, -23.3563), "teleop": (15.0731, -28.1254)},
                  1.0718: {"code": (16.7241, -25.2528), "teleop": (15.9400, -27.8872)},
                  1.5692: {"code": (16.5101, -25.3098), "teleop": (16.8976, -28.0113)}},
}
THESIS_TABLE = {"location1": (2, 6), "location2": (3, 7), "location3": (4, 8), "location4": (5, 9)}


def lateral_offset(x: float, y: float, start: Tuple[float, float, float]) -> float:
    """Signed distance (m) of (x, y) from the line through start[:2] along start[2], left positive."""
    x0, y0, yaw0 = start
    return -(x - x0) * math.sin(yaw0) + (y - y0) * math.cos(yaw0)


def along_line(x: float, y: float, start: Tuple[float, float, float]) -> float:
    """Signed distance (m) of (x, y) along the line from the start (negative when reversing)."""
    x0, y0, yaw0 = start
    return (x - x0) * math.cos(yaw0) + (y - y0) * math.sin(yaw0)


def expected_by_line_equation(start: Tuple[float, float, float], final_x: float,
                              final_y: float) -> Tuple[float, float]:
    """Thesis eqs. 4.4-4.6: the point of y = m x + b (m = tan yaw0, b = y0 - m x0) at the final x.

    The thesis's form breaks down when the line runs along y (yaw0 near +-pi/2, location 2: m -> inf); there
    the final y is kept and x is taken on the line (x = (y - b) / m), which is the same line.
    """
    x0, y0, yaw0 = start
    if abs(math.cos(yaw0)) > abs(math.sin(yaw0)):
        m = math.tan(yaw0)
        return final_x, m * final_x + (y0 - m * x0)
    inverse_slope = math.cos(yaw0) / math.sin(yaw0)
    return x0 + (final_y - y0) * inverse_slope, final_y


def expected_by_dead_reckoning(start: Tuple[float, float, float], speed: float, seconds: float) -> Tuple[float, float]:
    """Thesis eqs. 4.7-4.8 (with the angle in radians): x0 + cos(yaw0) v t, y0 + sin(yaw0) v t."""
    x0, y0, yaw0 = start
    return x0 + math.cos(yaw0) * speed * seconds, y0 + math.sin(yaw0) * speed * seconds


@dataclass
class RunSummary:
    """One run of the campaign (the keys of summary.json)."""

    world: str
    location: str
    robot: str
    mode: str                 # teleop | thesis | pid | line
    speed: float              # m/s, signed
    repeat: int
    seed: int
    distance_m: float = float("nan")
    final_lateral_m: float = float("nan")
    rms_lateral_m: float = float("nan")
    max_lateral_m: float = float("nan")
    start: List[float] = field(default_factory=list)           # x, y, yaw
    final: List[float] = field(default_factory=list)           # x, y, yaw
    expected_final: Dict[str, List[float]] = field(default_factory=dict)
    sim_s: float = float("nan")
    wall_s: float = float("nan")
    bag: str = ""
    error: str = ""
    driving_s: float = float("nan")
    sweep: str = ""           # "gain" or "deadband" for the tuning sweeps (kept out of the location tables)
    sweep_value: float = float("nan")
    trajectory: List[List[float]] = field(default_factory=list)   # [x, y] subsampled, for plots (not in CSV)


def summarise(run: RunSummary, samples: Sequence[Tuple[float, float, float, float]],
              start: Tuple[float, float, float]) -> RunSummary:
    """Fill ``run`` from ground-truth samples (t, x, y, yaw) and the start pose (x, y, yaw)."""
    if not samples:
        run.error = run.error or "no ground-truth samples"
        return run
    lateral = [lateral_offset(x, y, start) for _, x, y, _ in samples]
    t_end, x_end, y_end, yaw_end = samples[-1]
    run.start = list(start)
    run.final = [x_end, y_end, yaw_end]
    run.final_lateral_m = lateral[-1]
    run.max_lateral_m = max(abs(v) for v in lateral)
    run.rms_lateral_m = math.sqrt(sum(v * v for v in lateral) / len(lateral))
    run.distance_m = abs(along_line(x_end, y_end, start))
    moving = [t for (t, x, y, _), (_, x2, y2, _) in zip(samples, samples[1:]) if math.hypot(x2 - x, y2 - y) > 1e-3]
    run.driving_s = (moving[-1] - moving[0]) if len(moving) > 1 else 0.0
    run.sim_s = t_end - samples[0][0]
    run.expected_final = {
        "line_equation": list(expected_by_line_equation(start, x_end, y_end)),
        "dead_reckoning": list(expected_by_dead_reckoning(start, run.speed, run.driving_s)),
    }
    step = max(1, len(samples) // 400)
    run.trajectory = [[x, y] for _, x, y, _ in samples[::step]] + [[x_end, y_end]]
    return run


CSV_KEYS = ("world", "location", "robot", "mode", "speed", "repeat", "seed", "distance_m", "final_lateral_m",
            "rms_lateral_m", "max_lateral_m", "start", "final", "expected_final", "sim_s", "wall_s", "bag", "error",
            "sweep", "sweep_value")


def write_summary(runs: Sequence[RunSummary], out_dir: str) -> None:
    """summary.json (every key, with trajectories) and summary.csv (scalars, no trajectories)."""
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "summary.json"), "w") as handle:
        json.dump([asdict(r) for r in runs], handle, indent=1)
    with open(os.path.join(out_dir, "summary.csv"), "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_KEYS)
        for r in runs:
            row = asdict(r)
            writer.writerow([json.dumps(row[k]) if isinstance(row[k], (list, dict)) else row[k] for k in CSV_KEYS])


def load_summary(out_dir: str) -> List[RunSummary]:
    """The runs of a campaign's ``summary.json`` (as written by :func:`write_summary`)."""
    with open(os.path.join(out_dir, "summary.json")) as handle:
        return [RunSummary(**entry) for entry in json.load(handle)]


def _fmt(value: Optional[float], digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    return "{:.{}f}".format(value, digits)


def _mean(values: List[float]) -> Optional[float]:
    values = [v for v in values if not math.isnan(v)]
    return sum(values) / len(values) if values else None


def deviation_markdown(runs: Sequence[RunSummary]) -> str:
    """Final lateral deviation (m) by robot, location, speed and mode: the mean, and the range and count where
    repeated (the README's summary table)."""
    modes = ("thesis", "pid", "line", "teleop")
    ok = [r for r in runs if not r.error and not r.sweep]
    lines = ["| robot | location | speed m/s | thesis | pid | line | Teleop |", "|---|---|---|---|---|---|---|"]
    for robot, location, speed in sorted({(r.robot, r.location, abs(r.speed)) for r in ok},
                                         key=lambda k: (k[0] != "husky", k[0], k[1], k[2])):
        cells = []
        for mode in modes:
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
        modes = [m for m in ("thesis", "pid", "line", "teleop") if any(r.mode == m for r in at)]
        initial_table, final_table = THESIS_TABLE.get(location, (None, None))
        world = at[0].world
        robot = ", robot " + at[0].robot if at[0].robot != "husky" else ""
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
                thesis = THESIS_FINAL.get(location, {}).get(s, {}).get("teleop" if m == "teleop" else "code")
                rows["x initial"].append(_fmt(_mean([r.start[0] for r in group]), 4))
                rows["y initial"].append(_fmt(_mean([r.start[1] for r in group]), 4))
                rows["yaw initial"].append(_fmt(_mean([r.start[2] for r in group]), 6))
                rows["x final"].append(_fmt(_mean([r.final[0] for r in group]), 4))
                rows["y final"].append(_fmt(_mean([r.final[1] for r in group]), 4))
                for axis, label in ((0, "x expected (line eq.)"), (1, "y expected (line eq.)")):
                    expected = [r.expected_final["line_equation"][axis] for r in group]
                    rows[label].append(_fmt(_mean(expected), 4))
                rows["thesis x final"].append(_fmt(thesis[0] if thesis and m in ("thesis", "teleop") else None, 4))
                rows["thesis y final"].append(_fmt(thesis[1] if thesis and m in ("thesis", "teleop") else None, 4))
                rows["final lateral m"].append(_fmt(_mean([r.final_lateral_m for r in group])))
                rows["RMS lateral m"].append(_fmt(_mean([r.rms_lateral_m for r in group])))
                rows["distance m"].append(_fmt(_mean([r.distance_m for r in group]), 1))
        for name, cells in rows.items():
            out.append("| {} | {} |".format(name, " | ".join(cells)))
        out.append("")
    sweeps = [r for r in runs if r.sweep and not r.error]
    for sweep, figure in (("gain", "Fig 5.4: recovery gain"), ("deadband", "Fig 5.5: yaw deadband")):
        group = sorted((r for r in sweeps if r.sweep == sweep), key=lambda r: r.sweep_value)
        if not group:
            continue
        out.append("### Sweep of the thesis's {} (location1, thesis mode, {} m/s)\n".format(
            figure, abs(group[0].speed)))
        out.append("| {} | final lateral m | RMS lateral m | max lateral m |".format(sweep))
        out.append("|---|---|---|---|")
        for r in group:
            out.append("| {:g} | {} | {} | {} |".format(r.sweep_value, _fmt(r.final_lateral_m), _fmt(r.rms_lateral_m),
                                                     _fmt(r.max_lateral_m)))
        out.append("")
    failed = [r for r in runs if r.error]
    if failed:
        out.append("### Failed runs\n")
        for r in failed:
            out.append("- {} {} {} {} m/s repeat {}: {}".format(r.world, r.location, r.mode, r.speed, r.repeat,
                                                                r.error))
        out.append("")
    return "\n".join(out)


def plot_runs(runs: Sequence[RunSummary], out_dir: str, terrain_loader: Any = None) -> List[str]:
    """Figs 5.6-5.12 style PNGs: every location's paths over the terrain's contours with the intended line,
    the expected and final points and a zoom of the end; and a bar chart of final deviation by mode."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"teleop": "tab:red", "thesis": "tab:green", "pid": "tab:blue", "line": "tab:purple"}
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
            axis.set_aspect("equal", adjustable="datalim")
            axis.set_xlabel("x [m]")
            axis.set_ylabel("y [m]")
        ends = [r.final[:2] for r in at]
        cx = sum(e[0] for e in ends) / len(ends)
        cy = sum(e[1] for e in ends) / len(ends)
        span = max(0.5, max(max(abs(e[0] - cx), abs(e[1] - cy)) for e in ends) * 1.4)
        zoom.set_xlim(cx - span, cx + span)
        zoom.set_ylim(cy - span, cy + span)
        zoom.set_title("end of the run (o final, x expected)")
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        ax.legend(unique.values(), unique.keys(), fontsize=7, loc="best")
        ax.set_title("{}: {} world".format(location, at[0].world))
        if terrain is not None:
            fig.colorbar(contour, ax=zoom, label="height [m]")
        suffix = "" if robot_name == "husky" else "_" + robot_name
        path = os.path.join(out_dir, "trajectories_{}{}.png".format(location, suffix))
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    for sweep in ("gain", "deadband"):
        group = sorted((r for r in runs if r.sweep == sweep and not r.error and r.trajectory),
                       key=lambda r: r.sweep_value)
        if not group:
            continue
        fig, ax = plt.subplots(figsize=(10, 5))
        for r in group:
            xs, ys = zip(*r.trajectory)
            ax.plot(xs, ys, lw=1.1, label="{} {:g}".format(sweep, r.sweep_value))
        ax.axhline(0.0, color="k", ls="--", lw=0.8)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m] (lateral)")
        ax.legend(fontsize=7, ncol=2)
        ax.set_title("Trajectories by {} (thesis Fig {})".format(sweep, "5.4" if sweep == "gain" else "5.5"))
        fig.tight_layout()
        path = os.path.join(out_dir, "sweep_{}.png".format(sweep))
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    if ok:
        fig, ax = plt.subplots(figsize=(9, 4.5))
        ok = [r for r in ok if r.robot == "husky"] or ok
        keys = sorted({(r.location, r.mode) for r in ok})
        locations = sorted({k[0] for k in keys})
        modes = [m for m in ("teleop", "thesis", "pid", "line") if any(k[1] == m for k in keys)]
        width = 0.8 / max(1, len(modes))
        for i, mode in enumerate(modes):
            values = [_mean([abs(r.final_lateral_m) for r in ok if r.location == loc and r.mode == mode]) or 0.0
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
