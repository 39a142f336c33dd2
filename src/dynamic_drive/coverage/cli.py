"""``rosrun dynamic_drive plan_coverage FIELD --out DIR``: plan a field's coverage without ROS and write
``plan.geojson`` (the field and every segment), ``plan.json`` (what the plan costs) and ``plan.png`` (the map).
Exit status 2, naming the problem, for a field, terrain or parameter that cannot be planned."""
import argparse
import json
import os
import sys
import time
from typing import List, Optional

from dynamic_drive import params
from dynamic_drive.coverage.config import CoverageConfig
from dynamic_drive.coverage.field import WGS84, FieldError, read_field
from dynamic_drive.coverage.geojson import plan_geojson
from dynamic_drive.coverage.planner import PlanError, covered_polygon, plan_coverage
from dynamic_drive.coverage.plot import coverage_map
from dynamic_drive.coverage.terrain import HeightGrid, TerrainError
from dynamic_drive.files import atomic_write
from dynamic_drive.geodesy import GeodesyError, LocalEnu
from dynamic_drive.simulation.terrain import WorldFileError, load_world


def world_grid(name: str) -> HeightGrid:
    """A simulator world's heightmap (its mesh's highest surface, holes filled with the lowest height)."""
    terrain = load_world(name)
    heights = terrain.heights.copy()
    finite = heights[heights == heights]
    heights[heights != heights] = finite.min() if finite.size else 0.0
    return HeightGrid(terrain.xs, terrain.ys, heights)


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description="Plan the coverage of a field (docs/coverage.md).")
    parser.add_argument("field", help="GeoJSON or WKT file of the field's boundary and holes")
    parser.add_argument("--out", required=True, help="directory for plan.geojson, plan.json and plan.png")
    parser.add_argument("--datum", help="LAT,LON,ALT of the local frame's origin (needed for WGS84 coordinates)")
    parser.add_argument("--wgs84", action="store_true", help="a WKT field is in WGS84 (x longitude, y latitude)")
    ground = parser.add_mutually_exclusive_group()
    ground.add_argument("--terrain", help="height grid file (.npz: xs, ys, heights)")
    ground.add_argument("--world", help="a simulator world's ground (agriculture, inspection, ...)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="a planner parameter (docs/coverage.md), repeatable")
    args = parser.parse_args(argv)
    try:
        config = params.assign([CoverageConfig()], args.param)[0]
        datum = None
        if args.datum:
            parts = [float(v) for v in args.datum.split(",")]
            if len(parts) != 3:
                raise ValueError("--datum: LAT,LON,ALT, three numbers")
            datum = LocalEnu(*parts)
        with open(args.field) as handle:
            field = read_field(handle.read(), datum, WGS84 if args.wgs84 else "")
        grid = (HeightGrid.load(args.terrain) if args.terrain else world_grid(args.world) if args.world
                else HeightGrid.flat())
        started = time.perf_counter()
        plan = plan_coverage(field, config, grid)
        planning = time.perf_counter() - started
    except (OSError, ValueError, FieldError, PlanError, TerrainError, GeodesyError, WorldFileError,
            params.ParameterError) as error:
        print("plan_coverage: {}".format(error), file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    with atomic_write(os.path.join(args.out, "plan.geojson")) as handle:
        json.dump(plan_geojson(plan, field, datum), handle, indent=1)
    covered = covered_polygon(plan.segments, config.tool_width).intersection(plan.coverable)
    summary = {"turns": plan.turns, "swaths": len({s.swath for s in plan.segments if s.kind == "swath"}),
               "heading_rad": plan.heading, "spacing_m": plan.spacing, "swath_length_m": plan.swath_length,
               "other_length_m": plan.other_length, "duration_s": plan.duration, "max_roll_rad": plan.max_roll,
               "max_pitch_rad": plan.max_pitch, "cost": plan.cost, "field_area_m2": field.area,
               "coverable_area_m2": plan.area, "planned_share": covered.area / plan.area, "planning_s": planning,
               "config": params.flat_values(config)}
    with atomic_write(os.path.join(args.out, "plan.json")) as handle:
        json.dump(summary, handle, indent=1, sort_keys=True)
    coverage_map(os.path.join(args.out, "plan.png"), field, plan, covered)
    print(json.dumps({k: v for k, v in summary.items() if k != "config"}, indent=1, sort_keys=True))
    return 0
