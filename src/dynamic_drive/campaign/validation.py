"""The campaign against the thesis on its own cells: every cell of Tables 6-9, the thesis's final position beside
ours, and the lateral deviations worked out from the thesis's own start and final positions. ROS-free.

Like with like: our run is read where it has gone as far along the thesis's start line of that cell and column
as the thesis's final did (``RunSummary.thesis_reading``, interpolated in the run's ground truth), and its
lateral deviation is taken from that same line. A run that failed (an error, a cap it hit, short of the
thesis's distance) is left out of every mean and listed.

The criterion, fixed before the runs (docs/validation.md): per location and column, over its three speeds,
bias = mean(ours - thesis) and SE = sqrt(s_thesis^2 + s_ours^2) / sqrt(3), s being the standard deviation over
the three speeds; the two agree when |bias| <= 2 SE and the mean laterals have the same sign.

The thesis's "Code" is Annex B as it ran: our ``listing`` mode; its Teleop is ours. Location 1's Table 6 gives
y only (the runs are "approximately 50 meters" along x), so its distance between finals is in y; its "y
expected" was computed as ``tan(yaw)`` with the yaw taken in degrees, which both readings below show.
"""
import math
import statistics
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

from dynamic_drive.campaign.montecarlo import estimate
from dynamic_drive.campaign.results import RunSummary, finite_mean
from dynamic_drive.campaign.thesis import (
    CODE,
    LOCATION1_RUN,
    SPEEDS_EMPTY_WORLD,
    TELEOP_COLUMN,
    THESIS_FINAL,
    THESIS_LOCATIONS,
    THESIS_START,
    THESIS_Y_EXPECTED,
    column_of,
    thesis_along,
)
from dynamic_drive.files import atomic_path
from dynamic_drive.geometry import Line, along_line, lateral_offset
from dynamic_drive.teleop import TELEOP

THESIS_CODE_MODE = "listing"   # what the thesis's Code column ran
OTHER_MODES = ("thesis", "pid", "line")


def _cell(value: Optional[float], digits: int = 3, signed: bool = True) -> str:
    if value is None:
        return "-"
    return ("{:+.{}f}" if signed else "{:.{}f}").format(value, digits)


def thesis_lateral(location: str, speed: float, column: str) -> float:
    """The thesis's own final lateral deviation (m) from the line through its start pose along its start yaw
    (radians), from its Tables 2-9."""
    final = THESIS_FINAL[location][speed][column]
    start = THESIS_START[location][speed][column]
    x = final[0] if final[0] is not None else start[0] + LOCATION1_RUN
    return lateral_offset(x, final[1], start)


def reading_at(points: Sequence[Tuple[float, float]], start: Line, along: float) -> Optional[Tuple[float, float]]:
    """The first point (x, y) of a trajectory at ``along`` m along the line ``start`` (signed, as along_line),
    interpolated between the samples either side; None if the run never got that far."""
    sign = -1.0 if along < 0.0 else 1.0
    previous = None
    for x, y in points:
        here = sign * along_line(x, y, start)
        if here >= abs(along):
            if previous is None:
                return x, y
            (px, py), before = previous
            share = (abs(along) - before) / (here - before) if here > before else 1.0
            return px + share * (x - px), py + share * (y - py)
        previous = ((x, y), here)
    return None


def thesis_reading(location: str, speed: float, mode: str,
                   points: Sequence[Tuple[float, float]]) -> Optional[Tuple[float, float]]:
    """Where a run of a thesis cell is read: at the thesis's along-track distance of that cell and column;
    None for a run of no thesis cell, or one that never got there."""
    column = column_of(mode)
    cell = THESIS_START.get(location, {}).get(abs(speed))
    if cell is None:
        return None
    return reading_at(points, cell[column], thesis_along(location, abs(speed), column))


def thesis_lateral_as_printed(speed: float, column: str) -> float:
    """Location 1: the thesis's y final minus its own "y expected" (Table 6), which took tan of a yaw in degrees."""
    return THESIS_FINAL["location1"][speed][column][1] - THESIS_Y_EXPECTED[speed][column]


