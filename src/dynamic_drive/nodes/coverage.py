"""``coverage`` node: plans a field's coverage on request, and drives it through control2 when asked. All the
planning is in :mod:`dynamic_drive.coverage`.

Service ``~plan`` (dynamic_drive/PlanCoverage: a field as GeoJSON or WKT, its frame, parameter overrides; the
plan as nav_msgs/Path and GeoJSON, what it costs, or why there is none). Action ``~cover``
(dynamic_drive/CoverArea: the same request and a segment to resume from; feedback: the segment, the covered
share, the time left; result: why it stopped, where, what it covered): each move of
:func:`~dynamic_drive.coverage.mission.moves` is a goal of control2's ``drive`` action (AB lines in line mode,
PIVOT turns), so that control2 stays the one node that publishes the drive's Twist; cancel cancels control2's
goal. Subscribes ``odom`` (nav_msgs/Odometry, ``~frame``: the track and the robot's heading) and
``euler_angles`` (the IMU's yaw, control2's heading reference). Publishes, latched, the last plan: ``~path``
(nav_msgs/Path) and ``~markers`` (visualization_msgs/MarkerArray: the field, the ground too steep to cover,
swaths, turns, headland passes, transits, each in its own namespace). Nothing moves but by ``~cover``.
"""
import json
import math
import os
import threading
import time
from dataclasses import dataclass
from typing import Any, List, Optional, Sequence, Tuple, Union

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import NavSatFix
from visualization_msgs.msg import Marker, MarkerArray

from dynamic_drive import params
from dynamic_drive.control.config import PivotConfig
from dynamic_drive.control.drive import AB, PIVOT
from dynamic_drive.coverage.config import CoverageConfig
from dynamic_drive.coverage.field import WGS84, FieldError, read_field
from dynamic_drive.coverage.fix_gate import FIX_LEVELS, FixGate
from dynamic_drive.coverage.geojson import plan_geojson
from dynamic_drive.coverage.measure import measure
from dynamic_drive.coverage.mission import LINE_MOVE, MIN_LINE, Move, moves, time_left
from dynamic_drive.coverage.planner import (
    HEADLAND,
    SWATH,
    TRANSIT,
    TURN,
    Plan,
    PlanError,
    Segment,
    covered_polygon,
    plan_coverage,
)
from dynamic_drive.coverage.plot import coverage_map
from dynamic_drive.coverage.terrain import HeightGrid, TerrainError
from dynamic_drive.files import atomic_write
from dynamic_drive.geodesy import GeodesyError, LocalEnu
from dynamic_drive.geometry import angle_diff, yaw_from_quaternion
from dynamic_drive.msg import (
    CoverAreaAction,
    CoverAreaFeedback,
    CoverAreaGoal,
    CoverAreaResult,
    DriveStraightAction,
    DriveStraightGoal,
    EulerAngles,
)
from dynamic_drive.nodes.common import fail_startup, load_config
from dynamic_drive.params import ParameterError, param
from dynamic_drive.srv import PlanCoverage, PlanCoverageRequest, PlanCoverageResponse


@dataclass(frozen=True)
class CoverageNodeConfig:
    """Where the coverage node's fields are and what ground they lie on."""

    frame: str = param("odom", "the frame of a field's local coordinates and of the plan's path and markers")
    datum: str = param("", "LAT,LON,ALT of the frame's origin (deg, deg, m above the ellipsoid: the GNSS pose "
                           "source's datum), for fields in WGS84; empty: WGS84 fields are refused (no_datum)")
    terrain: str = param("", "height grid file (.npz: xs, ys, heights) of the ground under the fields; empty: "
                             "level ground")
    min_fix: str = param("auto", "~cover: drive only while the last GNSS fix (on fix) is at least this good: "
                                 "none, fix, sbas, gbas (an RTK solution); auto: gbas when control2's "
                                 "~pose_source is gnss, else none", choices=("auto",) + tuple(FIX_LEVELS))
    fix_timeout: float = param(1.0, "~cover with min_fix: a fix older than this (s) is no fix", 0.0, 60.0,
                               min_exclusive=True)
    output_dir: str = param("", "~cover: write each mission's plan.geojson, track.geojson (the driven path and the "
                                "cutting tracks, ~frame) and coverage.png (the map) here when it ends; empty: "
                                "nothing written")
    control2_timeout: float = param(10.0, "~cover: s to wait for control2's drive action at the start, and for "
                                          "odometry and euler_angles", 0.0, 600.0, min_exclusive=True)


