"""A plan as control2 drives it (coverage.mission): straight legs, pivots where a leg starts off the heading."""
import math

import pytest

from dynamic_drive import params
from dynamic_drive.coverage.config import CoverageConfig
from dynamic_drive.coverage.field import read_field
from dynamic_drive.coverage.mission import ALIGN, LINE_MOVE, PIVOT_MOVE, legs, moves, time_left
from dynamic_drive.coverage.planner import Plan, Segment, plan_coverage
from dynamic_drive.geometry import angle_diff

FIELD = read_field("POLYGON((1 -2, 7 -2, 7 2, 1 2, 1 -2))")


def test_the_moves_start_from_the_robot_and_chain_the_plans_segments_end_to_end():
    plan = plan_coverage(FIELD, params.replace(CoverageConfig(), tool_width=1.0, headland_passes=1))
    todo = moves(plan, (0.0, 0.0), 0.0)
    lines = [m for m in todo if m.kind == LINE_MOVE]
    assert lines[0].a == (0.0, 0.0) and lines[0].b == plan.segments[0].points[0] and not lines[0].cutting
    assert all(math.dist(a.b, b.a) < 1e-9 for a, b in zip(lines, lines[1:]))
    assert lines[-1].b == plan.segments[-1].points[-1]
    heading = 0.0
    for move in todo:   # every line starts within ALIGN of the robot's heading: a pivot before it otherwise
        if move.kind == PIVOT_MOVE:
            heading = move.heading
        else:
            direction = math.atan2(move.b[1] - move.a[1], move.b[0] - move.a[0])
            assert abs(angle_diff(direction, heading)) <= ALIGN + 1e-9
            heading = direction
    assert {m.cutting for m in lines[1:]} == {True, False}   # swaths and headland cut, turns do not


def test_a_reversed_segment_is_driven_backwards_facing_the_other_way():
    plan = Plan([Segment("swath", ((0.0, 0.0), (5.0, 0.0)), -0.5)], 0.0, 1.0, FIELD, FIELD.difference(FIELD), 0,
                5.0, 0.0, 10.0, 0.0, 0.0, 0.0)
    pivot, line = moves(plan, (0.0, 0.0), 0.0)[-2:]
    assert pivot.kind == PIVOT_MOVE and abs(angle_diff(pivot.heading, math.pi)) < 1e-9
    assert line.speed == -0.5 and line.b == (5.0, 0.0)


def test_a_curve_is_cut_where_it_has_turned_or_run_far_enough():
    arc = [(math.cos(a / 20.0), math.sin(a / 20.0)) for a in range(64)]   # 3.2 rad of a unit circle
    kept = legs(arc)
    assert kept[0] == arc[0] and kept[-1] == arc[-1] and 8 <= len(kept) <= 12


def test_the_time_left_is_each_lines_length_at_its_speed_and_each_pivot_at_its_rate():
    plan = plan_coverage(FIELD, params.replace(CoverageConfig(), tool_width=1.0, headland_passes=1))
    todo = moves(plan, (0.0, 0.0), 0.0)
    expected = sum(m.length / abs(m.speed) for m in todo if m.kind == LINE_MOVE)
    assert time_left(todo, 0.5, 0.0) == pytest.approx(expected, rel=0.5) and time_left(todo, 0.5, 0.0) > expected
