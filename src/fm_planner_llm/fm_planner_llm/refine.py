"""Validator and refiner for model waypoints: pin, push out, detour, shortcut, re-check.

:func:`refine` turns a model's sparse waypoints into a path the shared
:class:`~fm_planner_core.geometry.CollisionChecker` accepts, or raises
``PlanningError(NO_VALID_PATH)``; it never returns a colliding path. Steps:

1. pin: start and goal become exactly the request's (a nearby first/last point is
   replaced, a distant one kept and the endpoint added); points are clipped into the
   workspace bounds;
2. push out: an interior waypoint inside an obstacle's clearance zone moves to the
   nearest point just outside it (repeated a few times; dropped if it stays inside);
3. detour: a segment that still passes too close to an obstacle gets a detour around
   that obstacle's corner(s): the shortest free chain of up to
   :data:`MAX_DETOUR_VERTICES` consecutive vertices of its clearance octagon
   (:func:`~fm_planner_core.planners.visibility.inflated_vertices`);
4. shortcut: waypoints whose neighbours see each other are dropped
   (:func:`~fm_planner_core.geometry.simplify`);
5. re-check, then interpolate at ``problem.step`` (paper: 0.5 m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from fm_planner_core.geometry import CollisionChecker, interpolate, path_length, simplify
from fm_planner_core.planning import ErrorCode, PlanningError, PlanningProblem

#: Extra distance beyond the clearance for pushed points and detour vertices [m].
MARGIN = 1e-3
#: A first/last waypoint closer than this to the start/goal replaces it [m].
PIN_TOLERANCE = 0.3
MAX_DETOUR_VERTICES = 4
MAX_ITERATIONS = 24


@dataclass
class RefineResult:
    """A checked path: ``waypoints`` (sparse) and ``path`` (interpolated) [m]."""

    waypoints: list[tuple[float, float, float]]
    path: list[tuple[float, float, float]]
    raw_valid: bool
    repaired: bool
    actions: list[str] = field(default_factory=list)

    @property
    def length(self) -> float:
        return path_length(self.path)


def with_endpoints(problem: PlanningProblem, waypoints: Sequence[Sequence[float]]
                   ) -> list[tuple[float, float, float]]:
    """``waypoints`` with the exact start/goal added where they are missing (no moving)."""
    pts = [tuple(float(v) for v in p) for p in waypoints]
    if not pts or math.dist(pts[0], problem.start) > 1e-9:
        pts.insert(0, tuple(problem.start))
    if math.dist(pts[-1], problem.goal) > 1e-9:
        pts.append(tuple(problem.goal))
    return pts


def raw_valid(problem: PlanningProblem, waypoints: Sequence[Sequence[float]],
              checker: CollisionChecker | None = None) -> bool:
    """Whether the model's own waypoints (start/goal added if missing) are collision-free."""
    checker = checker or problem.checker()
    try:
        return checker.path_free(with_endpoints(problem, waypoints))
    except (TypeError, ValueError):
        return False


def refine(problem: PlanningProblem, waypoints: Sequence[Sequence[float]],
           checker: CollisionChecker | None = None, shortcut: bool = True) -> RefineResult:
    """Repair ``waypoints`` into a collision-free path or raise NO_VALID_PATH."""
    checker = checker or problem.checker()
    actions: list[str] = []
    pts = []
    for p in waypoints:
        q = np.asarray(p, dtype=float).reshape(-1)
        if q.shape != (3,) or not np.all(np.isfinite(q)):
            actions.append('dropped a malformed point')
            continue
        pts.append(q)
    was_valid = raw_valid(problem, [tuple(p) for p in pts], checker) if pts else False
    if was_valid:
        out = with_endpoints(problem, [tuple(p) for p in pts])
        if shortcut:
            out = simplify(out, checker)
        return RefineResult(out, interpolate(out, problem.step), True, False, actions)

    start, goal = np.asarray(problem.start, float), np.asarray(problem.goal, float)
    if problem.bounds is not None:
        lo, hi = problem.bounds.lo, problem.bounds.hi
        clipped = [np.clip(p, lo, hi) for p in pts]
        if any(np.any(a != b) for a, b in zip(clipped, pts)):
            actions.append('clipped points into the bounds')
        pts = clipped
    # 1. pin the ends
    if pts and np.linalg.norm(pts[0] - start) <= PIN_TOLERANCE:
        pts[0] = start
    else:
        pts.insert(0, start)
    if len(pts) > 1 and np.linalg.norm(pts[-1] - goal) <= PIN_TOLERANCE:
        pts[-1] = goal
    else:
        pts.append(goal)
    pts = _dedupe(pts)
    # 2. push interior points out of clearance zones
    interior = []
    for p in pts[1:-1]:
        q = _push_out(p, checker, problem)
        if q is None:
            actions.append('dropped a waypoint stuck inside a clearance zone')
            continue
        if np.linalg.norm(q - p) > 0:
            actions.append('pushed a waypoint out of a clearance zone')
        interior.append(q)
    pts = _dedupe([start] + interior + [goal])
    # 3. detours around the corner of the blocking obstacle
    for _ in range(MAX_ITERATIONS):
        v = checker.first_violation([tuple(p) for p in pts])
        if v is None:
            break
        if v.kind != 'collision':
            raise PlanningError(ErrorCode.NO_VALID_PATH, f'cannot repair: {v}')
        i = v.segment
        j = _obstacle_index(checker, pts[i], pts[i + 1])
        chain = _detour(pts[i], pts[i + 1], j, checker, problem)
        if chain is None:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'cannot repair segment {i}: no free detour around '
                                f'obstacle {checker.obstacles[j].id!r}')
        actions.append(f'detour of {len(chain)} corner(s) around obstacle '
                       f'{checker.obstacles[j].id!r}')
        pts = pts[:i + 1] + chain + pts[i + 1:]
    out = [tuple(float(c) for c in p) for p in pts]
    violation = checker.first_violation(out)
    if violation is not None:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'refined path still collides: {violation}')
    if shortcut:
        out = simplify(out, checker)
    dense = interpolate(out, problem.step)
    violation = checker.first_violation(dense)
    if violation is not None:  # interpolation only adds collinear points: a guard
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'interpolated path collides: {violation}')
    return RefineResult(out, dense, False, True, actions)


