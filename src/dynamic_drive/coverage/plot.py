"""The coverage map: the field, the ground too steep to cover, the plan (swaths, turns, headland passes), what
was covered and what was missed, and the driven path where there is one."""
from typing import Optional, Sequence, Tuple

from shapely.geometry import Polygon

from dynamic_drive.coverage.planner import HEADLAND, SWATH, TRANSIT, TURN, Plan
from dynamic_drive.files import atomic_path

Point2 = Tuple[float, float]
COLOURS = {SWATH: "tab:blue", TURN: "tab:orange", HEADLAND: "tab:green", TRANSIT: "tab:gray"}


def _fill(ax, shape, **style) -> None:
    for polygon in (getattr(shape, "geoms", None) or [shape]):
        if polygon.is_empty or polygon.geom_type != "Polygon":
            continue
        x, y = polygon.exterior.xy
        ax.fill(x, y, **style)
        for ring in polygon.interiors:
            x, y = ring.xy
            ax.fill(x, y, color="white")


def coverage_map(path: str, field: Polygon, plan: Plan, covered: Optional[Polygon] = None,
                 missed: Sequence[Polygon] = (), driven: Sequence[Point2] = (), title: str = "") -> None:
    """A PNG of the coverage, written whole or not at all."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 8))
    _fill(ax, field, color="#eeeeee")
    if covered is not None:
        _fill(ax, covered, color="#b7e4b0", alpha=0.8)
    if not plan.no_go.is_empty:
        _fill(ax, plan.no_go, color="#d9a3a3", alpha=0.9)
    for polygon in missed:
        _fill(ax, polygon, color="red", alpha=0.9)
    x, y = field.exterior.xy
    ax.plot(x, y, color="black", lw=1.2)
    for ring in field.interiors:
        x, y = ring.xy
        ax.plot(x, y, color="black", lw=1.2)
    seen = set()
    for segment in plan.segments:
        xs, ys = zip(*segment.points)
        label = segment.kind if segment.kind not in seen else None
        seen.add(segment.kind)
        ax.plot(xs, ys, color=COLOURS[segment.kind], lw=0.8, ls="--" if segment.speed < 0 else "-", label=label)
    if driven:
        xs, ys = zip(*driven)
        ax.plot(xs, ys, color="purple", lw=0.7, label="driven")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or "coverage plan: {} turns, {:.0f} m of swaths".format(plan.turns, plan.swath_length))
    with atomic_path(path) as temporary:
        fig.savefig(temporary, format="png", dpi=110)
    plt.close(fig)
