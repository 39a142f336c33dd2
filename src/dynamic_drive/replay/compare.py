"""How two runs' outputs differ: a replay against another (another version, other parameters) or against what
the nodes recorded (a golden bag). ROS-free.

Outputs are matched by kind and receive time; each figure is the largest difference over the matched messages,
and a message in one run with no counterpart in the other counts as missing. :class:`Tolerances` states what
``replay_bag --compare`` accepts.
"""
from collections import Counter
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from dynamic_drive.geometry import angle_diff
from dynamic_drive.params import param
from dynamic_drive.replay.events import Event

COMPARED = ("euler", "yaw_initial", "state")


@dataclass(frozen=True)
class Tolerances:
    """The largest differences two runs may have and still count as the same (the defaults: the cores are
    deterministic, so a rerun of the same inputs and parameters differs by rounding at most)."""

    euler: float = param(1e-9, "roll, pitch, yaw and yaw_initial, rad", 0.0)
    linear: float = param(1e-9, "commanded linear.x, m/s", 0.0)
    angular: float = param(1e-6, "commanded angular.z, rad/s", 0.0)
    lateral_offset: float = param(1e-6, "control2's lateral offset estimate, m", 0.0)
    distance: float = param(1e-6, "control2's distance along the line, m", 0.0)
    phase_mismatches: int = param(0, "control2 ticks whose phase (or stop reason) differs", 0)
    missing: int = param(0, "messages in one run with no counterpart in the other", 0)


@dataclass
class Differences:
    """What differs between run A and run B."""

    compared: Counter = field(default_factory=Counter)     # kind -> matched messages
    missing: Counter = field(default_factory=Counter)      # kind -> messages without a counterpart
    only_in: Dict[str, str] = field(default_factory=dict)  # kind -> "A" or "B": not compared at all
    max_error: Dict[str, float] = field(default_factory=dict)
    phase_mismatches: int = 0
    first_difference: Optional[float] = None   # s, receive time of the first message beyond the tolerances

    def beyond(self, tolerances: Tolerances) -> List[str]:
        """Each way in which the runs differ beyond ``tolerances`` (empty: the same)."""
        problems = []
        if not self.compared:
            problems.append("nothing to compare: no output kind is in both runs")
        for name, error in sorted(self.max_error.items()):
            limit = getattr(tolerances, name)
            if error > limit:
                problems.append("{}: differs by up to {:.3g} (tolerance {:.3g})".format(name, error, limit))
        if self.phase_mismatches > tolerances.phase_mismatches:
            problems.append("phase: {} ticks differ (tolerance {})".format(self.phase_mismatches,
                                                                        tolerances.phase_mismatches))
        missing = sum(self.missing.values())
        if missing > tolerances.missing:
            problems.append("missing: {} messages without a counterpart ({}; tolerance {})".format(
                missing, ", ".join("{} {}".format(n, k) for k, n in sorted(self.missing.items())),
                tolerances.missing))
        return problems

    def report(self, tolerances: Tolerances) -> str:
        """Readable lines: what was compared, each figure against its tolerance, the verdict."""
        lines = ["compared: " + (", ".join("{} {}".format(n, k) for k, n in sorted(self.compared.items()))
                                 or "nothing")]
        for kind, side in sorted(self.only_in.items()):
            lines.append("not compared: {} (only in {})".format(kind, side))
        for name, error in sorted(self.max_error.items()):
            lines.append("  {:<15} max difference {:.3g} (tolerance {:.3g})".format(name, error,
                                                                                   getattr(tolerances, name)))
        lines.append("  {:<15} {} mismatches (tolerance {})".format("phase", self.phase_mismatches,
                                                                      tolerances.phase_mismatches))
        problems = self.beyond(tolerances)
        if self.first_difference is not None and problems:
            lines.append("first difference at {:.3f} s".format(self.first_difference))
        lines.append("DIFFERENT: " + "; ".join(problems) if problems else "SAME within the tolerances")
        return "\n".join(lines)


def _key(event: Event) -> int:
    return event.time_ns if event.time_ns is not None else int(round(event.time * 1e9))


def compare_outputs(a: Sequence[Event], b: Sequence[Event], tolerances: Optional[Tolerances] = None
                    ) -> Differences:
    """The differences of run B's outputs from run A's (``tolerances`` only decides first_difference)."""
    tolerances = tolerances or Tolerances()
    result = Differences()
    by_kind: Tuple[Dict[str, Dict[int, Event]], Dict[str, Dict[int, Event]]] = ({}, {})
    for side, events in zip(by_kind, (a, b)):
        for event in events:
            if event.kind in COMPARED:
                side.setdefault(event.kind, {})[_key(event)] = event
    for kind in COMPARED:
        in_a, in_b = by_kind[0].get(kind), by_kind[1].get(kind)
        if in_a is None or in_b is None:
            if in_a is not None or in_b is not None:
                result.only_in[kind] = "A" if in_a is not None else "B"
            continue
        result.missing[kind] = len(set(in_a) ^ set(in_b))
        if not result.missing[kind]:
            del result.missing[kind]
        for key in sorted(set(in_a) & set(in_b)):
            result.compared[kind] += 1
            errors = _errors(kind, in_a[key], in_b[key])
            beyond = False
            for name, error in errors.items():
                if name == "phase":
                    result.phase_mismatches += int(error)
                    beyond = beyond or bool(error)
                    continue
                result.max_error[name] = max(result.max_error.get(name, 0.0), error)
                beyond = beyond or error > getattr(tolerances, name)
            if beyond and (result.first_difference is None or in_a[key].time < result.first_difference):
                result.first_difference = in_a[key].time
    return result


def _errors(kind: str, a: Event, b: Event) -> Dict[str, float]:
    if kind == "euler":
        return {"euler": max(abs(angle_diff(x, y)) for x, y in zip(a.values, b.values))}
    if kind == "yaw_initial":
        return {"euler": abs(angle_diff(a.values[0], b.values[0]))}
    return {"linear": abs(a.values[0] - b.values[0]), "angular": abs(a.values[1] - b.values[1]),
            "lateral_offset": abs(a.values[3] - b.values[3]), "distance": abs(a.values[4] - b.values[4]),
            "phase": float(a.text != b.text or a.reason != b.reason)}
