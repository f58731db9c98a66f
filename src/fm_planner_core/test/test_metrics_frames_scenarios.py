"""Metrics (SR, ACT, PL, ESS), ENU/NED frames, scenario files and the generator."""

import math

import numpy as np
import pytest

from fm_planner_core import frames
from fm_planner_core.geometry import CollisionChecker
from fm_planner_core.metrics import Trial, ess, percentile, success_rate, summarize
from fm_planner_core.scenarios import (PAPER_SCENARIOS, PHYSICAL_TASKS, Scenario,
                                       SOLVABLE_MARK, admits_path, list_scenarios,
                                       load_scenario, random_scenario, save_scenario,
                                       solvable_random_scenario)


# -- metrics ---------------------------------------------------------------------------
def test_summarize_paper_units():
    trials = [Trial(True, 80.0, 14.3), Trial(True, 80.0, 14.3)]
    s = summarize(trials)
    assert (s.n, s.sr, s.act, s.pl) == (2, 1.0, 80.0, 14.3)
    assert s.ess == pytest.approx(1.25)            # paper: S1, 100 % / 80 s
    mixed = summarize([Trial(True, 100.0, 20.0), Trial(False), Trial(True, 80.0, 10.0),
                       Trial(False, 5.0, 1.0)])
    assert mixed.sr == 0.5 and mixed.act == 90.0 and mixed.pl == 15.0  # failures ignored
    assert mixed.ess == pytest.approx(50 / 90)


def test_metrics_edge_cases():
    none = summarize([Trial(False), Trial(False)])
    assert none.sr == 0.0 and math.isnan(none.act) and none.ess == 0.0
    assert summarize([]).n == 0 and success_rate([]) == 0.0
    assert ess(1.0, 0.0) == 0.0 and ess(0.5, math.nan) == 0.0
    assert percentile([1, 2, 3, math.nan, math.inf], 50) == 2.0
    assert math.isnan(percentile([], 95))
    assert summarize([Trial(True, 10, 5)]).row()['ESS'] == pytest.approx(10.0)


# -- frames ----------------------------------------------------------------------------
def test_enu_ned_positions():
    assert frames.enu_to_ned((1.0, 2.0, 3.0)) == (2.0, 1.0, -3.0)   # east 1, north 2, up 3
    assert frames.ned_to_enu((2.0, 1.0, -3.0)) == (1.0, 2.0, 3.0)
    rng = np.random.default_rng(1)
    for p in rng.normal(size=(20, 3)):
        assert frames.ned_to_enu(frames.enu_to_ned(p)) == pytest.approx(tuple(p))


@pytest.mark.parametrize('enu,ned', [(0.0, math.pi / 2),            # facing east
                                     (math.pi / 2, 0.0),            # facing north
                                     (math.pi, -math.pi / 2),       # west
                                     (-math.pi / 2, math.pi)])      # south
def test_yaw_known_values(enu, ned):
    assert frames.wrap_pi(frames.yaw_enu_to_ned(enu) - ned) == pytest.approx(0.0, abs=1e-12)
    assert frames.wrap_pi(frames.yaw_ned_to_enu(ned) - enu) == pytest.approx(0.0, abs=1e-12)


def test_wrap_pi():
    assert frames.wrap_pi(3 * math.pi) == pytest.approx(math.pi)
    assert frames.wrap_pi(-math.pi) == pytest.approx(math.pi)
    assert frames.wrap_pi(0.1 - 4 * math.pi) == pytest.approx(0.1)


