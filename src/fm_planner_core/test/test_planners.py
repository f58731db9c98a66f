"""Every classical planner: paper scenarios, known optima, seeds, bad input, deadlines."""

import math

import numpy as np
import pytest

from fm_planner_core.geometry import DEFAULT_BOUNDS_CLEARANCE, Bounds, Box
from fm_planner_core.planners.grid import AStarPlanner, GreedyPlanner, Grid
from fm_planner_core.planners.planar import PlanarWorld, compress_collinear
from fm_planner_core.planners.rrt import RRTPlanner
from fm_planner_core.planning import (Deadline, ErrorCode, Planner, PlanningError,
                                      PlanningProblem, PlanResult, create_planner,
                                      run_planner)
from fm_planner_core.scenarios import PAPER_SCENARIOS, load_scenario, random_scenario

CLASSICAL = ('astar', 'greedy', 'rrt', 'visibility')


def face_distance(path, bounds: Bounds) -> float:
    """Smallest distance [m] from the path to a face of ``bounds`` (convex: its points
    are the worst of the polyline)."""
    return min(bounds.margin(p) for p in path)


def _ok_and_valid(res, prob):
    assert res.ok, f'{res.planner_id}: {res.error.name} {res.message}'
    assert prob.checker().path_free(res.path)
    assert face_distance(res.path, prob.bounds) >= prob.bounds_clearance - 1e-9
    assert res.path[0] == tuple(prob.start) and res.path[-1] == tuple(prob.goal)
    assert max(math.dist(a, b) for a, b in zip(res.path, res.path[1:])) <= prob.step + 1e-9


@pytest.mark.parametrize('name', PAPER_SCENARIOS)
@pytest.mark.parametrize('pid', CLASSICAL + ('astar8',))
def test_paper_scenarios(pid, name):
    planner = create_planner('astar', connectivity=8) if pid == 'astar8' else create_planner(pid)
    prob = load_scenario(name).problem()
    _ok_and_valid(run_planner(planner, prob, timeout=30.0), prob)


@pytest.mark.parametrize('name', ('t1', 't2', 't3'))
@pytest.mark.parametrize('pid', ('astar', 'rrt', 'visibility'))
def test_physical_tasks(pid, name):
    prob = load_scenario(name).problem()
    _ok_and_valid(run_planner(create_planner(pid), prob, timeout=30.0), prob)


def test_grid_matches_paper_layout():
    g = Grid(load_scenario('s1').problem())
    assert (g.nx, g.ny) == (50, 50)
    assert g.dx == pytest.approx(0.12) and g.dy == pytest.approx(0.32)
    sq = Grid(load_scenario('s1').problem(), cell_size=0.12)
    assert (sq.nx, sq.ny) == (50, 133) and sq.dx == pytest.approx(0.12)


def test_grid_inflation_keeps_every_move_valid():
    # Every 4-/8-move between two free cells must pass the exact checker.
    for conn in (4, 8):
        prob = random_scenario(11).problem()
        g = Grid(prob, connectivity=conn)
        checker = prob.checker()
        z = prob.start[2]
        n_checked = 0
        for k in np.flatnonzero(g.free)[::7]:
            for n, _ in g.neighbours(int(k), conn):
                a, b = g.centres[k], g.centres[n]
                assert checker.segment_free((*a, z), (*b, z)), (conn, a, b)
                n_checked += 1
        assert n_checked > 1000
        # and the inflation is not overdone: a cell just outside the zone + L/2 is free
        assert g.inflate == pytest.approx(0.5 * (0.32 if conn == 4 else math.hypot(.12, .32)))


def _hand_map():
    # 5 x 5 grid of 1 m cells over [0, 5]^2; a wall across row 2 leaves only column 4.
    wall = Box((1.45, 2.5, 0.5), (4.9, 0.8, 1.0), id='wall')
    return PlanningProblem((0.5, 0.5, 0.5), (0.5, 4.5, 0.5), (wall,),
                           Bounds(0, 5, 0, 5, 0, 1), clearance=0.05)


def test_astar_hand_map_optimum():
    prob = _hand_map()
    res = run_planner(AStarPlanner(cells=5), prob, 5.0)
    _ok_and_valid(res, prob)
    # right 4, up 4, left 4 cells of 1 m: the grid optimum is 12 m
    assert res.length == pytest.approx(12.0, abs=1e-9)
    # (several staircases tie); every waypoint is a cell centre, the gap is column 4
    assert all((w[0] - 0.5) % 1.0 == 0 and (w[1] - 0.5) % 1.0 == 0 for w in res.waypoints)
    assert max(w[0] for w in res.waypoints) == 4.5
    assert res.info['expanded'] <= 25


