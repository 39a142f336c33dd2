"""The line a drive follows and how far along and off it the robot is.

ROS-free. REP-103/105: the line starts at ``origin`` (m) and runs along ``direction`` (rad, counter-clockwise
from x), both in the position's frame (odom, or with GNSS its local ENU; :mod:`.position`). ``heading`` is the
same line's direction in the IMU's yaw reference (``yaw_initial``): the laws steer by it. The lateral offset is
positive to the left of the line, looking along it.

Where the position is fresh, progress is read from it; between fresh positions (and without any) it is
dead-reckoned from the commanded speed and the yaw error, carried on from the last fresh reading.
"""
import math
from typing import Optional, Tuple

from dynamic_drive.control.drive import AB, HEADING_NOW, DriveRequest
from dynamic_drive.control.position import PositionSource
from dynamic_drive.geometry import along_line, lateral_offset

Point = Tuple[float, float]


class LineProgress:
    """The driven line (heading, origin, direction) and the robot's distance along it and offset from it."""

    def __init__(self, pose: PositionSource) -> None:
        self.pose = pose
        self.heading: Optional[float] = None   # rad, IMU yaw reference: yaw_initial
        self.restart()

    def restart(self) -> None:
        """A new line from the next position: forget its start, direction and the dead-reckoned progress (the
        heading is kept)."""
        self.origin: Optional[Point] = None        # m, the position's frame: where the line starts
        self.direction: Optional[float] = None     # rad, the position's frame (None: the heading's)
        self.reckoned_lateral = 0.0                # m, dead-reckoned lateral offset
        self.reckoned_distance = 0.0               # m, dead-reckoned distance
        # (distance along the line, dead-reckoned distance) at the last fresh position, m
        self.fresh_along: Optional[Point] = None

    def begin(self, request: DriveRequest, imu_yaw: float, odom_yaw: Optional[float],
              position: Optional[Point]) -> None:
        """A drive's line, from ``request``: its heading and direction, starting at A or at ``position`` (m; None: at
        the next position). ``imu_yaw`` and ``odom_yaw`` (rad) are the robot's heading now in the IMU's
        and in odom's reference (None: odom shares the IMU's): the line's direction in odom is the odom heading
        now, turned as far as the requested heading is from the IMU's heading now."""
        offset = 0.0 if odom_yaw is None else imu_yaw - odom_yaw
        if request.line == AB:
            direction = math.atan2(request.b[1] - request.a[1], request.b[0] - request.a[0])
            heading = direction + offset
        else:
            heading = imu_yaw if request.line == HEADING_NOW else request.heading
            direction = heading - offset
        self.heading = heading
        self.restart()
        self.direction = direction
        self.origin = request.a if request.line == AB else position

    def dead_reckon(self, linear: float, yaw_error: float, dt: float) -> None:
        """Integrate ``linear`` (m/s, commanded over the last ``dt`` s) at ``yaw_error`` (rad) off the line."""
        if dt > 0.0 and linear != 0.0:
            self.reckoned_lateral += linear * math.sin(yaw_error) * dt
            self.reckoned_distance += linear * math.cos(yaw_error) * dt

    def anchor(self) -> None:
        """Start the line at the current position if it has none yet (and a heading)."""
        if self.origin is None and self.heading is not None:
            self.origin = self.pose.position()

    def line_direction(self) -> Optional[float]:
        """The line's direction in odom (rad), or None without a heading."""
        return self.heading if self.direction is None else self.direction

    def frame(self) -> Optional[Point]:
        """(along, lateral) of the position in the line frame, m, or None without a position or a start."""
        position = self.pose.position()
        direction = self.line_direction()
        if position is None or self.origin is None or direction is None:
            return None
        x, y = position
        start = (self.origin[0], self.origin[1], direction)
        return along_line(x, y, start), lateral_offset(x, y, start)

    def progress(self, position_fresh: bool, measured_lateral: bool) -> Tuple[Optional[Point], float, float]:
        """(the line frame, or None without a fresh position; distance along, m; lateral offset, m): from the
        position where it is fresh (the lateral offset only if ``measured_lateral``), else dead-reckoned."""
        frame = self.frame() if position_fresh else None
        if frame is not None:
            distance = abs(frame[0])
            # dead reckoning goes on from here while the position is stale: the commanded speed runs ahead of the
            # robot's (its acceleration, its wheels' slip), and over a whole drive that would end it early
            self.fresh_along = (distance, self.reckoned_distance)
        elif self.fresh_along is not None:
            along, reckoned = self.fresh_along
            distance = along + abs(self.reckoned_distance - reckoned)
        else:
            distance = abs(self.reckoned_distance)
        lateral = frame[1] if (frame is not None and measured_lateral) else self.reckoned_lateral
        return frame, distance, lateral