def _ours(runs: Sequence[RunSummary], location: str, speed: float, mode: str) -> List[RunSummary]:
    return [r for r in runs if r.location == location and abs(r.speed) == speed and r.mode == mode and not r.error
            and not r.sweep]


def _read(run: RunSummary, start: Line) -> Tuple[float, float, float]:
    """(x, y, lateral from the thesis's start line) of a run: at its thesis reading, else at its final."""
    x, y = run.thesis_reading if run.thesis_reading else run.final[:2]
    return x, y, lateral_offset(x, y, start)


@dataclass(frozen=True)
class Cell:
    """One column of one cell of Tables 6-9 against our runs of it (m)."""

    location: str
    robot: str
    speed: float
    column: str                # CODE or TELEOP_COLUMN
    runs: int                  # our repeats of it
    thesis_final: Tuple[Optional[float], float]
    final: Tuple[float, float]  # ours, mean over the repeats
    gap: float                 # distance between the two finals (location 1: in y)
    thesis_lateral: float      # from the thesis's own start and final
    lateral: float             # ours, mean

    @property
    def label(self) -> str:
        return "Code (listing)" if self.column == CODE else "Teleop"


def validation_rows(runs: Sequence[RunSummary]) -> List[Cell]:
    """Every cell of Tables 6-9 and column (Code = listing, Teleop) that the runs cover."""
    cells: List[Cell] = []
    for location, (_, robot, speeds, _) in THESIS_LOCATIONS.items():
        for speed in speeds:
            for column, mode in ((CODE, THESIS_CODE_MODE), (TELEOP_COLUMN, TELEOP)):
                ours = _ours(runs, location, speed, mode)
                readings = [_read(r, THESIS_START[location][speed][column]) for r in ours]
                x, y, lateral = (finite_mean([reading[k] for reading in readings]) for k in range(3))
                if x is None or y is None or lateral is None:
                    continue
                thesis_x, thesis_y = THESIS_FINAL[location][speed][column]
                gap = abs(y - thesis_y) if thesis_x is None else math.hypot(x - thesis_x, y - thesis_y)
                cells.append(Cell(location, robot, speed, column, len(ours), (thesis_x, thesis_y), (x, y), gap,
                                  thesis_lateral(location, speed, column), lateral))
    return cells


SLOPES = ("location2", "location3", "location4")


@dataclass(frozen=True)
class Agreement:
    """The criterion on one location and column, over its speeds (m)."""

    location: str
    column: str
    speeds: int
    thesis_mean: float
    our_mean: float
    bias: float   # mean(ours - thesis)
    se: float     # sqrt(s_thesis^2 + s_ours^2) / sqrt(n)

    @property
    def agrees(self) -> bool:
        return abs(self.bias) <= 2.0 * self.se and (self.thesis_mean >= 0.0) == (self.our_mean >= 0.0)


def agreements(cells: Sequence[Cell]) -> List[Agreement]:
    """The criterion for every location of ``SLOPES`` and column that has all its speeds."""
    out = []
    for location in SLOPES:
        for column in (CODE, TELEOP_COLUMN):
            chosen = [c for c in cells if c.location == location and c.column == column]
            if len(chosen) < 2 or len(chosen) != len(THESIS_LOCATIONS[location][2]):
                continue
            thesis = [c.thesis_lateral for c in chosen]
            ours = [c.lateral for c in chosen]
            se = math.sqrt(statistics.variance(thesis) + statistics.variance(ours)) / math.sqrt(len(chosen))
            out.append(Agreement(location, column, len(chosen), statistics.fmean(thesis), statistics.fmean(ours),
                                 statistics.fmean([o - t for o, t in zip(ours, thesis)]), se))
    return out


