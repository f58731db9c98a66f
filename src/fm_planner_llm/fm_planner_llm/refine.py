"""Validator and refiner for model waypoints: pin, push out, detour, shortcut, re-check.

:func:`refine` turns a model's sparse waypoints into a path the shared
:class:`~fm_planner_core.geometry.CollisionChecker` accepts, or raises
``PlanningError(NO_VALID_PATH)``; it never returns a colliding path. Steps:

1. pin: start and goal become exactly the request's (a nearby first/last point is
   replaced, a distant one kept and the endpoint added); points are clipped into the
   workspace bounds shrunk by the checker's ``bounds_clearance`` (floor, ceiling and
   walls keep the body clearance too);
2. push out: an interior waypoint inside an obstacle's clearance zone moves to the
   nearest point just outside it (repeated a few times; dropped if it stays inside);
3. detour: a segment that still passes too close to an obstacle gets a detour around
   that obstacle's corner(s): the shortest free chain of up to
   :data:`MAX_DETOUR_VERTICES` consecutive vertices of its clearance octagon
   (:func:`~fm_planner_core.corner_graph.inflated_vertices`), else the shortest route
   through the corners of it and the obstacles whose zones touch it
   (:class:`~fm_planner_core.corner_graph.CornerGraph`);
4. shortcut: waypoints whose neighbours see each other are dropped;
5. re-check with the shared checker, then interpolate at ``problem.step`` (paper: 0.5 m).

A raw-valid answer is only shortcut and given the exact start and goal
(``repaired=False``); anything else goes through the steps above, is ``repaired=True``,
and every step that moved, added or dropped a model point is named in ``actions``.

The repair loop screens with the planar zones of
:class:`~fm_planner_core.planners.planar.PlanarWorld` (the classical planners' and the
corner graph's), with each obstacle's radius for the altitude extent of the path being
repaired: conservative, so a planar-free path is free in 3D; every result is accepted
only when the shared 3D checker passes it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from fm_planner_core.corner_graph import CornerGraph, inflated_vertices, zone_corners
from fm_planner_core.geometry import CollisionChecker, interpolate, path_length, simplify
from fm_planner_core.planning import (ErrorCode, PlanningError, PlanningProblem,
                                      with_endpoints)
from fm_planner_core.planners.planar import PlanarWorld

#: Extra distance beyond the clearance for pushed points and detour vertices [m].
MARGIN = 1e-3
#: A first/last waypoint closer than this to the start/goal replaces it [m].
PIN_TOLERANCE = 0.3
MAX_DETOUR_VERTICES = 4
MAX_ITERATIONS = 32
#: Obstacles a cluster detour may bend around.
MAX_CLUSTER = 4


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
            out = _checked_shortcut(out, _world(problem, checker, out), checker)
        return RefineResult(out, _dense(problem, out), True, False, actions)

    start, goal = np.asarray(problem.start, float), np.asarray(problem.goal, float)
    inner = _inner_bounds(checker)
    if inner is not None:
        clipped = [np.clip(p, *inner) for p in pts]
        if any(np.any(a != b) for a, b in zip(clipped, pts)):
            actions.append(f'clipped points to {checker.bounds_clearance:.2f} m inside '
                           'the bounds')
        pts = clipped
    # 1. pin the ends
    if pts and np.linalg.norm(pts[0] - start) <= PIN_TOLERANCE:
        if np.any(pts[0] != start):
            actions.append('moved the first waypoint onto the start')
        pts[0] = start
    else:
        pts.insert(0, start)
    if len(pts) > 1 and np.linalg.norm(pts[-1] - goal) <= PIN_TOLERANCE:
        if np.any(pts[-1] != goal):
            actions.append('moved the last waypoint onto the goal')
        pts[-1] = goal
    else:
        pts.append(goal)
    pts = _dedupe(pts)
    # 2. push interior points out of clearance zones
    interior = []
    for p in pts[1:-1]:
        q = _push_out(p, checker)
        if q is None:
            actions.append('dropped a waypoint stuck inside a clearance zone')
            continue
        if np.linalg.norm(q - p) > 0:
            actions.append('pushed a waypoint out of a clearance zone')
        interior.append(q)
    pts = _dedupe([start] + interior + [goal])
    # Detours and drops keep every z inside this extent, so its radii hold throughout.
    world = _world(problem, checker, pts)
    # 3. detours around the corner of the blocking obstacle
    for _ in range(MAX_ITERATIONS):
        hit = _first_collision(world, pts)
        if hit is None:
            break
        i, j = hit
        chain = _detour(pts[i], pts[i + 1], j, checker, world)
        if chain is None or not _chain_free(pts[i], chain, pts[i + 1], checker, world):
            chain = _cluster_detour(pts[i], pts[i + 1], j, checker, world) or chain
        if chain is None:
            # No corner route: give up the waypoint that makes this segment (the
            # model's, never start or goal) and let the next round re-route.
            drop = i + 1 if i + 1 < len(pts) - 1 else (i if i > 0 else None)
            if drop is None:
                raise PlanningError(ErrorCode.NO_VALID_PATH,
                                    f'cannot repair segment {i}: no free detour around '
                                    f'obstacle {checker.obstacles[j].id!r}')
            actions.append('dropped a waypoint without a free detour')
            pts = pts[:drop] + pts[drop + 1:]
            continue
        actions.append(f'detour of {len(chain)} corner(s) around obstacle '
                       f'{checker.obstacles[j].id!r}')
        pts = pts[:i + 1] + chain + pts[i + 1:]
    out = [tuple(float(c) for c in p) for p in pts]
    violation = checker.first_violation(out)
    if violation is not None:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'refined path still collides: {violation}')
    if shortcut:
        out = _checked_shortcut(out, world, checker)
    # Interpolation only adds points on checked segments (run_planner re-checks anyway).
    return RefineResult(out, _dense(problem, out), False, True, actions)


def _inner_bounds(checker: CollisionChecker) -> tuple[np.ndarray, np.ndarray] | None:
    """(lo, hi) [m] where the checker lets the vehicle centre be; None = unbounded."""
    if checker.bounds is None:
        return None
    return checker.bounds.shrunk(checker.bounds_clearance)


def _world(problem: PlanningProblem, checker: CollisionChecker, pts) -> PlanarWorld:
    """Planar zones of ``checker``'s obstacles, radii valid over the z extent of ``pts``."""
    view = problem.with_(obstacles=tuple(checker.obstacles), clearance=checker.clearance,
                         mode=checker.mode, bounds_clearance=checker.bounds_clearance,
                         **({} if checker.bounds is None else {'bounds': checker.bounds}))
    zs = [float(p[2]) for p in pts] or [float(problem.start[2])]
    return PlanarWorld(view, z_range=(min(zs), max(zs)))