CONFIGS = (CoverageNodeConfig, CoverageConfig)   # every ~parameter of the node, in table order
COLOURS = {SWATH: (0.12, 0.47, 0.71), TURN: (1.0, 0.5, 0.05), HEADLAND: (0.17, 0.63, 0.17),
           TRANSIT: (0.5, 0.5, 0.5)}   # rviz colours of the segments' kinds
FIELD_COLOUR, NO_GO_COLOUR = (0.0, 0.0, 0.0), (0.85, 0.3, 0.3)


def parse_datum(text: str) -> Optional[LocalEnu]:
    """``~datum``'s LAT,LON,ALT (None when empty); ValueError naming it."""
    if not text.strip():
        return None
    try:
        latitude, longitude, altitude = (float(v) for v in text.split(","))
        return LocalEnu(latitude, longitude, altitude)
    except (ValueError, GeodesyError) as error:
        raise ValueError("parameter ~datum = {!r}: not LAT,LON,ALT of a position on Earth ({})".format(
            text, error)) from None


def _line_marker(ns: str, index: int, frame: str, points: Sequence[Tuple[float, float]],
                 colour: Tuple[float, float, float], width: float) -> Marker:
    marker = Marker()
    marker.header.frame_id, marker.ns, marker.id = frame, ns, index
    marker.type, marker.action = Marker.LINE_STRIP, Marker.ADD
    marker.pose.orientation.w = 1.0
    marker.scale.x = width
    marker.color.r, marker.color.g, marker.color.b, marker.color.a = colour + (1.0,)
    marker.points = [Point(x, y, 0.0) for x, y in points]
    return marker


def plan_markers(plan: Plan, field, frame: str) -> MarkerArray:
    """The plan for rviz: the field's rings, the no-go ground's outlines, and each segment, by kind."""
    markers: List[Marker] = [Marker(action=Marker.DELETEALL)]
    for index, ring in enumerate([field.exterior] + list(field.interiors)):
        markers.append(_line_marker("field", index, frame, list(ring.coords), FIELD_COLOUR, 0.1))
    no_go = getattr(plan.no_go, "geoms", None) or ([plan.no_go] if not plan.no_go.is_empty else [])
    for index, polygon in enumerate(no_go):
        markers.append(_line_marker("no_go", index, frame, list(polygon.exterior.coords), NO_GO_COLOUR, 0.08))
    for index, segment in enumerate(plan.segments):
        markers.append(_line_marker(segment.kind, index, frame, segment.points, COLOURS[segment.kind], 0.05))
    return MarkerArray(markers)


def plan_path(plan: Plan, frame: str) -> Path:
    path = Path()
    path.header.frame_id, path.header.stamp = frame, rospy.Time.now()
    for segment in plan.segments:
        for x, y in segment.points:
            pose = PoseStamped()
            pose.header = path.header
            pose.pose.position.x, pose.pose.position.y = x, y
            pose.pose.orientation.w = 1.0
            path.poses.append(pose)
    return path


