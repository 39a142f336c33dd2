"""``coverage`` node: plans a field's coverage on request, for a person to look at in rviz and for a mission to
drive (the driving is not built yet). All the planning is in :mod:`dynamic_drive.coverage`.

Service ``~plan`` (dynamic_drive/PlanCoverage: a field as GeoJSON or WKT, its frame, parameter overrides; the
plan as nav_msgs/Path and GeoJSON, what it costs, or why there is none). Publishes, latched, the last plan:
``~path`` (nav_msgs/Path, ``~frame``) and ``~markers`` (visualization_msgs/MarkerArray: the field, the ground
too steep to cover, swaths, turns, headland passes, transits, each in its own namespace). Nothing moves.
"""
import json
import threading
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import rospy
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Path
from visualization_msgs.msg import Marker, MarkerArray

from dynamic_drive import params
from dynamic_drive.coverage.config import CoverageConfig
from dynamic_drive.coverage.field import WGS84, FieldError, read_field
from dynamic_drive.coverage.geojson import plan_geojson
from dynamic_drive.coverage.planner import (
    HEADLAND,
    SWATH,
    TRANSIT,
    TURN,
    Plan,
    PlanError,
    covered_polygon,
    plan_coverage,
)
from dynamic_drive.coverage.terrain import HeightGrid, TerrainError
from dynamic_drive.geodesy import GeodesyError, LocalEnu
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
        rospy.loginfo("coverage: fields in %s%s, %s ground; ~plan ready", self.node_config.frame,
                      " or WGS84" if self.datum is not None else "",
                      "level" if not self.node_config.terrain else self.node_config.terrain)

    def _on_plan(self, request: PlanCoverageRequest) -> PlanCoverageResponse:
        frame = self.node_config.frame
        try:
            config = params.assign([self.planner_config], list(request.params))[0]
        except ParameterError as error:
            return self._refused("bad_param", str(error))
        if request.frame not in ("", frame, WGS84):
            return self._refused("bad_param", "frame {!r}: allowed: \"\", {!r} or \"wgs84\"".format(request.frame,
                                                                                                    frame))
        try:
            field = read_field(request.field, self.datum, WGS84 if request.frame == WGS84 else "")
            with self.lock:
                plan = plan_coverage(field, config, self.grid)
        except (FieldError, PlanError) as error:
            return self._refused(error.reason, str(error))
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

    @staticmethod
    def _refused(reason: str, message: str) -> PlanCoverageResponse:
        rospy.logwarn("coverage: no plan: %s", message)
        return PlanCoverageResponse(success=False, reason=reason, message=message)


def main() -> None:
    """Entry point of ``rosrun dynamic_drive coverage``."""
    rospy.init_node("coverage")
    CoverageNode()
    rospy.spin()
