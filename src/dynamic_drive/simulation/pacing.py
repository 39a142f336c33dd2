"""The simulator's pace: real time or flat out, when it starts and stops, and how far ahead of the nodes in
the loop a flat-out simulator may run. ROS-free.

Stepping as fast as it can, the simulator would outrun the Python nodes it feeds: their outputs arrive late
in sim time, and a controller that sees its input as stale stops the robot (at 20x real time, a 0.2 s sensor
timeout is 10 ms of wall time: one scheduling delay). So the simulator follows its
inputs: for each one it knows the sim time its newest message reflects (the arrival time for ``cmd_vel``,
which has no stamp; the header stamp for stamped topics such as ``euler_angles``, which carries the stamp of
the IMU message it was computed from), and it waits while any of them is more than ``max_lag`` behind.

Before sim time starts, the simulator waits (holding t = 0, see the node) until every followed topic has been
heard and its own topics have their subscribers, so that nothing runs before the graph is connected.

An input that stays silent for the whole wait is given up (a node that died or was never there must not slow
the run down) until its next message.

A run ends at ``~duration``, ``~end_settle`` after the robot is ``~end_distance`` along its start line, or
``~end_settle`` after the driving node first stops for one of ``~end_on_stop``'s reasons: :class:`RunEnd`.

Lockstep (``~lockstep``) replaces that following by a handshake: :mod:`dynamic_drive.lockstep`.
"""
from dataclasses import dataclass
from typing import Dict, FrozenSet, List, NamedTuple, Optional, Sequence, Tuple

from dynamic_drive.geometry import along_line
from dynamic_drive.params import param
from dynamic_drive.simulation.trajectory_file import DRIVE_ENDED, DURATION, END_DISTANCE


@dataclass(frozen=True)
class PacingConfig:
    """Parameters of the pybullet_sim node's stepping loop (sim seconds unless it says wall)."""

    real_time_factor: float = param(1.0, "pace: 1 = real time, 0 = as fast as possible", 0.0, 1000.0)
    clock_rate: float = param(100.0, "/clock messages per sim second, Hz", 1.0, 2000.0)
    duration: float = param(0.0, "stop the simulation after this many sim seconds; 0 = never", 0.0)
    end_distance: float = param(0.0, "stop the simulation once the robot is this far along its start line (m), "
                                     "after ~end_settle more seconds; 0 = never", 0.0)
    end_settle: float = param(2.0, "sim s to keep running after ~end_distance is reached or the drive ends "
                                   "(~end_on_stop)", 0.0, 60.0)
    end_on_stop: str = param("", "comma-separated stop reasons (e.g. distance_reached): stop the simulation "
                                 "~end_settle s after the driving node's drive_state (dynamic_drive/ControllerState) "
                                 "first reports one; empty = never")
    sync_topics: str = param("", "comma-separated header-stamped topics the simulator follows (e.g. "
                                 "euler_angles): it waits while the newest one's stamp is more than ~max_lag behind")
    max_lag: float = param(0.1, "wait (on the wall clock) while the newest cmd_vel, or a ~sync_topics stamp, is "
                                "older than this many sim seconds, so the nodes in the loop are not outrun; "
                                "0 = never wait", 0.0, 10.0)
    max_wait: float = param(0.5, "longest wall-clock wait per step; an input silent that long is not waited for "
                                 "again until its next message, s", 0.0, 10.0)
    wait_for_subscribers: str = param("", "comma-separated topic:count of this node's topics (e.g. imu/data:2): "
                                          "sim time stays at 0 until each has that many subscribers (and every "
                                          "~sync_topics is heard)")
    start_timeout: float = param(10.0, "longest wall-clock hold at t = 0 for ~wait_for_subscribers and "
                                       "~sync_topics, s; 0 = start at once", 0.0, 600.0)
    lockstep_rate: float = param(50.0, "with ~lockstep: the driving node's tick rate, Hz", 0.0, 1000.0,
                                 min_exclusive=True)


class DriveStates(NamedTuple):
    """What the driving node's ``drive_state`` says, as data (control.states owns the words): its stopped
    phase and every stop reason it gives."""

    stopped: str
    stop_reasons: Sequence[str]


def end_on_stop_reasons(text: str, known: Sequence[str]) -> FrozenSet[str]:
    """``~end_on_stop`` as a set of stop reasons, each one of ``known``; ValueError naming the parameter for any
    other word."""
    reasons = frozenset(word.strip() for word in text.split(",") if word.strip())
    unknown = sorted(reasons.difference(known))
    if unknown:
        raise ValueError("parameter ~end_on_stop = {!r}: {} is not a stop reason; allowed: comma-separated, each one "
                         "of {}".format(text, ", ".join(unknown), ", ".join(known)))
    return reasons


