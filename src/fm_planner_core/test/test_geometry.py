"""Geometry: distances against hand-computed cases, the checker, interpolation, simplify."""

import math

import numpy as np
import pytest

from fm_planner_core.geometry import (Bounds, Box, CollisionChecker, interpolate, path_length,
                                      point_box_distance, point_segment_distance,
                                      segment_box_distance, simplify)

UNIT = Box((0.0, 0.0, 0.0), (2.0, 2.0, 2.0), id='u')   # spans [-1, 1]^3


@pytest.mark.parametrize('p,d', [
    ((0, 0, 0), 0.0),                 # inside
    ((1, 0, 0), 0.0),                 # on a face
    ((3, 0, 0), 2.0),                 # face
    ((2, 2, 0), math.sqrt(2)),        # edge
    ((2, 2, 2), math.sqrt(3)),        # corner
    ((-1.5, 0.3, 4), math.hypot(0.5, 3)),
])
def test_point_box_distance(p, d):
    assert point_box_distance(p, UNIT) == pytest.approx(d, abs=1e-12)


@pytest.mark.parametrize('a,b,d', [
    ((3, -5, 0), (3, 5, 0), 2.0),              # parallel to a face
    ((-5, 0, 0), (5, 0, 0), 0.0),              # straight through
    ((3, 3, 0), (4, 4, 0), 2 * math.sqrt(2)),  # pointing away from an edge: endpoint
    ((0, 3, 0), (3, 0, 0), math.sqrt(2) / 2),  # diagonal past the edge x=y=1: (3/sqrt2) - sqrt2
    ((2, 2, -5), (2, 2, 5), math.sqrt(2)),     # parallel to the z edge
    ((2, 2, 2), (2, 2, 2), math.sqrt(3)),      # degenerate segment = point
    ((1, 5, 0), (1, -5, 0), 0.0),              # grazing a face
    ((5, 5, 5), (3, 3, 3), 2 * math.sqrt(3)),  # beyond a corner
])
def test_segment_box_distance_hand_cases(a, b, d):
    assert segment_box_distance(a, b, UNIT) == pytest.approx(d, abs=1e-9)
    assert segment_box_distance(b, a, UNIT) == pytest.approx(d, abs=1e-9)


def test_segment_box_distance_against_dense_sampling():
    rng = np.random.default_rng(0)
    box = Box((0.3, -0.2, 0.5), (1.0, 2.0, 0.5))
    for _ in range(200):
        a, b = rng.uniform(-3, 3, 3), rng.uniform(-3, 3, 3)
        t = np.linspace(0, 1, 4001)
        sampled = min(point_box_distance(a + ti * (b - a), box) for ti in t[::10])
        exact = segment_box_distance(a, b, box)
        assert exact <= sampled + 1e-12
        assert sampled - exact < 0.02  # sampling at 1/400 of the length


def test_point_segment_distance():
    assert point_segment_distance((0, 1, 0), (-1, 0, 0), (1, 0, 0)) == pytest.approx(1.0)
    assert point_segment_distance((3, 0, 0), (-1, 0, 0), (1, 0, 0)) == pytest.approx(2.0)
    assert point_segment_distance((1, 1, 1), (0, 0, 0), (0, 0, 0)) == pytest.approx(math.sqrt(3))


def test_box_validation():
    for bad in (dict(center=(0, 0, math.nan)), dict(center=(0, 0, 0), size=(1, 0, 1)),
                dict(center=(0, 0), size=(1, 1, 1))):
        with pytest.raises(ValueError):
            Box(**bad)
    b = Box.from_dict({'center': [1, 2, 3], 'size': 2})
    assert b.size == (2.0, 2.0, 2.0) and Box.from_dict(b.to_dict()) == b


def test_bounds():
    b = Bounds()
    assert b.contains((3, 8, 3)) and not b.contains((3.01, 0, 1))
    with pytest.raises(ValueError):
        Bounds(1, 0)
    with pytest.raises(ValueError):
        Bounds(xmin=math.nan)
    assert Bounds.from_dict(b.to_dict()) == b


