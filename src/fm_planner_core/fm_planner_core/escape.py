"""Escape from inside a clearance margin: the shortest straight move back to free space.

An obstacle seen late (cut off by the image border until the vehicle is close) can
leave the vehicle inside its clearance margin. No planner may start there (the start
is "in collision" at that clearance), and keeping the old path flies on towards the
obstacle. The safe response is to back away first: :func:`escape_point` looks along
``directions`` horizontal headings for the nearest point that has the full clearance
again, reached by a straight segment on which the vehicle never gets closer to any
obstacle than it is now. The planner then plans from that point and prepends the
escape segment.
"""

from __future__ import annotations

import math
from typing import Sequence

from .geometry import Bounds, Box, CollisionChecker

Point = tuple[float, float, float]

#: Margin [m] by which an escape point must exceed the clearance it restores (so the
#: plan that starts there is not refused by rounding).
MARGIN = 0.02


def escape_point(start: Sequence[float], obstacles: Sequence[Box], clearance: float,
                 bounds: Bounds | None = None, mode: str = 'surface',
                 goal: Sequence[float] | None = None, max_distance: float = 2.0,
                 step: float = 0.05, directions: int = 16) -> Point | None:
    """Nearest horizontal escape from inside the margin, or None when there is none.

    Args:
        start: the vehicle position [m].
        obstacles: the obstacle set.
        clearance: the clearance to restore [m] (same definition as the checker's).
        bounds: the workspace; escape points stay inside it.
        mode: the checker's clearance mode ('surface' or 'center').
        goal: when given, ties between equally short escapes go towards the goal.
        max_distance: longest escape considered [m].
        step: distance resolution along each heading [m].
        directions: headings tried, evenly spaced.

    Returns:
        ``start`` itself when it already has the clearance; the escape point; or None
        when the vehicle touches an obstacle or no heading reaches free space within
        ``max_distance`` without getting closer to an obstacle on the way.
    """
    p0 = tuple(float(v) for v in start)
    if not all(math.isfinite(v) for v in p0):
        return None
    bare = CollisionChecker(obstacles, bounds, 0.0, mode)
    have = bare.point_clearance(p0)
    if have >= clearance:
        return p0
    if have <= 0.0:
        return None
    # On the escape segment the vehicle may not come closer than it is now.
    along = CollisionChecker(obstacles, bounds, max(0.0, have - 1e-3), mode)
    best: tuple[float, float, Point] | None = None
    n_steps = max(1, int(math.ceil(max_distance / step)))
    for k in range(int(directions)):
        a = 2.0 * math.pi * k / int(directions)
        ux, uy = math.cos(a), math.sin(a)
        for s in range(1, n_steps + 1):
            d = s * step
            if best is not None and d > best[0]:
                break
            p = (p0[0] + d * ux, p0[1] + d * uy, p0[2])
            if bounds is not None and not bounds.contains(p):
                break
            if bare.point_clearance(p) < clearance + MARGIN:
                continue
            if not along.segment_free(p0, p):
                break  # this heading brings the vehicle closer: never further along it
            to_goal = math.dist(p, goal) if goal is not None else 0.0
            if best is None or (d, to_goal) < best[:2]:
                best = (d, to_goal, p)
            break
    return None if best is None else best[2]
