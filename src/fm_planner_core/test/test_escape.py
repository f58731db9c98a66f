"""Escape from inside a clearance margin (pure)."""

import math

import pytest

from fm_planner_core.escape import MARGIN, escape_point
from fm_planner_core.geometry import Bounds, Box, CollisionChecker

BOX = Box((0.0, 0.0, 0.6), (0.5, 0.5, 1.2), id='b')
BOUNDS = Bounds(-3.0, 3.0, -8.0, 8.0, 0.0, 3.0)


def clearance(p, boxes=(BOX,)):
    return CollisionChecker(boxes, BOUNDS, 0.0).point_clearance(p)


def test_backs_straight_away_from_a_single_box():
    start = (0.0, 0.55, 1.0)  # 0.30 m north of the box's north face
    esc = escape_point(start, [BOX], 0.7, BOUNDS)
    assert esc is not None
    assert clearance(esc) >= 0.7 + MARGIN - 1e-9
    # The shortest escape is straight north: 0.42 m (to 0.72 m clearance), at this altitude.
    assert esc[2] == start[2]
    assert math.dist(start, esc) == pytest.approx(0.45, abs=0.051)
    assert esc[1] > start[1] and abs(esc[0]) < 1e-9
    # never closer than at the start on the way
    seg = CollisionChecker([BOX], BOUNDS, 0.0).segment_clearance(start, esc)
    assert seg >= clearance(start) - 1e-3


def test_already_free_returns_the_start_and_touching_returns_none():
    assert escape_point((0.0, 2.0, 1.0), [BOX], 0.7, BOUNDS) == (0.0, 2.0, 1.0)
    assert escape_point((0.0, 0.25, 1.0), [BOX], 0.7, BOUNDS) is None  # on the face
    assert escape_point((math.nan, 1.0, 1.0), [BOX], 0.7, BOUNDS) is None


def test_wall_and_bounds_are_respected():
    # Box against the east wall; the vehicle between box and a second box: the only way
    # out is along the gap, inside the bounds.
    a = Box((2.5, 0.0, 0.6), (1.0, 1.0, 1.2), id='a')
    start = (1.7, 0.0, 1.0)  # 0.3 m west of box a
    esc = escape_point(start, [a], 0.7, BOUNDS, goal=(0.0, -5.0, 1.0))
    assert esc is not None and BOUNDS.contains(esc) and clearance(esc, [a]) >= 0.7
    assert esc[0] < start[0]


def test_no_escape_in_a_pocket():
    # Boxes on three sides and the wall: every heading gets closer to something first.
    boxes = [Box((0.0, 0.9, 0.6), (1.0, 1.0, 1.2), id='n'),
             Box((0.0, -0.9, 0.6), (1.0, 1.0, 1.2), id='s'),
             Box((-0.9, 0.0, 0.6), (1.0, 1.0, 1.2), id='w'),
             Box((0.9, 0.0, 0.6), (1.0, 1.0, 1.2), id='e')]
    assert escape_point((0.0, 0.0, 1.0), boxes, 0.7, BOUNDS) is None


def test_goal_breaks_ties_between_equal_escapes():
    start = (0.0, 0.0, 2.0)
    b = Box((0.0, 0.0, 0.5), (0.5, 0.5, 1.0), id='low')  # the vehicle is 1.0 m above it
    # 1.0 m above the box top: clearance 1.0 m, need 1.5 m: every heading ties
    east = escape_point(start, [b], 1.5, BOUNDS, goal=(3.0, 0.0, 2.0))
    west = escape_point(start, [b], 1.5, BOUNDS, goal=(-3.0, 0.0, 2.0))
    assert east is not None and west is not None
    assert east[0] > 0.5 and west[0] < -0.5
