"""bench_px4's judgement of a flight (pure): deviation, contact, landing error."""

import math

import pytest

from fm_planner_core.scenarios import load_scenario
from fm_planner_exec.bench_px4 import flight_metrics, polyline_distance

PATH = [(0.0, 6.0, 0.5), (1.5, -1.5, 0.5), (1.5, -5.5, 0.5), (0.0, -7.0, 0.5)]


def _along(path, step=0.05, dx=0.0):
    out = []
    for a, b in zip(path, path[1:]):
        n = max(1, int(math.dist(a, b) / step))
        out += [tuple(a[i] + (b[i] - a[i]) * k / n + (dx if i == 0 else 0.0) for i in range(3))
                for k in range(n)]
    return out + [path[-1]]


def test_polyline_distance():
    assert polyline_distance((0.0, 0.0, 1.0), [(0, 0, 0), (1, 0, 0)]) == pytest.approx(1.0)
    assert polyline_distance((2.0, 0.0, 0.0), [(0, 0, 0), (1, 0, 0)]) == pytest.approx(1.0)


def test_a_flight_along_the_path_arrives_without_contact_and_lands_at_the_goal():
    sc = load_scenario('s1')
    pts = [(0.0, 6.0, 0.0)] + _along(PATH) + [(0.05, -7.0, 0.0)]
    track = [(0.1 * i, p) for i, p in enumerate(pts)]
    states = [(0.0, 'TAKEOFF'), (0.15, 'FOLLOWING'), (track[-2][0], 'LANDING')]
    m = flight_metrics(track, states, PATH, sc)
    assert m['arrived'] and not m['contact']
    assert m['max_deviation'] < 0.01
    assert m['landing_error'] == pytest.approx(0.05)
    # (the last leg passes 0.35 m from o2's corner (0.5, -6), centre to surface)
    assert m['min_clearance'] == pytest.approx(math.hypot(0.25, 0.25), abs=0.01)


def test_a_flight_offset_from_the_path_shows_its_deviation_and_a_contact():
    sc = load_scenario('s1')
    # 1.2 m to the west of the path: the first leg passes through box o1 (x -0.5..0.5).
    pts = _along(PATH, dx=-1.2)
    track = [(0.1 * i, p) for i, p in enumerate(pts)]
    m = flight_metrics(track, [(0.0, 'FOLLOWING')], PATH, sc)
    assert m['contact']
    assert m['max_deviation'] == pytest.approx(1.2, abs=0.3)
    assert m['min_clearance'] < 0.2             # the body (0.2 m) is in the box


def test_estimate_error_pairs_each_estimate_with_the_nearest_truth_while_airborne():
    from fm_planner_exec.bench_px4 import estimate_error
    from fm_planner_sim.px4_sitl import Truth
    truth = [Truth(t * 0.1, (t * 0.1, 0.0, 0.0 if t < 5 else 1.0), (0, 0, 0), (1, 0, 0, 0))
             for t in range(20)]
    # On the ground (t < 0.5 s) errors do not count; airborne ones are 0.1 and 0.3 m.
    est = [(0.2, (5.0, 0.0, 0.0)), (0.71, (0.7, 0.1, 1.0)), (1.49, (1.5, -0.3, 1.0))]
    e = estimate_error(est, truth)
    assert e['estimate_error_mean'] == pytest.approx(0.2)
    assert e['estimate_error_max'] == pytest.approx(0.3)
    assert math.isnan(estimate_error([], truth)['estimate_error_mean'])


def test_estimate_lag_finds_the_delay_of_a_late_estimate():
    from fm_planner_exec.bench_px4 import estimate_lag
    from fm_planner_sim.px4_sitl import Truth

    def pos(t):     # a wandering vehicle at 0.5 m
        return (0.3 * math.sin(0.8 * t), 0.2 * math.cos(1.3 * t), 0.5)
    truth = [Truth(0.01 * k, pos(0.01 * k), (0, 0, 0), (1, 0, 0, 0)) for k in range(1000)]
    for delay in (0.0, 0.12, 0.3):
        est = [(t, pos(t - delay)) for t in (0.6 + 0.033 * k for k in range(250))]
        assert estimate_lag(est, truth) == pytest.approx(delay, abs=0.011)
    # On the ground nothing counts.
    ground = [Truth(s.time, (s.position[0], s.position[1], 0.0), (0, 0, 0)) for s in truth]
    assert math.isnan(estimate_lag([(1.0, (0, 0, 0))] * 20, ground))


def test_variant_assignments_are_parsed_or_refused():
    from fm_planner_exec.bench_px4 import _assignments
    assert _assignments(['spin_threads=4', ' timesync = true']) == {
        'spin_threads': '4', 'timesync': 'true'}
    with pytest.raises(ValueError):
        _assignments(['spin_threads'])