def test_astar_empty_map_manhattan_and_octile():
    prob = PlanningProblem((0.5, 0.5, 0.5), (4.5, 2.5, 0.5), (), Bounds(0, 5, 0, 5, 0, 1))
    four = run_planner(AStarPlanner(cells=5), prob, 5.0)
    eight = run_planner(AStarPlanner(cells=5, connectivity=8), prob, 5.0)
    assert four.length == pytest.approx(6.0)
    assert eight.length == pytest.approx(2 + 2 * math.sqrt(2))


def test_astar_s1_explained_by_clearance():
    # 4-connected with 0.7 m clearance detours to |x| = 1.26 twice; with the paper's
    # bare 1 m squares (clearance 0) it comes to ~14.3 m, the paper's number.
    s1 = load_scenario('s1')
    with_c = run_planner(AStarPlanner(), s1.problem(), 10.0).length
    bare = run_planner(AStarPlanner(), s1.problem(clearance=0.0), 10.0).length
    assert 13 + 2 * 1.2 <= with_c <= 13 + 2 * 1.2 + 0.5
    assert bare == pytest.approx(14.3, abs=0.25)


def test_astar_start_off_grid_centre_is_linked():
    prob = load_scenario('s2').problem().with_(start=(0.013, 5.97, 0.5))
    res = run_planner(AStarPlanner(), prob, 5.0)
    _ok_and_valid(res, prob)


def test_bad_params():
    for make in (lambda: AStarPlanner(connectivity=6), lambda: AStarPlanner(cells=1),
                 lambda: AStarPlanner(cell_size=-1.0).plan(load_scenario('s1').problem(),
                                                           Deadline(1)),
                 lambda: RRTPlanner(step=0), lambda: RRTPlanner(goal_bias=1.0),
                 lambda: GreedyPlanner(max_steps=0)):
        with pytest.raises(ValueError):
            make()
    with pytest.raises(PlanningError) as err:
        create_planner('astar', connectivity=3)
    assert err.value.code == ErrorCode.BACKEND_UNAVAILABLE


def test_rrt_success_over_50_seeds():
    # Stated threshold: >= 90 % on S1 within 20000 iterations (measured: 100 %).
    for name in ('s1',):
        prob = load_scenario(name).problem()
        ok = 0
        for seed in range(50):
            res = run_planner(RRTPlanner(seed=seed), prob, 30.0)
            if res.ok:
                ok += 1
                assert prob.checker().path_free(res.path)
            else:
                assert res.error == ErrorCode.NO_VALID_PATH and res.path == []
        assert ok >= 45, (name, ok)


def test_rrt_seeded_and_iteration_limit():
    prob = load_scenario('s1').problem()
    a = run_planner(RRTPlanner(seed=3), prob, 30.0)
    b = run_planner(RRTPlanner(seed=3), prob, 30.0)
    c = run_planner(RRTPlanner(seed=4), prob, 30.0)
    assert a.waypoints == b.waypoints and a.waypoints != c.waypoints
    res = run_planner(RRTPlanner(max_iterations=10), prob, 30.0)
    assert res.error == ErrorCode.NO_VALID_PATH and 'iterations' in res.message


def test_greedy_descends_straight_when_unobstructed_and_is_seeded():
    prob = PlanningProblem((0.0, 6.0, 0.5), (0.0, -7.0, 0.5), (Box((2.5, 0, 0.5)),))
    res = run_planner(GreedyPlanner(), prob, 5.0)
    _ok_and_valid(res, prob)
    assert res.info['random_moves'] == 0
    prob = load_scenario('s1').problem()
    runs = [run_planner(GreedyPlanner(seed=s), prob, 5.0) for s in range(6)]
    assert runs[0].waypoints == run_planner(GreedyPlanner(seed=0), prob, 5.0).waypoints
    assert len({tuple(r.waypoints) for r in runs if r.ok}) > 1  # the seed matters at minima
    for r in runs:
        if r.ok:
            assert prob.checker().path_free(r.path)


def test_greedy_step_budget():
    prob = load_scenario('s1').problem()
    res = run_planner(GreedyPlanner(max_steps=20), prob, 5.0)
    assert res.error == ErrorCode.NO_VALID_PATH and '20 steps' in res.message