def test_bounds_margin_and_shrunk():
    b = Bounds()
    assert b.contains((2.8, 7.8, 0.2), margin=0.2)
    assert not b.contains((2.81, 0, 1), margin=0.2) and not b.contains((0, 0, 0.19), margin=0.2)
    lo, hi = b.shrunk(0.2)
    assert np.allclose(lo, (-2.8, -7.8, 0.2)) and np.allclose(hi, (2.8, 7.8, 2.8))
    assert b.margin((0, 0, 0.15)) == pytest.approx(0.15)
    assert b.margin((2.9, 0, 1.5)) == pytest.approx(0.1)
    assert b.margin((0, 9.0, 1.0)) == pytest.approx(-1.0)


def test_checker_keeps_the_body_clearance_from_every_face():
    """Floor, ceiling and walls: the centre must stay bounds_clearance inside (default
    the 0.2 m body radius, defined once in geometry)."""
    from fm_planner_core.geometry import DEFAULT_BOUNDS_CLEARANCE, VEHICLE_RADIUS
    from fm_planner_core.planning import PlanningProblem
    assert DEFAULT_BOUNDS_CLEARANCE == VEHICLE_RADIUS == 0.2
    ch = CollisionChecker([], Bounds())
    assert ch.bounds_clearance == DEFAULT_BOUNDS_CLEARANCE
    assert PlanningProblem((0, 0, 1), (0, 1, 1)).checker().bounds_clearance == 0.2
    for p in ((0, 0, 0.0), (0, 0, 0.19), (0, 0, 2.81), (2.81, 0, 1), (0, -7.9, 1),
              (3.0, 8.0, 0.5)):
        assert not ch.point_free(p), p
        assert ch.first_violation([(0, 0, 1), p]).kind == 'out_of_bounds'
    for p in ((0, 0, 0.2), (0, 0, 2.8), (2.8, 7.8, 0.2), (-2.8, -7.8, 2.8)):
        assert ch.point_free(p), p
    assert ch.segment_free((2.8, 7.8, 0.2), (-2.8, -7.8, 2.8))
    assert not ch.segment_free((0, 0, 1), (0, 0, 0.1))
    bare = CollisionChecker([], Bounds(), bounds_clearance=0.0)  # the old, centre-only rule
    assert bare.point_free((3.0, 8.0, 0.0))
    with pytest.raises(ValueError):
        CollisionChecker([], Bounds(), bounds_clearance=-0.1)
    with pytest.raises(ValueError):
        CollisionChecker([], Bounds(), bounds_clearance=math.inf)
    unbounded = CollisionChecker([], None)
    assert unbounded.point_free((100.0, 0, -5.0))


def test_checker_surface_and_center_modes():
    box = Box((0, 0, 0.5), (1, 1, 1), id='b')
    surf = CollisionChecker([box], Bounds(), 0.7)
    assert surf.point_free((1.2, 0, 0.5)) and not surf.point_free((1.19, 0, 0.5))
    assert not surf.point_free((0.99, 0.99, 0.5))        # corner: 0.49*sqrt2 = 0.69 < 0.7
    assert surf.point_free((1.0, 1.0, 0.5))              # 0.5*sqrt2 = 0.707 >= 0.7
    cen = CollisionChecker([box], Bounds(), 1.2, mode='center')
    assert cen.point_free((1.2, 0, 0.5)) and not cen.point_free((0.8, 0.8, 0.5))
    with pytest.raises(ValueError):
        CollisionChecker([box], Bounds(), 0.7, mode='edge')
    with pytest.raises(ValueError):
        CollisionChecker([box], Bounds(), -1.0)


def test_checker_zero_clearance_still_blocks_boxes():
    # Regression: distance inside a box is 0, and 0 >= 0 used to count as free.
    box = Box((0, 0, 0.5), (1, 1, 1))
    ch = CollisionChecker([box], Bounds(), 0.0)
    assert not ch.point_free((0, 0, 0.5))
    assert not ch.segment_free((0, -3, 0.5), (0, 3, 0.5))
    assert ch.first_violation([(0, -3, 0.5), (0, 3, 0.5)]).kind == 'collision'
    assert ch.blocking_obstacle((0.1, 0, 0.5)) is box
    assert ch.segment_free((0.6, -3, 0.5), (0.6, 3, 0.5))