class CoverageNode:
    """rospy wiring around the planner: one plan at a time."""

    def __init__(self) -> None:
        self.node_config = load_config(CoverageNodeConfig)
        self.planner_config = load_config(CoverageConfig)
        try:
            self.datum = parse_datum(self.node_config.datum)
        except ValueError as error:
            fail_startup(str(error))
        try:
            self.grid = HeightGrid.load(self.node_config.terrain) if self.node_config.terrain else HeightGrid.flat()
        except TerrainError as error:
            fail_startup("parameter ~terrain: {}".format(error))
        self.lock = threading.Lock()
        self.path_pub = rospy.Publisher("~path", Path, queue_size=1, latch=True)
        self.markers_pub = rospy.Publisher("~markers", MarkerArray, queue_size=1, latch=True)
        rospy.Service("~plan", PlanCoverage, self._on_plan)
        min_fix = self.node_config.min_fix
        if min_fix == "auto":
            min_fix = "gbas" if rospy.get_param("control2/pose_source", "odom") == "gnss" else "none"
        self.mission = Mission(self.node_config.control2_timeout, FixGate(min_fix, self.node_config.fix_timeout))
        self.cover = actionlib.SimpleActionServer("~cover", CoverAreaAction, self._on_cover, auto_start=False)
        self.cover.start()
        rospy.loginfo("coverage: fields in %s%s, %s ground; ~plan ready", self.node_config.frame,
                      " or WGS84" if self.datum is not None else "",
                      "level" if not self.node_config.terrain else self.node_config.terrain)

    def _plan(self, request: Union[PlanCoverageRequest, CoverAreaGoal]
              ) -> Tuple[Optional[Plan], Any, CoverageConfig, str, str]:
        """(plan, field, planner config, "", "") for a request, or (None, None, config, reason, message)."""
        frame = self.node_config.frame
        try:
            config = params.assign([self.planner_config], list(request.params))[0]
        except ParameterError as error:
            return None, None, self.planner_config, "bad_param", str(error)
        if request.frame not in ("", frame, WGS84):
            return None, None, config, "bad_param", "frame {!r}: allowed: \"\", {!r} or \"wgs84\"".format(
                request.frame, frame)
        try:
            field = read_field(request.field, self.datum, WGS84 if request.frame == WGS84 else "")
            with self.lock:
                plan = plan_coverage(field, config, self.grid)
        except (FieldError, PlanError) as error:
            return None, None, config, error.reason, str(error)
        return plan, field, config, "", ""

    def _on_plan(self, request: PlanCoverageRequest) -> PlanCoverageResponse:
        frame = self.node_config.frame
        plan, field, config, reason, message = self._plan(request)
        if plan is None:
            return self._refused(reason, message)
        covered = covered_polygon(plan.segments, config.tool_width).intersection(plan.coverable)
        response = PlanCoverageResponse(success=True, message="planned")
        response.path = plan_path(plan, frame)
        response.geojson = json.dumps(plan_geojson(plan, field, self.datum if request.frame == WGS84 else None))
        response.swaths = len({s.swath for s in plan.segments if s.kind == SWATH})
        response.turns, response.swath_length, response.other_length = plan.turns, plan.swath_length, plan.other_length
        response.duration, response.planned_share = plan.duration, covered.area / plan.area
        self.path_pub.publish(response.path)
        self.markers_pub.publish(plan_markers(plan, field, frame))
        rospy.loginfo("coverage: planned %d swaths, %d turns, %.0f m of swaths, %.0f s", response.swaths, plan.turns,
                      plan.swath_length, plan.duration)
        return response

    def _on_cover(self, goal: CoverAreaGoal) -> None:
        plan, field, config, _, message = self._plan(goal)
        if plan is None:
            rospy.logwarn("coverage: ~cover refused: %s", message)
            self.cover.set_aborted(CoverAreaResult(stop_reason="no_plan", message=message), message)
            return
        if goal.resume_from > len(plan.segments):
            message = "resume_from {} is beyond the plan's {} segments".format(goal.resume_from, len(plan.segments))
            self.cover.set_aborted(CoverAreaResult(stop_reason="no_plan", message=message), message)
            return
        self.path_pub.publish(plan_path(plan, self.node_config.frame))
        self.markers_pub.publish(plan_markers(plan, field, self.node_config.frame))
        result = self.mission.run(plan, config.tool_width, goal.resume_from, self.cover)
        result.geojson = json.dumps(plan_geojson(plan, field))
        if self.node_config.output_dir:
            self._write_mission(plan, field, config.tool_width, result)
        rospy.loginfo("coverage: mission ended (%s) in segment %d of %d, %.1f %% covered", result.stop_reason,
                      result.stopped_in, result.segments, 100.0 * result.covered_share)
        if result.stop_reason == COVERED:
            self.cover.set_succeeded(result)
        elif result.stop_reason in (CANCELLED, PREEMPTED):
            self.cover.set_preempted(result)
        else:
            self.cover.set_aborted(result, result.message)

    def _write_mission(self, plan: Plan, field: Any, tool_width: float, result: CoverAreaResult) -> None:
        """The mission's plan, driven path and map into ~output_dir, each file whole or not at all; a failure
        to write is logged and does not change the result."""
        out = self.node_config.output_dir
        tracks, path = self.mission.driven_tracks, self.mission.driven_path
        features = [{"type": "Feature", "properties": {"kind": "driven", "frame": "local"},
                     "geometry": {"type": "LineString", "coordinates": [list(p) for p in path]}}]
        features += [{"type": "Feature", "properties": {"kind": "cutting", "frame": "local"},
                      "geometry": {"type": "LineString", "coordinates": [list(p) for p in track]}}
                     for track in tracks if len(track) > 1]
        covered = measure(plan.coverable, tracks, tool_width)
        swept = covered_polygon([Segment(SWATH, tuple(t), 1.0) for t in tracks if len(t) > 1], tool_width)
        try:
            os.makedirs(out, exist_ok=True)
            with atomic_write(os.path.join(out, "plan.geojson")) as handle:
                handle.write(result.geojson)
            with atomic_write(os.path.join(out, "track.geojson")) as handle:
                json.dump({"type": "FeatureCollection", "features": features,
                           "properties": {"stop_reason": result.stop_reason, "stopped_in": result.stopped_in,
                                          "covered_share": result.covered_share}}, handle)
            coverage_map(os.path.join(out, "coverage.png"), field, plan, swept.intersection(plan.coverable),
                         covered.missed, path, "mission: {}, {:.1f} % covered".format(
                             result.stop_reason, 100.0 * result.covered_share))
        except OSError as error:
            rospy.logerr("coverage: ~output_dir %s: mission files not written: %s", out, error)

    @staticmethod
    def _refused(reason: str, message: str) -> PlanCoverageResponse:
        rospy.logwarn("coverage: no plan: %s", message)
        return PlanCoverageResponse(success=False, reason=reason, message=message)