def _checked_shortcut(pts: list, world: PlanarWorld, checker: CollisionChecker) -> list:
    """Planar-screened shortcut (the greedy :func:`simplify`), kept only if the shared
    checker agrees."""
    short = simplify(pts, world)
    if len(short) < len(pts) and checker.first_violation(short) is None:
        return short
    return [tuple(float(c) for c in p) for p in pts]


def _first_collision(world: PlanarWorld, pts) -> tuple[int, int] | None:
    """(segment, obstacle) of the first segment entering a zone (deepest zone), or None."""
    for i in range(len(pts) - 1):
        blockers = world.segment_blockers(pts[i], pts[i + 1])
        if blockers:
            return i, blockers[0]
    return None


def _segment_free(checker: CollisionChecker, world: PlanarWorld, p, q) -> bool:
    """Planar screen of one segment: both ends in the (3D) bounds, no zone entered."""
    return checker.in_bounds(p) and checker.in_bounds(q) and not world.segment_blockers(p, q)


def _dense(problem: PlanningProblem, pts: list) -> list[tuple[float, float, float]]:
    """Interpolated at ``problem.step``, with the exact start and goal at the ends."""
    dense = interpolate(pts, problem.step)
    dense[0], dense[-1] = tuple(problem.start), tuple(problem.goal)
    return dense


def _dedupe(pts: list[np.ndarray]) -> list[np.ndarray]:
    out = [pts[0]]
    for p in pts[1:]:
        if np.linalg.norm(p - out[-1]) > 1e-9:
            out.append(p)
    if len(out) == 1:
        out.append(pts[-1])
    return out