def _agreement_markdown(rows: Sequence[Agreement]) -> List[str]:
    out = ["| location | column | thesis mean lateral m | our mean lateral m | bias m | 2 SE m | agrees |",
           "|---|---|---|---|---|---|---|"]
    for a in rows:
        out.append("| {} | {} | {:+.3f} | {:+.3f} | {:+.3f} | {:.3f} | {} |".format(
            a.location, "Code (listing)" if a.column == CODE else "Teleop", a.thesis_mean, a.our_mean, a.bias,
            2.0 * a.se, "yes" if a.agrees else "no"))
    for column, label in ((CODE, "Code (listing)"), (TELEOP_COLUMN, "Teleop")):
        chosen = [a for a in rows if a.column == column]
        if chosen:
            out.append("| {} agrees at {} of {} locations | | | | | | |".format(
                label, sum(a.agrees for a in chosen), len(chosen)))
    return out


MIN_SEEDS = 3   # runs of a cell that make an interval: a Monte Carlo's seeds, not the thesis grid's two repeats


def _intervals_markdown(runs: Sequence[RunSummary]) -> List[str]:
    """With several seeds per cell: how many Teleop cells of locations 2-4 have the thesis's lateral inside
    our 95 % interval of the mean."""
    inside, total, rows = 0, 0, []
    for location in SLOPES:
        for speed in THESIS_LOCATIONS[location][2]:
            start = THESIS_START[location][speed][TELEOP_COLUMN]
            ours = estimate([_read(r, start)[2] for r in _ours(runs, location, speed, TELEOP)])
            if ours is None or ours.n < MIN_SEEDS:
                continue
            thesis = thesis_lateral(location, speed, TELEOP_COLUMN)
            hit = abs(thesis - ours.mean) <= ours.ci95
            inside, total = inside + hit, total + 1
            rows.append("| {} | {:g} | {:+.3f} | {} | {} |".format(location, speed, thesis, ours.text(),
                                                                  "yes" if hit else "no"))
    if not total:
        return []
    return (["", "Teleop, the thesis's lateral against our 95 % interval over the seeds: inside at {} of {} "
             "cells.".format(inside, total), "",
             "| location | speed m/s | thesis lateral m | ours: mean ± 95 % (sd) | inside |", "|---|---|---|---|---|"]
            + rows)


def failed_runs(runs: Sequence[RunSummary]) -> List[RunSummary]:
    """The runs of thesis cells that failed, left out of every mean above."""
    return [r for r in runs if r.error and not r.sweep and r.location in THESIS_START]


def _summary(cells: Sequence[Cell], column: str, locations: Tuple[str, ...], lateral: bool = False) -> str:
    values = [abs(c.lateral - c.thesis_lateral) if lateral else c.gap for c in cells
              if c.column == column and c.location in locations]
    if not values:
        return "-"
    return "median {:.2f} m, max {:.2f} m (n = {})".format(statistics.median(values), max(values), len(values))


def _pose_sources_text(runs: Sequence[RunSummary]) -> str:
    """Where the control2 runs' position came from, in words (a campaign before runs recorded it: ground
    truth, what sim.launch gave control2 then)."""
    sources = sorted({r.pose_source or "ground_truth (then sim.launch's)" for r in runs if r.mode != TELEOP})
    return ", ".join(sources) or "none"


