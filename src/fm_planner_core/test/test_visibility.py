"""The exact visibility planner: polygon geometry, ordering, optimality, 3D handling."""

import math

import numpy as np
import pytest

from fm_planner_core.geometry import Box, CollisionChecker
from fm_planner_core.planners.planar import segments_rects_distance
from fm_planner_core.planners.visibility import EPSILON, VisibilityPlanner, inflated_vertices
from fm_planner_core.planning import (Deadline, ErrorCode, PlanningError, PlanningProblem,
                                      run_planner)
from fm_planner_core.scenarios import PAPER_SCENARIOS, load_scenario, random_scenario

T = math.tan(math.radians(22.5))


def test_octagon_vertices_match_documented_order():
    box = Box((1.0, 2.0, 0.5), (2.0, 1.0, 1.0))
    c = 0.5
    hx, hy, t = 1.0, 0.5, c * T
    expected = [(hx + t, -hy - c), (hx + c, -hy - t), (hx + c, hy + t), (hx + t, hy + c),
                (-hx - t, hy + c), (-hx - c, hy + t), (-hx - c, -hy - t), (-hx - t, -hy - c)]
    got = inflated_vertices(box, c, 1)
    assert len(got) == 8
    for (x, y), (ex, ey) in zip(got, expected):
        assert x == pytest.approx(1.0 + ex, abs=1e-12)
        assert y == pytest.approx(2.0 + ey, abs=1e-12)


@pytest.mark.parametrize('k', [1, 2, 3, 5])
@pytest.mark.parametrize('mode', ['surface', 'center'])
def test_polygon_is_circumscribed_and_ccw(k, mode):
    box = Box((0.3, -0.2, 0.5), (1.0, 0.6, 1.0))
    c = 0.7
    verts = inflated_vertices(box, c, k, mode)
    assert len(verts) == 4 * (k + 1)
    checker = CollisionChecker([box], None, c, mode)
    for v in verts:  # every vertex is outside the zone
        assert checker.point_clearance((v[0], v[1], 0.5)) >= c - 1e-12
    # every edge stays outside the zone (circumscribed) and touches it (tight)
    for a, b in zip(verts, verts[1:] + verts[:1]):
        d = checker.segment_clearance((*a, 0.5), (*b, 0.5))
        assert d == pytest.approx(c, abs=1e-9)
    # counter-clockwise: positive signed area; vertex 0 in the (+x, -y) quadrant
    xs, ys = np.array(verts).T
    area = 0.5 * np.sum(xs * np.roll(ys, -1) - np.roll(xs, -1) * ys)
    assert area > 0
    assert verts[0][0] > box.center[0] and verts[0][1] < box.center[1]


def test_bad_arc_segments():
    with pytest.raises(ValueError):
        inflated_vertices(Box((0, 0, 0)), 0.5, 0)
    with pytest.raises(ValueError):
        VisibilityPlanner(arc_segments=0)


def test_segment_rect_distance_matches_3d_checker():
    rng = np.random.default_rng(3)
    lo = np.array([[-0.5, -0.5], [1.0, 2.0]])
    hi = np.array([[0.5, 0.5], [1.5, 3.0]])
    boxes = [Box((0, 0, 0), (1, 1, 1)), Box((1.25, 2.5, 0), (0.5, 1, 1))]
    checker = CollisionChecker(boxes, None, 0.0)
    a = rng.uniform(-3, 4, (300, 2))
    b = rng.uniform(-3, 4, (300, 2))
    b[:20] = a[:20]  # zero-length segments
    got = segments_rects_distance(a, b, lo, hi)
    for i in range(len(a)):
        want = checker.segment_distances((*a[i], 0.0), (*b[i], 0.0))
        np.testing.assert_allclose(got[i], want, atol=1e-9)


@pytest.mark.parametrize('name', PAPER_SCENARIOS + ('t1', 't2', 't3'))
@pytest.mark.parametrize('mode,clearance', [('surface', 0.7), ('center', 1.2)])
def test_paper_scenarios_valid(name, mode, clearance):
    prob = load_scenario(name).problem(clearance=clearance, mode=mode)
    res = run_planner(VisibilityPlanner(), prob, timeout=10.0)
    assert res.ok, res.message
    assert prob.checker().path_free(res.path)
    assert res.path[0] == prob.start and res.path[-1] == prob.goal
    # vertex ids name the interior waypoints
    ids = res.info['vertex_ids']
    assert len(ids) == len(res.waypoints) - 2
    for (oi, vi), w in zip(ids, res.waypoints[1:-1]):
        box = prob.obstacles[oi]
        c_eff = clearance + EPSILON
        vx, vy = inflated_vertices(box, c_eff, 1, mode)[vi]
        assert (vx, vy) == pytest.approx(w[:2], abs=1e-9)