@pytest.mark.parametrize('name', PAPER_SCENARIOS)
def test_visibility_never_longer_than_any_other(name):
    prob = load_scenario(name).problem()
    ref = run_planner(create_planner('visibility'), prob, 10.0).length
    others = [create_planner('astar'), create_planner('astar', connectivity=8),
              create_planner('astar', cell_size=0.05, connectivity=8), create_planner('greedy')]
    others += [create_planner('rrt', seed=s) for s in range(5)]
    for p in others:
        res = run_planner(p, prob, 30.0)
        if res.ok:
            assert ref <= res.length + 1e-9, (p.id, p.params, res.length, ref)


def test_visibility_is_shortest_on_random_scenarios():
    for seed in range(10):
        prob = random_scenario(seed).problem()
        vis = run_planner(create_planner('visibility'), prob, 10.0)
        for p in (create_planner('astar'), create_planner('astar', connectivity=8),
                  create_planner('rrt', seed=seed)):
            res = run_planner(p, prob, 30.0)
            if res.ok:
                assert vis.ok, seed  # visibility is complete for these polygons
                assert vis.length <= res.length + 1e-9, (seed, p.id)


# -- bad input: every planner, through run_planner ------------------------------------
BAD = {
    'nan start': (dict(start=(math.nan, 6.0, 0.5)), ErrorCode.INVALID_REQUEST),
    'inf goal': (dict(goal=(0.0, -math.inf, 0.5)), ErrorCode.INVALID_REQUEST),
    'garbage start': (dict(start=('x', None, 1)), ErrorCode.INVALID_REQUEST),
    'short goal': (dict(goal=(1.0, 2.0)), ErrorCode.INVALID_REQUEST),
    'start in obstacle': (dict(start=(0.0, -1.5, 0.5)), ErrorCode.START_IN_COLLISION),
    'start in clearance': (dict(start=(0.0, -0.6, 0.5)), ErrorCode.START_IN_COLLISION),
    'goal in obstacle': (dict(goal=(0.2, -5.5, 0.5)), ErrorCode.GOAL_IN_COLLISION),
    'start out of bounds': (dict(start=(4.0, 6.0, 0.5)), ErrorCode.OUT_OF_BOUNDS),
    'goal below floor': (dict(goal=(0.0, -7.0, -0.1)), ErrorCode.OUT_OF_BOUNDS),
    'zero step': (dict(step=0.0), ErrorCode.INVALID_REQUEST),
    'nan clearance': (dict(clearance=math.nan), ErrorCode.INVALID_REQUEST),
}


@pytest.mark.parametrize('case', sorted(BAD))
@pytest.mark.parametrize('pid', CLASSICAL)
def test_bad_input_codes(pid, case):
    overrides, code = BAD[case]
    prob = load_scenario('s1').problem().with_(**overrides)
    res = run_planner(create_planner(pid), prob, timeout=5.0)
    assert res.error == code, res.message
    assert res.path == [] and not res.ok and res.message


@pytest.mark.parametrize('pid', CLASSICAL)
def test_deadlines(pid):
    prob = load_scenario('s2').problem()
    res = run_planner(create_planner(pid), prob, timeout=0.0)
    assert res.error == ErrorCode.INVALID_REQUEST  # a zero deadline is a bad request
    res = run_planner(create_planner(pid), prob, timeout=math.nan)
    assert res.error == ErrorCode.INVALID_REQUEST
    res = run_planner(create_planner(pid), prob, timeout=1e-7)
    assert res.error == ErrorCode.TIMEOUT and res.path == []
    with pytest.raises(PlanningError) as err:
        create_planner(pid).plan(prob, Deadline(0.0))
    assert err.value.code == ErrorCode.TIMEOUT


def test_unknown_planner_id():
    with pytest.raises(PlanningError) as err:
        create_planner('dijkstra_deluxe')
    assert err.value.code == ErrorCode.UNKNOWN_PLANNER
    assert 'astar' in err.value.message


@pytest.mark.parametrize('pid', CLASSICAL)
def test_unreachable_goal(pid):
    wall = tuple(Box((x, 0, 0.5), (1.0, 1.0, 1.0)) for x in (-2.5, -1.5, -0.5, 0.5, 1.5, 2.5))
    prob = PlanningProblem((0, 5, 0.5), (0, -5, 0.5), wall)
    kw = {'max_iterations': 3000} if pid == 'rrt' else {}
    res = run_planner(create_planner(pid, **kw), prob, 10.0)
    assert res.error == ErrorCode.NO_VALID_PATH and res.path == []


def test_start_equals_goal():
    prob = load_scenario('s1').problem().with_(goal=(0.0, 6.0, 0.5))
    for pid in CLASSICAL:
        res = run_planner(create_planner(pid), prob, 5.0)
        assert res.ok and res.length == 0.0, pid


