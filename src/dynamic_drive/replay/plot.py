"""replay.png: what a replay's nodes did over time (matplotlib, no display needed). ROS-free."""
from typing import List, Sequence, Tuple

from dynamic_drive.control.states import PHASES
from dynamic_drive.replay.offline import Series

MAX_POINTS = 4000   # per line: a long bag's curve is thinned to this many points (extremes kept by the stride)


def _thin(times: Sequence[float], values: Sequence, limit: int = MAX_POINTS) -> Tuple[List[float], List]:
    step = max(1, len(times) // limit)
    return list(times[::step]), list(values[::step])


def render(series: Series, path: str, title: str) -> None:
    """Four panels over time: yaw and yaw_initial, commanded angular.z, control2's phase, lateral estimate."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True,
                                gridspec_kw={"height_ratios": [3, 2, 1.3, 2]})
    yaw_axis, angular_axis, phase_axis, lateral_axis = axes
    t, yaw = _thin(series.euler_time, series.yaw)
    yaw_axis.plot(t, yaw, lw=1.0, label="yaw (euler_angles)")
    t, initial = _thin(series.euler_time, series.yaw_initial)
    yaw_axis.plot(t, initial, lw=1.0, ls="--", label="yaw_initial")
    yaw_axis.set_ylabel("rad")
    yaw_axis.legend(loc="best", fontsize=8)
    t, angular = _thin(series.tick_time, series.angular)
    angular_axis.plot(t, angular, lw=1.0, color="tab:red")
    angular_axis.set_ylabel("angular.z\nrad/s")
    present = [p for p in PHASES if p in set(series.phase)] + sorted(set(series.phase) - set(PHASES))
    level = {p: i for i, p in enumerate(present)}
    t, phases = _thin(series.tick_time, series.phase)
    phase_axis.step(t, [level[p] for p in phases], where="post", lw=1.0, color="tab:purple")
    phase_axis.set_yticks(range(len(present)))
    phase_axis.set_yticklabels(present, fontsize=7)
    phase_axis.set_ylabel("phase")
    t, lateral = _thin(series.tick_time, series.lateral)
    lateral_axis.plot(t, lateral, lw=1.0, color="tab:green")
    lateral_axis.set_ylabel("lateral offset\nm (left +)")
    lateral_axis.set_xlabel("s since the first input")
    for axis in axes:
        axis.grid(alpha=0.3)
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=90)
    plt.close(figure)