def test_s1_known_length():
    # Hand-computed: around x = +-1.2 past both cubes, then the corner chamfer to the goal.
    prob = load_scenario('s1').problem()
    res = run_planner(VisibilityPlanner(), prob, 10.0)
    c, t = 0.7, 0.7 * T
    p = [(0, 6), (0.5 + c, -1 + t), (0.5 + c, -6 - t), (0.5 + t, -6 - c), (0, -7)]
    expect = sum(math.dist(a, b) for a, b in zip(p, p[1:]))
    assert res.length == pytest.approx(expect, abs=1e-4)


def test_straight_line_when_visible():
    prob = PlanningProblem((0, 5, 1), (0, -5, 1), (Box((2.5, 0, 0.5)),))
    res = run_planner(VisibilityPlanner(), prob, 5.0)
    assert res.ok and res.waypoints == [prob.start, prob.goal]
    assert res.length == pytest.approx(10.0)


def test_more_arc_segments_never_longer_and_converges():
    for seed in range(15):
        prob = random_scenario(seed).problem()
        l1 = run_planner(VisibilityPlanner(arc_segments=1), prob, 10.0)
        l4 = run_planner(VisibilityPlanner(arc_segments=4), prob, 10.0)
        assert l1.ok == l4.ok
        if l1.ok:
            # k = 4's polygon lies inside k = 1's, so its optimum cannot be longer;
            # k = 1 exceeds it by at most the documented ~0.086 c per quarter turn.
            assert l4.length <= l1.length + 1e-6
            assert l1.length - l4.length < 4 * 0.09 * 0.7


def test_box_above_the_flight_plane_is_ignored_or_shrunk():
    # A box hanging from 1.6 m; flying at 0.5 m it is 1.1 m away: no effect at c = 0.7.
    high = Box((0, 0, 2.1), (1, 1, 1))
    prob = PlanningProblem((0, 5, 0.5), (0, -5, 0.5), (high,))
    res = run_planner(VisibilityPlanner(), prob, 5.0)
    assert res.ok and len(res.waypoints) == 2
    # At 1.1 m altitude the box is 0.5 m above: planar radius sqrt(0.49 - 0.25).
    prob = PlanningProblem((0, 5, 1.1), (0, -5, 1.1), (high,))
    res = run_planner(VisibilityPlanner(), prob, 5.0)
    assert res.ok and len(res.waypoints) > 2
    r = math.sqrt(0.7 ** 2 - 0.5 ** 2)
    assert max(abs(w[0]) for w in res.waypoints) == pytest.approx(0.5 + r, abs=1e-3)


def test_climbing_path_is_linear_in_z_and_valid():
    prob = load_scenario('s2').problem().with_(goal=(-2.5, -7.0, 2.0))
    res = run_planner(VisibilityPlanner(), prob, 5.0)
    assert res.ok, res.message
    zs = [w[2] for w in res.waypoints]
    assert zs == sorted(zs) and zs[0] == 0.5 and zs[-1] == 2.0


def test_unreachable_goal_is_no_valid_path():
    wall = tuple(Box((x, 0, 0.5), (1.0, 1.0, 1.0)) for x in (-2.5, -1.5, -0.5, 0.5, 1.5, 2.5))
    prob = PlanningProblem((0, 5, 0.5), (0, -5, 0.5), wall)
    with pytest.raises(PlanningError) as err:
        VisibilityPlanner().plan(prob, Deadline(5.0))
    assert err.value.code == ErrorCode.NO_VALID_PATH
    res = run_planner(VisibilityPlanner(), prob, 5.0)
    assert res.error == ErrorCode.NO_VALID_PATH and res.path == []


def test_vertices_outside_bounds_are_not_used():
    # Obstacle against the wall: the only way round is the inner side.
    prob = PlanningProblem((2.5, 5, 0.5), (2.5, -5, 0.5), (Box((2.6, 0, 0.5), (1.0, 1.0, 1.0)),))
    res = run_planner(VisibilityPlanner(), prob, 5.0)
    assert res.ok
    assert all(prob.bounds.contains(p) for p in res.path)
    assert min(w[0] for w in res.waypoints) < 2.1 - 0.7 + 1e-3


def test_expired_deadline_times_out():
    prob = random_scenario(5).problem()
    d = Deadline(0.0)
    with pytest.raises(PlanningError) as err:
        VisibilityPlanner().plan(prob, d)
    assert err.value.code == ErrorCode.TIMEOUT


def test_narrow_gap_found_by_refining_polygons():
    # random_scenario(71): the only route squeezes between two zones; every octagon
    # vertex in the gap lies in the neighbour's zone, so k = 1 alone finds nothing.
    prob = random_scenario(71).problem()
    coarse = run_planner(VisibilityPlanner(max_arc_segments=1), prob, 10.0)
    assert coarse.error == ErrorCode.NO_VALID_PATH
    res = run_planner(VisibilityPlanner(), prob, 10.0)
    assert res.ok and res.info['arc_segments'] == 2
    assert prob.checker().path_free(res.path)
    for (oi, vi), w in zip(res.info['vertex_ids'], res.waypoints[1:-1]):
        v = inflated_vertices(prob.obstacles[oi], prob.clearance + EPSILON, 2)[vi]
        assert v == pytest.approx(w[:2], abs=1e-9)