COVERED, CANCELLED, PREEMPTED = "covered", "cancelled", "preempted"
PAUSED = "paused"   # not a stop: the move is taken up again once the fixes are back
PATH_STEP = 0.1     # m between the driven path's points a mission writes
FEEDBACK_PERIOD = 1.0   # s of the node's clock between a mission's feedback messages


class Mission:
    """Drives a plan's moves through control2's ``drive`` action, keeping odometry's track while the tool cuts."""

    def __init__(self, timeout: float, fixes: FixGate) -> None:
        self.timeout, self.fixes = timeout, fixes
        self.lock = threading.Lock()
        self.pose: Optional[Tuple[float, float, float]] = None   # odom x, y (m), yaw (rad)
        self.imu_yaw: Optional[float] = None
        self.tracks: List[List[Tuple[float, float]]] = []
        self.path: List[Tuple[float, float]] = []   # the whole driven path, a point every PATH_STEP m
        self.driven_tracks: List[List[Tuple[float, float]]] = []   # the last mission's, for its files
        self.driven_path: List[Tuple[float, float]] = []
        self.track_segment = -1   # the plan's segment the last track belongs to
        self.kind = ""            # the kind of the segment being driven ("" between moves)
        self.swath_distance = self.swath_time = self.turn_roll = self.turn_pitch = 0.0
        self.cutting = False
        self.driven = 0.0
        self.client = actionlib.SimpleActionClient("drive", DriveStraightAction)
        self.pivot_rate = rospy.get_param("control2/pivot_rate", PivotConfig().pivot_rate)
        rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=10)
        rospy.Subscriber("euler_angles", EulerAngles, self._on_euler, queue_size=10)
        if fixes.required is not None:
            rospy.Subscriber("fix", NavSatFix, self._on_fix, queue_size=10)

    def _on_fix(self, msg: NavSatFix) -> None:
        with self.lock:
            self.fixes.on_fix(msg.status.status, rospy.get_time())

    def _fix_ok(self) -> bool:
        with self.lock:
            return self.fixes.ok(rospy.get_time())

    def _wait_for_fix(self, server: actionlib.SimpleActionServer) -> str:
        """Paused until the fixes allow driving again ("" then), or the mission is cancelled."""
        while not self._fix_ok():
            with self.lock:
                why = self.fixes.describe(rospy.get_time())
            rospy.logwarn_throttle(5.0, "coverage: mission paused: %s", why)
            if rospy.is_shutdown():
                return CANCELLED
            if server.is_preempt_requested():
                return PREEMPTED if server.is_new_goal_available() else CANCELLED
            time.sleep(0.1)
        return ""

    def _on_odom(self, msg: Odometry) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        values = (p.x, p.y, q.x, q.y, q.z, q.w)
        if msg.header.stamp.is_zero() or not all(math.isfinite(v) for v in values) or not any(values[2:]):
            return
        with self.lock:
            if self.pose is not None:
                step = math.hypot(p.x - self.pose[0], p.y - self.pose[1])
                self.driven += step
                self.swath_distance += step if self.kind == SWATH else 0.0
            if not self.path or math.hypot(p.x - self.path[-1][0], p.y - self.path[-1][1]) >= PATH_STEP:
                self.path.append((p.x, p.y))
            self.pose = (p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
            if self.cutting and self.tracks:
                self.tracks[-1].append((p.x, p.y))

    def _on_euler(self, msg: EulerAngles) -> None:
        # The measured yaw, not the published one: euler_angles holds that at yaw_initial while the robot stands
        # still, as it does between two of a mission's goals.
        if math.isfinite(msg.yaw_measured) and not msg.header.stamp.is_zero():
            with self.lock:
                self.imu_yaw = msg.yaw_measured
                if self.kind == TURN and math.isfinite(msg.roll) and math.isfinite(msg.pitch):
                    self.turn_roll = max(self.turn_roll, abs(msg.roll))
                    self.turn_pitch = max(self.turn_pitch, abs(msg.pitch))

    def _wait_for_inputs(self) -> str:
        """Wait (wall s) until odometry and euler_angles arrive on a running clock (a simulator holds its clock
        at 0 until its graph is connected: control2 would refuse a goal then)."""
        deadline = time.monotonic() + self.timeout
        with self.lock:
            self.pose = self.imu_yaw = None
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if self.pose is not None and self.imu_yaw is not None and rospy.get_time() > 0.0:
                    return ""
            time.sleep(0.05)
        return "no_odometry"

    def run(self, plan: Plan, tool_width: float, first: int, server: actionlib.SimpleActionServer) -> CoverAreaResult:
        """Drive ``plan`` from segment ``first``; what it covered, however it ended."""
        started = rospy.get_time()
        with self.lock:
            self.tracks, self.cutting, self.driven, self.track_segment = [], False, 0.0, -1
            self.path, self.kind = [], ""
            self.swath_distance = self.swath_time = self.turn_roll = self.turn_pitch = 0.0
        result = CoverAreaResult(segments=len(plan.segments), stopped_in=first)
        reason = self._wait_for_inputs()
        if not reason and not self.client.wait_for_server(rospy.Duration(self.timeout)):
            reason = "control2_unavailable"
        todo: List[Move] = []
        if not reason:
            with self.lock:
                assert self.pose is not None
                todo = moves(plan, self.pose[:2], self.pose[2], first)
        last_feedback = -math.inf
        for index, move in enumerate(todo):
            if reason:
                break
            result.stopped_in = move.segment
            kind = plan.segments[move.segment].kind
            # a pivot is a turn wherever it is: the robot crosses headings there
            with self.lock:
                self.kind = TURN if move.kind != LINE_MOVE else kind
            began = rospy.get_time()
            reason = self._drive(move, server)
            with self.lock:
                if self.kind == SWATH:
                    self.swath_time += rospy.get_time() - began
                self.kind = ""
            now = rospy.get_time()
            if now - last_feedback >= FEEDBACK_PERIOD or index == len(todo) - 1:
                last_feedback = now
                with self.lock:
                    heading = self.pose[2] if self.pose is not None else 0.0
                    tracks = [list(t) for t in self.tracks]
                server.publish_feedback(CoverAreaFeedback(
                    segment=move.segment, segments=len(plan.segments), kind=plan.segments[move.segment].kind,
                    covered_share=measure(plan.coverable, tracks, tool_width).share,
                    time_left=time_left(todo[index + 1:], self.pivot_rate, heading)))
        with self.lock:
            self.cutting = False
            tracks, driven, self.driven_path = [list(t) for t in self.tracks], self.driven, list(self.path)
        self.driven_tracks = tracks
        covered = measure(plan.coverable, tracks, tool_width)
        result.stop_reason = reason or COVERED
        result.stopped_in = len(plan.segments) if not reason else result.stopped_in
        result.message = "covered" if not reason else "stopped in segment {}: {}".format(result.stopped_in, reason)
        result.covered_share, result.overlap = covered.share, covered.overlap
        result.missed_area = sum(p.area for p in covered.missed)
        result.time, result.distance = rospy.get_time() - started, driven
        with self.lock:
            result.swath_distance, result.swath_time = self.swath_distance, self.swath_time
            result.max_turn_roll, result.max_turn_pitch = self.turn_roll, self.turn_pitch
        return result

    def _drive(self, move: Move, server: actionlib.SimpleActionServer) -> str:
        """One move as control2 goals, to its end, paused (and the move taken up again from where the robot is)
        while the GNSS fixes are not good enough; why the mission stops ("" to go on)."""
        while True:
            reason = self._wait_for_fix(server)
            if reason:
                return reason
            reason = self._drive_once(move, server)
            if reason != PAUSED:
                return reason

    def _drive_once(self, move: Move, server: actionlib.SimpleActionServer) -> str:
        """One move as a control2 goal: "" when done, PAUSED when the fixes degraded, else why to stop."""
        with self.lock:
            assert self.pose is not None and self.imu_yaw is not None
            x, y, odom_yaw = self.pose
            reference = angle_diff(self.imu_yaw, odom_yaw)   # control2's headings are the IMU's
        goal = DriveStraightGoal()
        if move.kind == LINE_MOVE:
            direction = math.atan2(move.b[1] - move.a[1], move.b[0] - move.a[0])
            along = (move.b[0] - x) * math.cos(direction) + (move.b[1] - y) * math.sin(direction)
            if along < MIN_LINE:
                return ""   # already there
            goal.line, goal.distance, goal.speed = AB, along, move.speed
            goal.a.x, goal.a.y = move.a
            goal.b.x, goal.b.y = move.b
            with self.lock:
                self.cutting = move.cutting
                if move.cutting and self.track_segment != move.segment:   # one track per cutting segment: its
                    self.tracks.append([(x, y)])                          # corners are swept round
                    self.track_segment = move.segment
        else:
            goal.line, goal.heading = PIVOT, angle_diff(move.heading + reference, 0.0)
        self.client.send_goal(goal)
        try:
            while not self.client.wait_for_result(rospy.Duration(0.1)):
                if rospy.is_shutdown():
                    self.client.cancel_goal()
                    return CANCELLED
                if server.is_preempt_requested():
                    self.client.cancel_goal()
                    self.client.wait_for_result(rospy.Duration(2.0))
                    return PREEMPTED if server.is_new_goal_available() else CANCELLED
                if not self._fix_ok():
                    self.client.cancel_goal()
                    self.client.wait_for_result(rospy.Duration(2.0))
                    return PAUSED
        finally:
            with self.lock:
                if self.cutting and self.tracks and self.pose is not None:
                    self.tracks[-1].append(self.pose[:2])   # where the move ended, whatever odometry's rate
                self.cutting = False
        state, result = self.client.get_state(), self.client.get_result()
        if state == GoalStatus.SUCCEEDED:
            return ""
        return (result.stop_reason if result is not None and result.stop_reason else
                "control2 goal {}".format(GoalStatus.to_string(state) if hasattr(GoalStatus, "to_string")
                                          else state))


def main() -> None:
    """Entry point of ``rosrun dynamic_drive coverage``."""
    rospy.init_node("coverage")
    CoverageNode()
    rospy.spin()