def test_quaternions():
    rng = np.random.default_rng(2)
    for _ in range(50):
        r, p, y = rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2), rng.uniform(-3, 3)
        q = frames.quat_from_euler(r, p, y)
        assert frames.euler_from_quat(q) == pytest.approx((r, p, y), abs=1e-9)
        m = frames.quat_to_matrix(q)
        q2 = frames.matrix_to_quat(m)
        assert abs(np.dot(q, q2)) == pytest.approx(1.0, abs=1e-9)
        # ENU/FLU -> NED/FRD and back is the identity; yaw maps like the yaw helpers
        back = frames.quat_ned_frd_to_enu_flu(frames.quat_enu_flu_to_ned_frd(q))
        assert abs(np.dot(q, back)) == pytest.approx(1.0, abs=1e-9)
        ned_yaw = frames.yaw_from_quat(frames.quat_enu_flu_to_ned_frd(frames.quat_from_yaw(y)))
        assert frames.wrap_pi(ned_yaw - frames.yaw_enu_to_ned(y)) == pytest.approx(0, abs=1e-9)
    # known value: level and facing north (ENU yaw 90 deg) is the identity attitude in NED
    q = frames.quat_enu_flu_to_ned_frd(frames.quat_from_yaw(math.pi / 2))
    assert abs(q[0]) == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(ValueError):
        frames.quat_to_matrix((0, 0, 0, 0))


# -- scenarios -------------------------------------------------------------------------
def test_shipped_scenarios_match_the_paper():
    assert set(PAPER_SCENARIOS + PHYSICAL_TASKS) <= set(list_scenarios())
    s1 = load_scenario('s1')
    assert s1.start == (0.0, 6.0, 0.5) and s1.goal == (0.0, -7.0, 0.5)
    assert [o.center for o in s1.obstacles] == [(0.0, -1.5, 0.5), (0.0, -5.5, 0.5)]
    counts = [len(load_scenario(n).obstacles) for n in PAPER_SCENARIOS]
    assert counts == [2, 3, 4, 5]
    assert load_scenario('obs5').obstacles[-1].center[:2] == (-1.5, 3.5)
    for name in PAPER_SCENARIOS + PHYSICAL_TASKS:
        sc = load_scenario(name)
        ch = CollisionChecker(sc.obstacles, sc.bounds, 0.7)
        assert ch.point_free(sc.start) and ch.point_free(sc.goal), name
        assert sc.paper, name


def test_scenario_errors_and_round_trip(tmp_path):
    with pytest.raises(FileNotFoundError):
        load_scenario('s99')
    with pytest.raises(ValueError):
        Scenario.from_dict({'start': [0, 0, 0]})
    sc = load_scenario('s2')
    save_scenario(sc, tmp_path / 'x.yaml')
    assert load_scenario(tmp_path / 'x.yaml') == sc


def test_random_scenario_deterministic_and_valid():
    a, b, c = random_scenario(42), random_scenario(42), random_scenario(43)
    assert a == b and a != c
    for seed in range(40):
        sc = random_scenario(seed)
        assert 2 <= len(sc.obstacles) <= 8
        ch = CollisionChecker(sc.obstacles, sc.bounds, 0.7)
        assert ch.point_free(sc.start) and ch.point_free(sc.goal)
        assert math.dist(sc.start, sc.goal) >= 8.0
    assert len(random_scenario(1, n_obstacles=5).obstacles) == 5


def test_solvable_random_scenario_skips_seeds_without_a_path():
    # Seed 10_002 walls the workspace off at 0.7 m clearance (every planner fails it);
    # 10_003 admits a path. Both facts are checked here, not assumed.
    walled, open_ = random_scenario(10_002), random_scenario(10_003)
    assert not admits_path(walled) and admits_path(open_)
    sc = solvable_random_scenario(10_002)
    assert sc.seed == 10_003 and sc.obstacles == open_.obstacles and sc.start == open_.start
    assert SOLVABLE_MARK in sc.description and '10002..10002 skipped' in sc.description
    assert solvable_random_scenario(10_003).seed == 10_003
    # A wider margin closes the gap the 0.7 m one leaves: the check uses the clearance.
    assert not admits_path(open_, clearance=3.0)
    with pytest.raises(RuntimeError, match='no solvable scenario'):
        solvable_random_scenario(10_002, max_skip=0)
