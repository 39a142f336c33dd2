"""The campaign against the thesis on its own cells: every cell of Tables 6-9, the thesis's final position beside
ours, and the lateral deviations worked out from the thesis's own start and final positions. ROS-free.

The thesis's "Code" is Annex B as it ran: our ``listing`` mode; its Teleop is ours. Location 1's Table 6 gives
y only (the runs are "approximately 50 meters" along x), so its distance between finals is in y; its "y
expected" was computed as ``tan(yaw)`` with the yaw taken in degrees, which both readings below show.
"""
import math
import os
import statistics
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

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
)
from dynamic_drive.geometry import lateral_offset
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


def thesis_lateral_as_printed(speed: float, column: str) -> float:
    """Location 1: the thesis's y final minus its own "y expected" (Table 6), which took tan of a yaw in degrees."""
    return THESIS_FINAL["location1"][speed][column][1] - THESIS_Y_EXPECTED[speed][column]


def _ours(runs: Sequence[RunSummary], location: str, speed: float, mode: str) -> List[RunSummary]:
    return [r for r in runs if r.location == location and abs(r.speed) == speed and r.mode == mode and not r.error
            and not r.sweep]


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
                x, y = finite_mean([r.final[0] for r in ours]), finite_mean([r.final[1] for r in ours])
                lateral = finite_mean([r.final_lateral_m for r in ours])
                if x is None or y is None or lateral is None:
                    continue
                thesis_x, thesis_y = THESIS_FINAL[location][speed][column]
                gap = abs(y - thesis_y) if thesis_x is None else math.hypot(x - thesis_x, y - thesis_y)
                cells.append(Cell(location, robot, speed, column, len(ours), (thesis_x, thesis_y), (x, y), gap,
                                  thesis_lateral(location, speed, column), lateral))
    return cells


def _summary(cells: Sequence[Cell], column: str, locations: Tuple[str, ...], lateral: bool = False) -> str:
    values = [abs(c.lateral - c.thesis_lateral) if lateral else c.gap for c in cells
              if c.column == column and c.location in locations]
    if not values:
        return "-"
    return "median {:.2f} m, max {:.2f} m (n = {})".format(statistics.median(values), max(values), len(values))


def validation_markdown(runs: Sequence[RunSummary]) -> str:
    """The tables of docs/validation.md: every cell, a summary, location 1's two readings, our other modes."""
    rows = validation_rows(runs)
    out = ["| location | robot | speed m/s | column | thesis x final | thesis y final | our x final | our y final "
           "| distance m | thesis lateral m | our lateral m | lateral difference m | n |", "|---" * 13 + "|"]
    for c in rows:
        out.append("| {} | {} | {:g} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            c.location, c.robot, c.speed, c.label, _cell(c.thesis_final[0], 4), _cell(c.thesis_final[1], 4),
            _cell(c.final[0], 4), _cell(c.final[1], 4), _cell(c.gap, 2, signed=False), _cell(c.thesis_lateral),
            _cell(c.lateral), _cell(c.lateral - c.thesis_lateral), c.runs))
    slopes = ("location2", "location3", "location4")
    out += ["", "| between the thesis's finals and ours | Code (listing) | Teleop |", "|---|---|---|"]
    for label, lateral in (("distance", False), ("lateral difference", True)):
        out += ["| {}, location 1 (y only) | {} | {} |".format(label, _summary(rows, CODE, ("location1",), lateral),
                                                            _summary(rows, TELEOP_COLUMN, ("location1",), lateral)),
                "| {}, locations 2-4 | {} | {} |".format(label, _summary(rows, CODE, slopes, lateral),
                                                       _summary(rows, TELEOP_COLUMN, slopes, lateral))]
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
        out += ["", "Our modes on the same cells (from the Code column's start pose), final lateral deviation m:", "",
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
    partial = path + ".partial.png"
    figure.savefig(partial, dpi=90)
    plt.close(figure)
    os.replace(partial, path)
