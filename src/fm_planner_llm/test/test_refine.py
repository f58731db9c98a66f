"""Refiner: never returns a colliding path; pins, pushes out, detours, interpolates."""

import math

import numpy as np
import pytest

from fm_planner_core.geometry import Box
from fm_planner_core.planning import ErrorCode, PlanningError, PlanningProblem
from fm_planner_core.scenarios import load_scenario, random_scenario
from fm_planner_llm.refine import raw_valid, refine


def _check(problem, res):
    checker = problem.checker()
    assert checker.path_free(res.waypoints)
    assert checker.path_free(res.path)
    assert res.path[0] == tuple(problem.start) and res.path[-1] == tuple(problem.goal)
    assert res.waypoints[0] == tuple(problem.start)
    assert res.waypoints[-1] == tuple(problem.goal)
    gaps = [math.dist(a, b) for a, b in zip(res.path, res.path[1:])]
    assert max(gaps) <= problem.step + 1e-9


def _refined_or_rejected(problem, wps, checker=None):
    """refine()'s result, checked with _check; None when it rejected the answer (and then
    only with NO_VALID_PATH)."""
    try:
        res = refine(problem, [tuple(w) for w in wps], checker)
    except PlanningError as exc:
        assert exc.code == ErrorCode.NO_VALID_PATH
        return None
    _check(problem, res)
    return res


def test_valid_path_is_kept_and_flagged_raw_valid():
    problem = load_scenario('s1').problem()
    wps = [problem.start, (1.6, -1.5, 0.5), (1.6, -5.5, 0.5), (1.0, -7.5, 0.5), problem.goal]
    assert raw_valid(problem, wps)
    res = refine(problem, wps)
    assert res.raw_valid and not res.repaired
    _check(problem, res)


def test_straight_line_through_obstacles_gets_detours():
    problem = load_scenario('s1').problem()
    wps = [problem.start, problem.goal]
    assert not raw_valid(problem, wps)
    res = refine(problem, wps)
    assert res.repaired and not res.raw_valid
    assert any('detour' in a for a in res.actions)
    _check(problem, res)
    assert res.length < 1.25 * math.dist(problem.start, problem.goal)


def test_waypoint_inside_obstacle_is_pushed_out():
    problem = load_scenario('s1').problem()
    wps = [problem.start, (0.1, -1.5, 0.5), problem.goal]  # inside the box at (0, -1.5)
    res = refine(problem, wps)
    _check(problem, res)
    assert any('pushed' in a or 'dropped' in a for a in res.actions)


def test_missing_and_wrong_endpoints_are_pinned():
    problem = load_scenario('s2').problem()
    wps = [(0.1, 5.9, 0.5), (1.6, -1.5, 0.5), (0.0, -5.5, 0.5)]  # no goal, start is off
    res = refine(problem, wps)
    _check(problem, res)


def test_out_of_bounds_points_are_clipped():
    problem = load_scenario('s1').problem()
    wps = [problem.start, (9.0, 0.0, 0.5), problem.goal]
    res = refine(problem, wps)
    _check(problem, res)


def test_unrepairable_raises_no_valid_path():
    # A wall across the whole workspace: no detour can exist.
    wall = tuple(Box((x, 0.0, 0.5), (1.0, 1.0, 1.0), id=f'w{i}')
                 for i, x in enumerate(np.arange(-3.0, 3.01, 1.0)))
    problem = PlanningProblem((0.0, 6.0, 0.5), (0.0, -6.0, 0.5), wall)
    with pytest.raises(PlanningError) as e:
        refine(problem, [problem.start, problem.goal])
    assert e.value.code == ErrorCode.NO_VALID_PATH


def test_malformed_points_are_dropped():
    problem = load_scenario('s1').problem()
    res = refine(problem, [problem.start, (math.nan, 0.0, 0.5), (1.0, 2.0), problem.goal])
    _check(problem, res)
    assert any('malformed' in a for a in res.actions)


def test_property_never_returns_a_colliding_path():
    """Random scenarios x random noisy waypoints: a checked path or NO_VALID_PATH."""
    rng = np.random.default_rng(1234)
    ok = failed = 0
    for seed in range(60):
        sc = random_scenario(50_000 + seed)
        problem = sc.problem()
        checker = problem.checker()
        for _ in range(3):
            k = int(rng.integers(0, 5))
            s, g = np.array(problem.start), np.array(problem.goal)
            wps = [s + (g - s) * t for t in sorted(rng.uniform(0, 1, k))]
            wps = [w + np.r_[rng.normal(0, 1.5, 2), 0.0] for w in wps]
            if rng.uniform() < 0.5:
                wps = [s] + wps + [g]
            res = _refined_or_rejected(problem, wps, checker)
            if res is None:
                failed += 1
                continue
            assert checker.path_free(res.path), (seed, wps)
            ok += 1
    assert ok >= 0.8 * (ok + failed)  # it repairs most noisy answers, not just rejects them