def test_first_violation_kinds():
    box = Box((0, 0, 0.5), (1, 1, 1), id='b')
    ch = CollisionChecker([box], Bounds(), 0.7)
    assert ch.first_violation([(0, 5, 0.5), (0, -5, 0.5)]).obstacle_id == 'b'
    v = ch.first_violation([(2, 5, 0.5), (2, -5, 0.5), (0, -5, 0.5), (0, 5, 0.5)])
    assert v.kind == 'collision' and v.segment == 2
    assert ch.first_violation([(0, 5, 0.5), (0, 9, 0.5)]).kind == 'out_of_bounds'
    assert ch.first_violation([(0, 5, 0.5), (math.nan, 4, 0.5)]).kind == 'non_finite'
    assert ch.first_violation([(2, 5, 0.5), (2, -5, 0.5)]) is None
    assert not ch.path_free([])
    assert ch.path_clearance([(2, 5, 0.5), (2, -5, 0.5)]) == pytest.approx(1.5)


def test_interpolate():
    path = [(0, 0, 0), (1, 0, 0), (1, 0, 0), (1, 2.2, 0)]
    out = interpolate(path, 0.5)
    assert out[0] == (0, 0, 0) and out[-1] == (1, 2.2, 0)
    assert (1.0, 0.0, 0.0) in out                       # waypoints are kept
    gaps = [math.dist(a, b) for a, b in zip(out, out[1:])]
    assert max(gaps) <= 0.5 + 1e-12 and min(gaps) > 0
    assert len(out) == 1 + 2 + 5                        # ceil(1/.5) + ceil(2.2/.5)
    assert path_length(out) == pytest.approx(path_length(path))
    assert interpolate([], 0.5) == []
    assert interpolate([(1, 1, 1)], 0.5) == [(1.0, 1.0, 1.0)]
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError):
            interpolate(path, bad)


def test_simplify_keeps_validity():
    box = Box((0, 0, 0.5), (1, 1, 1))
    ch = CollisionChecker([box], Bounds(), 0.7)
    path = [(0, 5, 0.5), (0, 3, 0.5), (2, 0, 0.5), (2, -1, 0.5), (0, -5, 0.5)]
    out = simplify(path, ch)
    assert out[0] == path[0] and out[-1] == path[-1] and len(out) < len(path)
    assert ch.path_free(out)


@pytest.mark.parametrize('mode', ['surface', 'center'])
def test_nearest_is_point_distances_minimum(mode):
    """The plain-float nearest obstacle (the simulator's judge, once per physics step)
    agrees with the vectorised distances, inside, outside and on a face."""
    rng = np.random.default_rng(3)
    boxes = [Box(tuple(rng.uniform(-4, 4, 3)), tuple(rng.uniform(0.3, 2.0, 3)), id=str(k))
             for k in range(7)]
    checker = CollisionChecker(boxes, mode=mode)
    points = list(rng.uniform(-6, 6, (300, 3))) + [boxes[2].center, boxes[4].hi]
    for p in points:
        d = checker.point_distances(p)
        i, dist = checker.nearest(p)
        assert dist == pytest.approx(d.min(), abs=1e-12)
        assert d[i] == pytest.approx(d.min(), abs=1e-12)
    assert CollisionChecker([]).nearest((0.0, 0.0, 0.0)) == (-1, math.inf)


def test_bounds_contains_margin_tolerance_and_nan():
    b = Bounds(-1.0, 1.0, -2.0, 2.0, 0.0, 3.0)
    assert b.contains((1.0, 2.0, 3.0)) and b.contains(np.array([0.0, 0.0, 0.0]))
    assert not b.contains((1.0 + 1e-6, 0.0, 1.0))
    assert b.contains((1.0 + 1e-6, 0.0, 1.0), tol=1e-5)
    assert not b.contains((0.95, 0.0, 1.0), margin=0.1)
    assert b.contains((0.85, 0.0, 1.0), margin=0.1)
    assert not b.contains((math.nan, 0.0, 1.0))