class _Cheater(Planner):
    """Returns a straight line through the obstacles; run_planner must reject it."""

    id = 'cheater'

    def plan(self, problem, deadline):
        return PlanResult(waypoints=[problem.start, problem.goal])


class _Crasher(Planner):
    id = 'crasher'

    def plan(self, problem, deadline):
        raise ZeroDivisionError('boom')


def test_invalid_backend_output_never_escapes():
    prob = load_scenario('s1').problem()
    res = run_planner(_Cheater(), prob, 5.0)
    assert res.error == ErrorCode.NO_VALID_PATH and res.path == []
    res = run_planner(_Crasher(), prob, 5.0)
    assert res.error == ErrorCode.NO_VALID_PATH and 'ZeroDivisionError' in res.message
    res = run_planner(_Cheater(), prob, 5.0, fallback=create_planner('astar'))
    assert res.ok and res.fallback_used and res.planner_id == 'astar'
    assert prob.checker().path_free(res.path)


def test_fuzz_never_a_path_through_an_obstacle():
    rng = np.random.default_rng(7)
    planners = [create_planner(p) for p in CLASSICAL]
    for seed in range(12):
        sc = random_scenario(100 + seed)
        clearance = float(rng.uniform(0.0, 1.0))
        mode = 'center' if seed % 3 == 0 else 'surface'
        prob = sc.problem(clearance=clearance + (0.6 if mode == 'center' else 0.0), mode=mode)
        for p in planners:
            res = run_planner(p, prob, 10.0)
            if res.ok:
                assert prob.checker().path_free(res.path), (seed, p.id)
            else:
                assert res.path == [] and res.error != ErrorCode.NONE


def test_planar_world_conservative_for_partial_height_boxes():
    # A low box (top at 0.3 m) under a path flying at 0.6 m, clearance 0.7 m.
    low = Box((0.0, 0.0, 0.15), (1.0, 1.0, 0.3))
    prob = PlanningProblem((0, 5, 0.6), (0, -5, 0.6), (low,))
    w = PlanarWorld(prob)
    assert w.radius[0] == pytest.approx(math.sqrt(0.49 - 0.09))
    for pid in CLASSICAL:
        _ok_and_valid(run_planner(create_planner(pid), prob, 10.0), prob)


def test_compress_collinear():
    pts = [(0, 0), (1, 0), (2, 0), (2, 0), (2, 1), (2, 3), (1, 3)]
    assert compress_collinear(pts) == [(0, 0), (2, 0), (2, 3), (1, 3)]
    # a reversal is a corner, not collinear
    assert compress_collinear([(0, 0), (2, 0), (1, 0)]) == [(0, 0), (2, 0), (1, 0)]


def _wall_gap(box_xmax: float, **kw) -> PlanningProblem:
    """A box from the x = -3 wall to ``box_xmax``: the only way passes the x = 3 wall."""
    box = Box((0.5 * (box_xmax - 3.0), 0.0, 1.5), (box_xmax + 3.0, 1.0, 3.0), id='wide')
    return PlanningProblem((1.0, 5.0, 1.0), (1.0, -5.0, 1.0), (box,), clearance=0.3, **kw)


@pytest.mark.parametrize('pid', ('astar', 'rrt', 'visibility'))
def test_walls_keep_the_body_clearance(pid):
    """The gap between a box's zone and a wall is passable only where the body fits:
    wide enough, every planner's path keeps the default 0.2 m from the wall; a gap
    the old centre-only rule let the exact planner take 0.1 m from the wall is closed."""
    assert DEFAULT_BOUNDS_CLEARANCE == pytest.approx(0.2)
    wide = _wall_gap(2.0)                      # zone to x = 2.3, wall zone from 2.8
    res = run_planner(create_planner(pid), wide, timeout=30.0)
    _ok_and_valid(res, wide)
    narrow = _wall_gap(2.6)                    # zone to x = 2.9: only 0.1 m to the wall
    old = run_planner(create_planner('visibility'), narrow.with_(bounds_clearance=0.0), 30.0)
    assert old.ok and face_distance(old.path, narrow.bounds) < 0.2
    assert run_planner(create_planner(pid), narrow, timeout=30.0).error == \
        ErrorCode.NO_VALID_PATH


def test_start_or_goal_within_the_bounds_clearance_is_out_of_bounds():
    prob = PlanningProblem((0.0, 6.0, 0.1), (0.0, -6.0, 0.5))     # 0.1 m above the floor
    res = run_planner(create_planner('visibility'), prob, timeout=5.0)
    assert res.error == ErrorCode.OUT_OF_BOUNDS
    ok = run_planner(create_planner('visibility'), prob.with_(bounds_clearance=0.0), 5.0)
    assert ok.ok
