"""The results of a campaign: one :class:`RunSummary` per run, summarised from its ground truth, and their
``summary.json`` / ``summary.csv``. ROS-free.

World frame (x, y) in m, yaw in rad. The intended line passes through the start position along the start yaw
(``yaw_initial``); the lateral deviation is positive to the left of it, looking along the start yaw.
"""
import csv
import json
import math
import os
import typing
from dataclasses import asdict, dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, TypeVar

from dynamic_drive.campaign.thesis import expected_by_dead_reckoning, expected_by_line_equation
from dynamic_drive.files import atomic_write
from dynamic_drive.geometry import Line, along_line, lateral_offset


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
    # a run of a thesis cell: x, y where it is as far along the thesis's start line as the thesis's final
    thesis_reading: List[float] = field(default_factory=list)
    pose_source: str = ""     # where control2's position came from (campaign.grid.POSE_SOURCES); "" for Teleop
    # control2's side-slip estimate against the ground truth's sideways speed, in 1 s means (slip_error)
    slip_valid_share: float = float("nan")   # of the run's estimates, the valid ones
    slip_rms_error: float = float("nan")     # m/s
    slip_max: float = float("nan")           # m/s, the largest |mean sideways speed| the estimate gave
    true_slip_max: float = float("nan")      # m/s, the largest |mean sideways speed| of the ground truth
    speed_policy: str = ""    # control2's ~speed_policy (control.speed_policy); "" for Teleop
    finish_s: float = float("nan")   # sim s from the robot's first move until it is the run's distance along


def summarise(run: RunSummary, samples: Sequence[Tuple[float, float, float, float]],
              start: Line) -> RunSummary:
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
            "sweep", "sweep_value", "thesis_reading", "pose_source", "speed_policy", "finish_s", "slip_valid_share",
            "slip_rms_error", "slip_max", "true_slip_max")


SLIP_WINDOW = 1.0   # s: the slip estimate is judged in means over windows this long


def window_means(series: Sequence[Tuple[float, float]], window: float = SLIP_WINDOW) -> Dict[int, float]:
    """{k: the mean of a series' (t s, value) values with k * window <= t < (k + 1) * window}."""
    bins: Dict[int, List[float]] = {}
    for t, v in series:
        bins.setdefault(int(math.floor(t / window)), []).append(v)
    return {key: sum(values) / len(values) for key, values in bins.items()}


def slip_error(estimates: Sequence[Tuple[float, float, bool]], truth: Sequence[Tuple[float, float]],
               window: float = SLIP_WINDOW) -> Tuple[float, float, float]:
    """(share of valid estimates, RMS error m/s, largest |estimate| m/s) of side-slip estimates (t s, lateral
    m/s, valid) against the true sideways speed (t s, m/s), both averaged over consecutive windows of
    ``window`` s; a window counts where it has valid estimates and truth. NaN where none does."""
    if not estimates:
        return float("nan"), float("nan"), float("nan")
    valid = [(t, v) for t, v, ok in estimates if ok]
    estimated, true = window_means(valid, window), window_means(truth, window)
    pairs = [(mean, true[key]) for key, mean in estimated.items() if key in true]
    share = len(valid) / len(estimates)
    if not pairs:
        return share, float("nan"), float("nan")
    rms = math.sqrt(sum((e - g) ** 2 for e, g in pairs) / len(pairs))
    return share, rms, max(abs(e) for e, _ in pairs)


def largest_window_mean(series: Sequence[Tuple[float, float]], window: float = SLIP_WINDOW) -> float:
    """The largest |mean| of a series (t s, value) over consecutive windows of ``window`` s, as slip_error takes
    them; NaN for an empty series."""
    return max((abs(mean) for mean in window_means(series, window).values()), default=float("nan"))


MOVED = 1e-2   # m off the start pose: the robot has started (the settled start stands still well inside this)


Sample = TypeVar("Sample", bound=Tuple[Any, ...])   # a timed sample: its time (s) first


def drive_span(samples: Sequence[Tuple[float, float, float, float]], start: Line, distance: float
               ) -> Tuple[Optional[float], Optional[float]]:
    """(sim s of the first ground-truth sample (t, x, y, yaw) that has moved off the start, of the first at least
    ``distance`` m along the start line: the run's finish), each None if there is none."""
    first_move = next((t for t, x, y, _ in samples if math.hypot(x - start[0], y - start[1]) > MOVED), None)
    arrival = next((t for t, x, y, _ in samples if abs(along_line(x, y, start)) >= distance), None)
    return first_move, arrival


def time_to_distance(samples: Sequence[Tuple[float, float, float, float]], start: Line, distance: float) -> float:
    """Sim s from the first ground-truth sample that has moved off the start until the run's finish
    (:func:`drive_span`); NaN if it never gets there."""
    first_move, arrival = drive_span(samples, start, distance)
    if first_move is None or arrival is None:
        return float("nan")
    return arrival - first_move


def during(series: Sequence[Sample], span: Tuple[Optional[float], Optional[float]]) -> List[Sample]:
    """The samples (t s first) of ``series`` within ``span`` (:func:`drive_span`; None: open at that end)."""
    begin, end = span
    return [sample for sample in series
            if (begin is None or sample[0] >= begin) and (end is None or sample[0] <= end)]


def finite_mean(values: Sequence[float]) -> Optional[float]:
    """The mean of the values that are not NaN (a failed run's figures), None if there are none."""
    kept = [v for v in values if not math.isnan(v)]
    return sum(kept) / len(kept) if kept else None


def write_summary(runs: Sequence[RunSummary], out_dir: str) -> None:
    """summary.json (every key, with trajectories) and summary.csv (scalars, no trajectories)."""
    os.makedirs(out_dir, exist_ok=True)
    with atomic_write(os.path.join(out_dir, "summary.json")) as handle:
        json.dump([asdict(r) for r in runs], handle, indent=1)
    with atomic_write(os.path.join(out_dir, "summary.csv")) as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_KEYS)
        for r in runs:
            row = asdict(r)
            writer.writerow([json.dumps(row[k]) if isinstance(row[k], (list, dict)) else row[k] for k in CSV_KEYS])


def load_summary(out_dir: str) -> List[RunSummary]:
    """The runs of a campaign (as written by :func:`write_summary`): from ``summary.json``, or where only
    ``summary.csv`` is kept (docs/results/campaign: without the trajectories), from that."""
    path = os.path.join(out_dir, "summary.json")
    if os.path.exists(path):
        with open(path) as handle:
            return [RunSummary(**entry) for entry in json.load(handle)]
    kinds = typing.get_type_hints(RunSummary)
    runs = []
    with open(os.path.join(out_dir, "summary.csv"), newline="") as handle:
        for row in csv.DictReader(handle):
            values: Dict[str, Any] = {}
            for key, text in row.items():
                kind = kinds[key]
                values[key] = (json.loads(text) if kind not in (str, int, float)
                               else text if kind is str else kind(text))
            runs.append(RunSummary(**values))
    return runs