class InputPacer:
    """The newest sim time (s) each followed input reflects, and which inputs are lagging behind."""

    def __init__(self, max_lag: float) -> None:
        """``max_lag``: sim seconds an input may be behind before the simulator waits; <= 0 never waits."""
        self.max_lag = max_lag
        self._latest: Dict[str, Optional[float]] = {}
        self.given_up: Dict[str, int] = {}   # times each input was given up, for the log

    def heard(self, name: str, sim_time: float) -> None:
        """A message of ``name`` that reflects ``sim_time`` (s). Out-of-order stamps never move it back."""
        latest = self._latest.get(name)
        self._latest[name] = sim_time if latest is None else max(latest, sim_time)

    def latest(self, name: str) -> Optional[float]:
        """The newest sim time ``name`` reflects (None: not heard, or given up)."""
        return self._latest.get(name)

    def unheard(self, names: List[str]) -> List[str]:
        """Those of ``names`` never heard."""
        return [name for name in names if name not in self._latest]

    def lagging(self, now: float) -> List[str]:
        """The inputs more than ``max_lag`` behind sim time ``now`` (s); none when pacing is off."""
        if self.max_lag <= 0.0:
            return []
        return [name for name, latest in self._latest.items()
                if latest is not None and now - latest > self.max_lag]

    def give_up(self, names: List[str]) -> None:
        """Stop waiting for ``names`` until each is heard again."""
        for name in names:
            self._latest[name] = None
            self.given_up[name] = self.given_up.get(name, 0) + 1


class RunEnd:
    """When a run ends (sim seconds): at ``~duration``, or earlier: ``~end_settle`` after the robot is first
    ``~end_distance`` along its start line, or ``~end_settle`` after the driving node's first stop for one of
    ``~end_on_stop``'s reasons, counted from that stop's stamp (the end does not depend on when its message
    arrives)."""

    def __init__(self, pacing: PacingConfig, start: Tuple[float, float, float], states: DriveStates) -> None:
        """``start``: the start line (x, y in the world frame, m; yaw, rad), as ``geometry.along_line`` takes it;
        ``states``: the driving node's words. ValueError naming ``~end_on_stop`` for a word that is not one of its
        stop reasons."""
        self.pacing = pacing
        self.start = start
        self.stopped = states.stopped
        self.stop_reasons = end_on_stop_reasons(pacing.end_on_stop, states.stop_reasons)
        self.end_at: Optional[float] = None   # sim s; set once, by whichever end comes first
        self.ending: Optional[str] = None   # which end that was: trajectory_file's DURATION, END_DISTANCE, DRIVE_ENDED
        self.drive_ended: Optional[Tuple[float, str]] = None   # the first such stop: (its stamp, sim s; reason)

    def drive_state(self, stamp: float, phase: str, stop_reason: str) -> None:
        """The driving node's state at ``stamp`` (sim s). Only its first stop for one of the reasons counts: the
        driving node does not drive again on its own after such a stop."""
        if self.drive_ended is None and phase == self.stopped and stop_reason in self.stop_reasons:
            self.drive_ended = (stamp, stop_reason)

    def update(self, now: float, position: Optional[Tuple[float, float]] = None) -> Optional[str]:
        """At sim time ``now``, with the robot's (x, y) in the world frame (m) when the caller has it: a line for
        the log when this step settles the end, else None."""
        duration = self.pacing.duration
        if duration and now >= duration and (self.end_at is None or self.end_at > now):
            self.end_at, self.ending = now, DURATION
            return "duration {:.1f} s reached".format(duration)
        if self.end_at is not None:
            return None
        if position is not None and self.pacing.end_distance:
            along = abs(along_line(position[0], position[1], self.start))
            if along >= self.pacing.end_distance:
                self.end_at, self.ending = now + self.pacing.end_settle, END_DISTANCE
                return "{:.1f} m along the start line at t = {:.1f} s".format(along, now)
        ended = self.drive_ended   # read once: the subscriber's thread sets it
        if ended is not None:
            self.end_at, self.ending = max(ended[0] + self.pacing.end_settle, now), DRIVE_ENDED
            return "the drive ended ({}) at t = {:.2f} s; stopping at t = {:.2f} s".format(ended[1], ended[0],
                                                                                        self.end_at)
        return None

    def over(self, now: float) -> bool:
        """Whether the run is over at sim time ``now`` (after :meth:`update` at ``now``)."""
        return self.end_at is not None and now >= self.end_at
