"""A drive's requests and lifecycle: what a goal (DriveStraight.action) or ~enable asks, whether it can be
driven, and the states a drive goes through (IDLE -> DRIVING -> HOLDING for ~stop_hold -> IDLE). ROS-free;
time (s) is passed in."""
import math
from dataclasses import dataclass
from typing import Optional, Tuple

from dynamic_drive.control.config import ControlConfig
from dynamic_drive.control.states import DISTANCE_REACHED, DRIVING, HEADING_REACHED, HOLDING, IDLE
from dynamic_drive.geometry import is_finite

# How a drive's line is given (DriveStraight.action's `line`): along the heading the robot has now, from where
# it is; along a given heading (rad, the IMU's yaw reference), from where it is; the line from a to b (odom
# frame), line mode only; or no line: turn in place to a given heading (any mode: a coverage turn's corner).
HEADING_NOW, HEADING, AB, PIVOT = 0, 1, 2, 3
LINE_KINDS = (HEADING_NOW, HEADING, AB, PIVOT)
MAX_GOAL_SPEED = 5.0   # m/s, the largest |speed| a goal may ask (ControlConfig.speed's bound)


@dataclass(frozen=True)
class DriveRequest:
    """A drive: ``distance`` m along the line (> 0; infinite only for ~enable), at ``speed`` m/s (signed; 0:
    ``~speed``)."""

    distance: float
    speed: float = 0.0
    line: int = HEADING_NOW
    heading: float = 0.0                      # rad, for HEADING
    a: Tuple[float, float] = (0.0, 0.0)       # m, odom frame, for AB
    b: Tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class DriveEnd:
    """How a drive ended: why, how far it got along its line (m) and where it was across it (m, left +)."""

    stop_reason: str
    distance: float
    lateral_offset: float

    @property
    def succeeded(self) -> bool:
        return self.stop_reason in (DISTANCE_REACHED, HEADING_REACHED)


def requested_speed(request: DriveRequest, cfg: ControlConfig) -> float:
    """The speed ``request`` drives at, m/s (signed): its own, else ~speed."""
    return request.speed or cfg.speed


def check_request(request: DriveRequest, cfg: ControlConfig, unlimited: bool = False) -> str:
    """Why ``request`` cannot be driven under ``cfg`` ("" if it can): every bad goal is refused before it moves.
    ``unlimited``: an infinite distance is allowed (~enable with ~distance 0), not for a goal."""
    numbers = [request.speed, request.heading, *request.a, *request.b]
    if not (unlimited and request.distance == math.inf):
        numbers.append(request.distance)
    if not is_finite(*numbers):
        return "a goal value is NaN or infinite"
    if request.line == PIVOT:
        return ""   # neither a distance nor a speed: the turn's rate is ~pivot_rate
    if request.distance <= 0.0:
        return "distance must be > 0 m"
    if abs(request.speed) > MAX_GOAL_SPEED:
        return "|speed| {:g} m/s is above the limit of {:g} m/s".format(abs(request.speed), MAX_GOAL_SPEED)
    if requested_speed(request, cfg) == 0.0:
        return "speed 0 and ~speed 0: nothing would move"
    if request.line not in LINE_KINDS:
        return "line {} is not HEADING_NOW (0), HEADING (1), AB (2) or PIVOT (3)".format(request.line)
    if request.line == AB:
        if cfg.mode != "line":
            return "an AB line needs line mode (mode is {})".format(cfg.mode)
        if request.a == request.b:
            return "an AB line needs a != b"
    return ""


class DriveLifecycle:
    """The running drive, if any: its request, its state, and the end of the last one (until taken). With
    ``autostart`` there are no requests: always DRIVING, along ~speed for ~distance."""

    def __init__(self, autostart: bool) -> None:
        self.autostart = autostart
        self.state = DRIVING if autostart else IDLE
        self.request: Optional[DriveRequest] = None
        self.last_end: Optional[DriveEnd] = None   # the last drive's end, until the node takes it (take_end)
        self._hold_until = 0.0

    def begin(self, request: DriveRequest) -> None:
        """``request`` is driven from now (a running drive is replaced)."""
        self.request = request
        self.state = DRIVING

    def end(self, reason: str, distance: float, lateral: float, now: float, hold: float) -> None:
        """The drive ended at ``now`` (s): zero Twists for ``hold`` s, then IDLE."""
        self.last_end = DriveEnd(reason, distance, lateral)
        self.state = HOLDING
        self._hold_until = now + hold
        self.request = None

    def tick(self, now: float) -> None:
        """Time passes: a hold that is over becomes IDLE."""
        if self.state == HOLDING and now >= self._hold_until:
            self.state = IDLE

    def take_end(self) -> Optional[DriveEnd]:
        """The end of the last drive, once (the node reports it as the goal's result)."""
        end, self.last_end = self.last_end, None
        return end

    def speed(self, cfg: ControlConfig) -> float:
        """The drive's speed, m/s (signed): its request's, else ~speed."""
        return cfg.speed if self.request is None else requested_speed(self.request, cfg)

    def target_distance(self, cfg: ControlConfig) -> float:
        """How far the drive goes along its line, m (0: unlimited, autostart with ~distance 0)."""
        return self.request.distance if self.request is not None else cfg.distance