def _dedupe(pts: list[np.ndarray]) -> list[np.ndarray]:
    out = [pts[0]]
    for p in pts[1:]:
        if np.linalg.norm(p - out[-1]) > 1e-9:
            out.append(p)
    if len(out) == 1:
        out.append(pts[-1])
    return out


def _push_out(p: np.ndarray, checker: CollisionChecker, problem: PlanningProblem,
              tries: int = 4) -> np.ndarray | None:
    """``p`` moved just outside every clearance zone it is in (planar push), or None."""
    c = checker.clearance + MARGIN
    q = p.copy()
    for _ in range(tries):
        if checker.point_free(q):
            return q
        box = checker.blocking_obstacle(q)
        if box is None:  # out of bounds only
            return None
        if checker.mode == 'center':
            lo = hi = np.asarray(box.center, float)
        else:
            lo, hi = box.lo, box.hi
        near = np.clip(q, lo, hi)
        d = q - near
        d[2] = 0.0 if lo[2] <= q[2] <= hi[2] else d[2]
        n = float(np.linalg.norm(d))
        if n > 1e-9:
            q = near + d / n * c
        else:  # inside the footprint: leave through the nearest side face
            pen = [q[0] - lo[0], hi[0] - q[0], q[1] - lo[1], hi[1] - q[1]]
            k = int(np.argmin(pen))
            q = q.copy()
            if k == 0:
                q[0] = lo[0] - c
            elif k == 1:
                q[0] = hi[0] + c
            elif k == 2:
                q[1] = lo[1] - c
            else:
                q[1] = hi[1] + c
        if problem.bounds is not None:
            q = np.clip(q, problem.bounds.lo, problem.bounds.hi)
    return q if checker.point_free(q) else None


def _obstacle_index(checker: CollisionChecker, a: np.ndarray, b: np.ndarray) -> int:
    return int(np.argmin(checker.segment_distances(a, b)))


def _detour(a: np.ndarray, b: np.ndarray, j: int, checker: CollisionChecker,
            problem: PlanningProblem) -> list[np.ndarray] | None:
    """Shortest free chain of consecutive octagon vertices of obstacle ``j`` from a to b.

    A chain that clears obstacle ``j`` but meets another is accepted as progress
    when no fully free chain exists (the caller's loop then repairs the rest).
    """
    from fm_planner_core.planners.visibility import inflated_vertices
    box = checker.obstacles[j]
    verts = inflated_vertices(box, checker.clearance + MARGIN, 1, checker.mode)
    n = len(verts)
    z = 0.5 * (a[2] + b[2])
    cand = [np.array((x, y, z)) for x, y in verts]
    free_v = [checker.point_free(tuple(v)) for v in cand]
    best, best_len = None, math.inf
    partial, partial_len = None, math.inf
    for s in range(n):
        for direction in (1, -1):
            chain = []
            for m in range(MAX_DETOUR_VERTICES):
                k = (s + direction * m) % n
                if not free_v[k]:
                    break
                chain.append(cand[k])
                seq = [a] + chain + [b]
                if not all(_clears(checker, p, q, j) for p, q in zip(seq[:-1], seq[1:])):
                    continue
                length = sum(float(np.linalg.norm(q - p)) for p, q in zip(seq[:-1], seq[1:]))
                if all(checker.segment_free(tuple(p), tuple(q))
                       for p, q in zip(seq[:-1], seq[1:])):
                    if length < best_len:
                        best, best_len = list(chain), length
                elif length < partial_len:
                    partial, partial_len = list(chain), length
                break
    return best if best is not None else partial


def _clears(checker: CollisionChecker, p: np.ndarray, q: np.ndarray, j: int) -> bool:
    """Whether segment p-q keeps the clearance from obstacle ``j`` (and the bounds)."""
    if not (checker.in_bounds(p) and checker.in_bounds(q)):
        return False
    return float(checker.segment_distances(p, q)[j]) >= checker.clearance
