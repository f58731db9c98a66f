"""The one corner graph (fm_planner_core.corner_graph): same optimum as the old search."""

import functools
import gzip
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest

from fm_planner_core.corner_graph import (EPSILON, CornerGraph, inflated_vertices,
                                          zone_corners)
from fm_planner_core.geometry import Box, path_length
from fm_planner_core.planners.planar import PlanarWorld
from fm_planner_core.planners.visibility import VisibilityPlanner
from fm_planner_core.planning import Deadline, PlanningError, PlanningProblem

BASELINE = Path(__file__).parent / 'data' / 'visibility_baseline.json.gz'


@functools.lru_cache(maxsize=1)
def _recorder():
    """The script that made the fixture (it also reads the recorded problems back)."""
    spec = importlib.util.spec_from_file_location('make_visibility_baseline',
                                                  BASELINE.with_name('make_visibility_baseline.py'))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def problem_from_row(d: dict) -> PlanningProblem:
    return _recorder().problem_from_dict(d)


def _baseline():
    with gzip.open(BASELINE, 'rt', encoding='utf-8') as f:
        return json.load(f)['scenarios']


def test_visibility_planner_on_the_corner_graph_matches_the_recorded_optimum():
    """500 seeded random scenarios recorded before the corner graph existed (see
    data/make_visibility_baseline.py): same success, same length (1e-6 m), same
    resolution, and the same waypoints (ties included)."""
    rows = _baseline()
    assert len(rows) == 500
    planner = VisibilityPlanner()
    for row in rows:
        problem = problem_from_row(row['problem'])
        try:
            res = planner.plan(problem, Deadline(60.0))
        except PlanningError as exc:
            assert not row['ok'] and exc.code.name == row['error'], row['seed']
            continue
        assert row['ok'], (row['seed'], 'now solved, was not')
        assert abs(path_length(res.waypoints) - row['length']) <= 1e-6, row['seed']
        assert res.info['arc_segments'] == row['arc_segments'], row['seed']
        assert np.allclose(res.waypoints, row['waypoints'], atol=1e-9), row['seed']
        assert [list(v) for v in res.info['vertex_ids']] == row['vertex_ids'], row['seed']


def _graph(problem, k=1):
    world = PlanarWorld(problem)
    corners, ids = zone_corners(world, problem.obstacles, k, problem.mode)
    pts = [problem.start[:2], problem.goal[:2]] + corners
    return world, CornerGraph.build(world, pts, always_free=(0, 1)), ids


def test_cost_to_go_is_the_shortest_path_length_from_every_node():
    """Dijkstra's cost-to-go and A*'s path agree node by node, on a real scenario."""
    problem = problem_from_row(_baseline()[7]['problem'])
    _, g, _ = _graph(problem)
    cost = g.cost_to_go(1)
    assert cost[1] == 0.0 and math.isfinite(cost[0])
    for u in range(len(g.free)):
        path = g.shortest_path(u, 1)
        if path is None:
            assert not math.isfinite(cost[u])
            continue
        assert path[0] == u and path[-1] == 1
        assert all(g.visible[a, b] for a, b in zip(path, path[1:]))
        length = sum(g.lengths[a, b] for a, b in zip(path, path[1:]))
        assert length == pytest.approx(cost[u], abs=1e-9)


def test_no_through_nodes_get_a_cost_but_relay_none():
    # Three collinear free points: 0 - 1 - 2; blocking relays at 1 leaves 0 unreached
    # only when its direct edge is blocked too, so build a bend around a box.
    box = Box((0.0, 0.0, 0.5), (1.0, 1.0, 1.0))
    problem = PlanningProblem((0.0, 3.0, 0.5), (0.0, -3.0, 0.5), (box,))
    world = PlanarWorld(problem)
    pts = [(0.0, 3.0), (2.0, 0.0), (0.0, -3.0)]
    g = CornerGraph.build(world, pts)
    assert not g.visible[0, 2] and g.visible[0, 1] and g.visible[1, 2]
    assert math.isfinite(g.cost_to_go(2)[0])
    cost = g.cost_to_go(2, no_through=(1,))
    assert math.isfinite(cost[1]) and not math.isfinite(cost[0])


def test_nodes_in_a_zone_or_out_of_bounds_are_not_free_and_see_nothing():
    box = Box((0.0, 0.0, 0.5), (1.0, 1.0, 1.0))
    problem = PlanningProblem((0.0, 3.0, 0.5), (0.0, -3.0, 0.5), (box,))
    world = PlanarWorld(problem)
    g = CornerGraph.build(world, [(0.0, 3.0), (0.9, 0.0), (5.0, 0.0), (0.0, -3.0)])
    assert g.free.tolist() == [True, False, False, True]
    assert not g.visible[1].any() and not g.visible[2].any()
    g2 = CornerGraph.build(world, [(0.9, 0.0), (0.0, 3.0)], always_free=(0,))
    assert g2.free.tolist() == [True, True]


def test_corners_use_the_per_altitude_radius():
    """A box 0.3 m below the flight gets sqrt(0.7^2 - 0.3^2) m, one 0.8 m below none."""
    low = Box((0.0, 0.0, 0.5), (1.0, 1.0, 1.0), id='low')        # top at 1.0
    deep = Box((2.0, 0.0, 0.25), (1.0, 1.0, 0.5), id='deep')     # top at 0.5
    problem = PlanningProblem((0.0, 3.0, 1.3), (0.0, -3.0, 1.3), (low, deep), clearance=0.7)
    world = PlanarWorld(problem)
    pts, ids = zone_corners(world, problem.obstacles)
    assert {i for i, _ in ids} == {0}
    r = math.sqrt(0.7 ** 2 - 0.3 ** 2)
    assert np.allclose(pts, inflated_vertices(low, r + EPSILON))