def test_detours_use_the_per_altitude_radius_of_a_box_below_the_flight():
    """Flying 0.6 m above a cube's top, its planar zone is sqrt(0.7^2 - 0.6^2) = 0.36 m
    wide, not 0.7 m: the detour hugs that (the old planar layer used 0.7 m for every box
    at every altitude)."""
    box = Box((0.0, 0.0, 0.5), (1.0, 1.0, 1.0), id='low')
    problem = PlanningProblem((0.0, 3.0, 1.6), (0.0, -3.0, 1.6), (box,), clearance=0.7)
    assert not raw_valid(problem, [problem.start, problem.goal])
    res = refine(problem, [problem.start, problem.goal])
    _check(problem, res)
    assert res.repaired and any('detour' in a for a in res.actions)
    widest = max(abs(p[0]) for p in res.waypoints)
    assert 0.5 + math.sqrt(0.7 ** 2 - 0.6 ** 2) <= widest < 0.5 + 0.5


def _face_distance(path, bounds) -> float:
    """Smallest distance [m] from the path to a face of the (convex) bounds."""
    return min(bounds.margin(p) for p in path)


#: Points outside the arena, below the floor, above the ceiling and on its corner.
ADVERSARIAL = [(5.0, 9.0, -1.0), (3.0, 8.0, 0.0), (-4.0, 0.0, 3.0), (-3.0, -3.0, 4.5),
               (3.0, -8.0, 3.0)]


@pytest.mark.parametrize('name', ['s1', 's2', 'obs4', 'obs5'])
def test_points_outside_the_envelope_are_repaired_with_the_body_clearance(name):
    """Issue 13 item 6: such an answer used to come back "valid" along z = 0, z = 3 and
    the corner (3, 8). Now it is repaired (and says so) into a path that keeps
    bounds_clearance from every face, or rejected."""
    problem = load_scenario(name).problem()
    assert problem.bounds_clearance == pytest.approx(0.2)
    wps = [problem.start] + ADVERSARIAL + [problem.goal]
    assert not raw_valid(problem, wps)
    res = _refined_or_rejected(problem, wps)
    if res is None:
        return
    assert res.repaired and not res.raw_valid
    assert any('clipped points to 0.20 m inside the bounds' in a for a in res.actions)
    assert _face_distance(res.path, problem.bounds) >= problem.bounds_clearance - 1e-9
    assert _face_distance(res.waypoints, problem.bounds) >= problem.bounds_clearance - 1e-9


def test_property_envelope_points_never_come_back_closer_than_the_body_clearance():
    """Random scenarios x answers with points scattered beyond every face."""
    rng = np.random.default_rng(99)
    repaired = 0
    for seed in range(40):
        problem = random_scenario(60_000 + seed).problem()
        b = problem.bounds
        for _ in range(2):
            k = int(rng.integers(1, 5))
            wps = [tuple(rng.uniform(b.lo - 1.0, b.hi + 1.0)) for _ in range(k)]
            wps = [problem.start] + wps + [problem.goal]
            res = _refined_or_rejected(problem, wps)
            if res is None:
                continue
            assert _face_distance(res.path, b) >= problem.bounds_clearance - 1e-9, (seed, wps)
            if any(not b.contains(w, margin=problem.bounds_clearance) for w in wps):
                assert res.repaired and res.actions, (seed, wps)
            repaired += res.repaired
    assert repaired >= 40


def test_a_model_answer_through_the_floor_is_reported_as_repaired():
    """The whole answer path (parse -> check -> refine -> select), as the backends run it."""
    from fm_planner_llm.sampling import select
    problem = load_scenario('s2').problem()
    text = ('{"waypoints": [[0, 6, 0.5], [5, 9, -1.0], [3.0, 8.0, 0.0], [-4, 0, 3.0], '
            '[-3, -3, 4.5], [-2.5, -7, 0.5]]}')
    best = select(problem, [text]).best
    assert best.parsed.ok and not best.raw_valid
    assert best.refined is not None and best.refined.repaired
    assert any('clipped' in a for a in best.refined.actions)
    assert _face_distance(best.refined.path, problem.bounds) >= 0.2 - 1e-9


def test_moving_an_end_point_onto_start_or_goal_is_a_listed_repair():
    """In a repair, a first/last point near start/goal is replaced by it: a listed move.
    (A raw-valid answer keeps its points; start and goal are only added to it.)"""
    problem = load_scenario('s1').problem()
    wps = [(0.1, 6.0, 0.5), (0.0, -6.9, 0.5)]       # straight through both boxes
    assert not raw_valid(problem, wps)
    res = refine(problem, wps)
    _check(problem, res)
    assert res.repaired
    assert 'moved the first waypoint onto the start' in res.actions
    assert 'moved the last waypoint onto the goal' in res.actions