def validation_markdown(runs: Sequence[RunSummary]) -> str:
    """The tables of docs/validation.md: every cell, a summary, location 1's two readings, our other modes."""
    rows = validation_rows(runs)
    out = ["| location | robot | speed m/s | column | thesis x final | thesis y final | our x read | our y read "
           "| distance m | thesis lateral m | our lateral m | lateral difference m | n |", "|---" * 13 + "|"]
    for c in rows:
        out.append("| {} | {} | {:g} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            c.location, c.robot, c.speed, c.label, _cell(c.thesis_final[0], 4), _cell(c.thesis_final[1], 4),
            _cell(c.final[0], 4), _cell(c.final[1], 4), _cell(c.gap, 2, signed=False), _cell(c.thesis_lateral),
            _cell(c.lateral), _cell(c.lateral - c.thesis_lateral), c.runs))
    out += ["", "The criterion (per location and column, over its three speeds):", ""] + _agreement_markdown(
        agreements(rows))
    out += _intervals_markdown(runs)
    failed = failed_runs(runs)
    out += ["", "Failed runs, left out of the means: {}".format(
        "; ".join("{} {} {:g} m/s repeat {}: {}".format(r.location, r.mode, abs(r.speed), r.repeat, r.error)
                  for r in failed) if failed else "none.")]
    out += ["", "| between the thesis's finals and ours | Code (listing) | Teleop |", "|---|---|---|"]
    for label, lateral in (("distance", False), ("lateral difference", True)):
        out += ["| {}, location 1 (y only) | {} | {} |".format(label, _summary(rows, CODE, ("location1",), lateral),
                                                            _summary(rows, TELEOP_COLUMN, ("location1",), lateral)),
                "| {}, locations 2-4 | {} | {} |".format(label, _summary(rows, CODE, SLOPES, lateral),
                                                       _summary(rows, TELEOP_COLUMN, SLOPES, lateral))]
    out += ["", "Location 1 (Table 6), the thesis's lateral deviation read two ways: its y final minus its own \"y "
            "expected\" (tan of the start yaw in degrees), and minus the line through its start along the start "
            "yaw in radians:", "", "| speed m/s | column | y final | y expected (printed) | lateral, as printed "
            "| lateral, yaw in radians |", "|---|---|---|---|---|---|"]
    for speed in SPEEDS_EMPTY_WORLD:
        for column in (CODE, TELEOP_COLUMN):
            out.append("| {:g} | {} | {:+.4f} | {:+.4f} | {:+.4f} | {:+.4f} |".format(
                speed, "Code" if column == CODE else "Teleop", THESIS_FINAL["location1"][speed][column][1],
                THESIS_Y_EXPECTED[speed][column], thesis_lateral_as_printed(speed, column),
                thesis_lateral("location1", speed, column)))
    others = [(location, speed) for location, (_, _, speeds, _) in THESIS_LOCATIONS.items() for speed in speeds
              if any(_ours(runs, location, speed, mode) for mode in OTHER_MODES)]
    if others:
        out += ["", "Our modes on the same cells (from the Code column's start pose), final lateral deviation m; "
                "control2's position from " + _pose_sources_text(runs) + ":", "",
                "| location | speed m/s | listing | " + " | ".join(OTHER_MODES) + " | Teleop |",
                "|---" * (4 + len(OTHER_MODES)) + "|"]
        for location, speed in others:
            cells = [_cell(finite_mean([r.final_lateral_m for r in _ours(runs, location, speed, mode)]))
                     for mode in (THESIS_CODE_MODE,) + OTHER_MODES + (TELEOP,)]
            out.append("| {} | {:g} | {} |".format(location, speed, " | ".join(cells)))
    return "\n".join(out)


def plot_validation(cells: Sequence[Cell], path: str) -> None:
    """validation.png: our final lateral deviation against the thesis's, one point per cell (Code and Teleop
    columns, a colour per location), with the line where they would be equal."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(6.5, 6.0))
    colours = dict(zip(THESIS_LOCATIONS, ("tab:blue", "tab:orange", "tab:green", "tab:red")))
    for cell in cells:
        axis.scatter(cell.thesis_lateral, cell.lateral, color=colours.get(cell.location, "gray"),
                     marker="o" if cell.column == CODE else "^", s=45)
    values = [v for c in cells for v in (c.thesis_lateral, c.lateral)] or [0.0, 1.0]
    low, high = min(values) - 0.5, max(values) + 0.5
    axis.plot([low, high], [low, high], color="black", lw=0.8, ls="--", label="ours = thesis")
    for location, colour in colours.items():
        axis.scatter([], [], color=colour, label=location)
    axis.scatter([], [], color="gray", marker="o", label="Code (listing)")
    axis.scatter([], [], color="gray", marker="^", label="Teleop")
    axis.set_xlim(low, high)
    axis.set_ylim(low, high)
    axis.set_aspect("equal")
    axis.set_xlabel("thesis: final lateral deviation, m")
    axis.set_ylabel("ours: final lateral deviation (mean), m")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8, loc="upper left")
    figure.tight_layout()
    with atomic_path(path) as partial:
        figure.savefig(partial, dpi=90)
    plt.close(figure)
