"""The coverage planner (coverage.planner): swaths that cover the field to its edges and round its holes,
spaced for the slope, in the asked direction, joined by turns that fit inside it."""
import math

import numpy as np
import pytest
from shapely.geometry import LineString

from dynamic_drive import params
from dynamic_drive.coverage.config import CoverageConfig
from dynamic_drive.coverage.field import read_field
from dynamic_drive.coverage.measure import measure
from dynamic_drive.coverage.planner import HEADLAND, SWATH, TURN, PlanError, plan_coverage
from dynamic_drive.coverage.terrain import HeightGrid

STRIP = read_field("POLYGON((0 0, 60 0, 60 10, 0 10, 0 0))")
FIELD = read_field("POLYGON((0 0, 40 0, 40 30, 0 30, 0 0), (15 10, 25 10, 25 18, 15 18, 15 10))")


def config(**values):
    return params.replace(CoverageConfig(), **values)


def plane(grade_x=0.0, grade_y=0.0):
    """Ground rising ``grade_x`` m per m east and ``grade_y`` north, over -100..100 m."""
    xs = ys = np.linspace(-100.0, 100.0, 81)
    return HeightGrid(xs, ys, grade_x * xs[:, None] + grade_y * ys[None, :])


def cutting(plan):
    return [s.points for s in plan.segments if s.kind in (SWATH, HEADLAND)]


def swath_axes(plan):
    """The swaths' directions as (|cos|, |sin|) of their headings, rounded: the axis they run along."""
    axes = set()
    for s in plan.segments:
        if s.kind == SWATH:
            h = math.atan2(s.points[-1][1] - s.points[0][1], s.points[-1][0] - s.points[0][0])
            axes.add((round(abs(math.cos(h)), 6), round(abs(math.sin(h)), 6)))
    return axes


@pytest.mark.parametrize("field", [STRIP, FIELD], ids=["strip", "field with a hole"])
def test_the_plan_covers_the_field_to_its_edges_with_the_overlap_it_asks(field):
    cfg = CoverageConfig()
    plan = plan_coverage(field, cfg)
    covered = measure(field, cutting(plan), cfg.tool_width)
    assert covered.share >= 0.995
    assert covered.overlap <= cfg.overlap + 0.05
    room = field.buffer(1e-6)
    assert all(room.contains(LineString(s.points)) for s in plan.segments if len(s.points) > 1)


def test_one_chain_turns_once_between_each_two_swaths_and_alternates_its_direction():
    plan = plan_coverage(STRIP, CoverageConfig())
    swaths = [s for s in plan.segments if s.kind == SWATH]
    assert plan.turns == len(swaths) - 1
    directions = [math.copysign(1.0, s.points[-1][0] - s.points[0][0]) for s in swaths]
    assert all(a == -b for a, b in zip(directions, directions[1:]))
    assert {s.turn for s in plan.segments if s.kind == TURN} == {"u_turn"}


def test_on_a_slope_contour_swaths_run_across_the_fall_line_spaced_for_the_slope():
    grade = math.tan(0.3)   # rising north: the contour runs east-west
    field = read_field("POLYGON((0 0, 30 0, 30 30, 0 30, 0 0))")
    cfg = config(headland_width=3.0)
    plan = plan_coverage(field, cfg, plane(grade_y=grade))
    assert swath_axes(plan) == {(1.0, 0.0)}   # east-west
    ys = sorted({round(s.points[0][1], 6) for s in plan.segments if s.kind == SWATH})
    gaps = np.diff(ys)[:-1]   # the last one is pulled in to reach the headland
    assert gaps == pytest.approx(cfg.tool_width * (1 - cfg.overlap) * math.cos(0.3), rel=1e-3)
    assert plan.max_roll == pytest.approx(0.3, abs=0.01)   # across the slope; its turns pitch up to 0.3
    falling = plan_coverage(field, config(headland_width=3.0, direction="fall_line"), plane(grade_y=grade))
    assert swath_axes(falling) == {(0.0, 1.0)}   # up and down


def test_optimal_costs_no_more_than_contour_or_fall_line():
    ground = plane(grade_x=0.2, grade_y=0.1)
    costs = {d: plan_coverage(FIELD, config(direction=d), ground).cost for d in ("contour", "fall_line", "optimal")}
    assert costs["optimal"] <= min(costs["contour"], costs["fall_line"]) + 1e-9


def test_ground_steeper_than_the_robot_can_hold_becomes_a_hole():
    xs = ys = np.linspace(-10.0, 50.0, 121)
    heights = np.where((xs[:, None] > 20.0) & (xs[:, None] < 25.0), 2.0 * (xs[:, None] - 20.0), 0.0) + 0 * ys
    heights = np.where(xs[:, None] >= 25.0, 10.0, heights) + 0 * ys[None, :]
    plan = plan_coverage(read_field("POLYGON((0 0, 40 0, 40 20, 0 20, 0 0))"), CoverageConfig(),
                         HeightGrid(xs, ys, heights))
    assert not plan.no_go.is_empty and plan.no_go.bounds[0] == pytest.approx(20.0, abs=2.0)
    assert plan.max_roll <= CoverageConfig().max_roll and plan.max_pitch <= CoverageConfig().max_pitch


def test_on_ground_too_steep_to_turn_on_the_swaths_are_driven_in_shuttles():
    plan = plan_coverage(read_field("POLYGON((0 0, 30 0, 30 12, 0 12, 0 0))"), config(headland_width=3.0),
                         plane(grade_y=math.tan(0.45)))
    kinds = {s.turn for s in plan.segments if s.kind == TURN}
    assert kinds == {"shuttle"}
    speeds = [s.speed for s in plan.segments if s.kind == SWATH]
    assert speeds[0] > 0 and all(a == -b for a, b in zip(speeds, speeds[1:]))   # forward, reverse, ...


def test_snake_skips_swaths_and_comes_back_for_them():
    plan = plan_coverage(STRIP, config(pattern="snake", skip=1))
    ys = [s.points[0][1] for s in plan.segments if s.kind == SWATH]
    assert len(set(ys)) == len(ys) and ys != sorted(ys) and ys != sorted(ys, reverse=True)


@pytest.mark.parametrize("values, reason", [
    (dict(headland_width=6.0), "headland_too_wide"),
    (dict(headland_width=0.0, turn="u_turn"), "turn_does_not_fit"),
])
def test_a_field_that_cannot_be_planned_says_why(values, reason):
    with pytest.raises(PlanError) as error:
        plan_coverage(STRIP, config(**values))
    assert error.value.reason == reason