def _push_out(p: np.ndarray, checker: CollisionChecker,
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
        inner = _inner_bounds(checker)
        if inner is not None:
            q = np.clip(q, *inner)
    return q if checker.point_free(q) else None


def _detour(a: np.ndarray, b: np.ndarray, j: int, checker: CollisionChecker,
            world: PlanarWorld) -> list[np.ndarray] | None:
    """Shortest free chain of consecutive octagon vertices of obstacle ``j`` from a to b.

    The octagon is that of ``j``'s planar zone (its radius at this altitude). A chain
    that clears obstacle ``j`` but meets another is accepted as progress when no fully
    free chain exists (the caller's loop then repairs the rest).
    """
    box = checker.obstacles[j]
    verts = inflated_vertices(box, world.radius_of(j) + MARGIN, 1, checker.mode)
    n = len(verts)
    z = 0.5 * (a[2] + b[2])
    cand = [np.array((x, y, z)) for x, y in verts]
    free_v = [checker.point_free(tuple(v)) for v in cand]
    cache: dict = {}

    def seg(key, p, q):
        """(clears obstacle j, free of everything) for segment p-q, cached by key."""
        if key not in cache:
            inb = checker.in_bounds(p) and checker.in_bounds(q)
            blockers = world.segment_blockers(p, q)
            cache[key] = (inb and j not in blockers, inb and not blockers)
        return cache[key]

    best, best_len = None, math.inf
    partial, partial_len = None, math.inf
    for s in range(n):
        if not free_v[s] or not seg(('a', s), a, cand[s])[0]:
            continue
        for direction in (1, -1):
            chain = [s]
            for m in range(MAX_DETOUR_VERTICES):
                if m:
                    k = (s + direction * m) % n
                    prev = chain[-1]
                    if not free_v[k] or not seg(('e', min(prev, k), max(prev, k)),
                                                cand[prev], cand[k])[0]:
                        break
                    chain.append(k)
                last = chain[-1]
                clears_j, free = seg(('b', last), cand[last], b)
                if not clears_j:
                    continue
                pts = [a] + [cand[k] for k in chain] + [b]
                length = sum(float(np.linalg.norm(q - p)) for p, q in zip(pts[:-1], pts[1:]))
                all_free = seg(('a', s), a, cand[s])[1] and free and all(
                    seg(('e', min(p, q), max(p, q)), cand[p], cand[q])[1]
                    for p, q in zip(chain[:-1], chain[1:]))
                if all_free and length < best_len:
                    best, best_len = [cand[k] for k in chain], length
                elif not all_free and length < partial_len:
                    partial, partial_len = [cand[k] for k in chain], length
                break
    return best if best is not None else partial


def _chain_free(a, chain, b, checker: CollisionChecker, world: PlanarWorld) -> bool:
    seq = [a] + list(chain) + [b]
    return all(_segment_free(checker, world, p, q) for p, q in zip(seq[:-1], seq[1:]))


def _cluster_detour(a: np.ndarray, b: np.ndarray, j: int, checker: CollisionChecker,
                    world: PlanarWorld) -> list[np.ndarray] | None:
    """Shortest free route from a to b around obstacle ``j`` and the obstacles it touches.

    The cluster is ``j`` plus every obstacle whose planar zone overlaps a cluster
    member's (narrow gaps the vehicle cannot pass), up to :data:`MAX_CLUSTER`
    obstacles; the route bends only at their octagon corners (the core corner graph).
    """
    zone = {owner: z for z, owner in enumerate(world.owners)}
    cluster = [j]
    k = 0
    while k < len(cluster) and len(cluster) < MAX_CLUSTER:
        zk = zone[cluster[k]]
        (lx, ly), (hx, hy) = world.lo[zk], world.hi[zk]
        for m, zm in zone.items():
            if m in cluster:
                continue
            (mx0, my0), (mx1, my1) = world.lo[zm], world.hi[zm]
            gap = math.hypot(max(mx0 - hx, lx - mx1, 0.0), max(my0 - hy, ly - my1, 0.0))
            if gap < world.radius[zk] + world.radius[zm] and len(cluster) < MAX_CLUSTER:
                cluster.append(m)
        k += 1
    corners, _ = zone_corners(world, checker.obstacles, 1, checker.mode, margin=MARGIN,
                              only=cluster)
    graph = CornerGraph.build(world, [a[:2], b[:2]] + corners, always_free=(0, 1))
    route = graph.shortest_path(0, 1)
    if route is None:
        return None
    z = 0.5 * (a[2] + b[2])
    return [np.array((graph.points[u][0], graph.points[u][1], z)) for u in route[1:-1]]
