"""Exact shortest polyline around inflated obstacles: the reference planner (id ``visibility``).

The vehicle centre must stay ``clearance`` [m] away from every box (surface mode) or
box centre (centre mode). In a horizontal plane that forbidden zone is a rounded
rectangle (surface) or a disc (centre). Each zone is replaced by a *circumscribed*
polygon, so any path along the polygon is valid; the shortest path among such
polygons runs from start to goal through polygon vertices (a visibility graph),
found here with Dijkstra. Edges are checked against the true zones, not the
polygons, so the polygons only choose where a path may bend.

Optimality: with ``arc_segments = k`` the path is the exact shortest path among the
circumscribed polygons. Against the true rounded zones it can be longer: wrapping a
quarter turn of a corner costs ``c [4 tan(pi/(8k)) + 2 (k - 1) tan(pi/(4k))]`` along
the polygon instead of the arc's ``c pi / 2``, i.e. for k = 1 at most
``(4 tan(22.5 deg) - pi/2) c ~= 0.086 c`` per quarter turn (6 cm at c = 0.7 m),
shrinking quadratically with k.

Vertex ordering (fixed, used by training-data labels): :func:`inflated_vertices`
lists the vertices counter-clockwise, starting at the (+x, -y) corner. In surface
mode every corner contributes ``k + 1`` vertices, corners in the order (+x, -y),
(+x, +y), (-x, +y), (-x, -y); for k = 1 the eight vertices are, relative to the box
centre with half sizes (hx, hy) and t = c tan(22.5 deg)::

    0 (hx + t, -hy - c)   1 (hx + c, -hy - t)   2 (hx + c,  hy + t)   3 (hx + t,  hy + c)
    4 (-hx - t, hy + c)   5 (-hx - c, hy + t)   6 (-hx - c, -hy - t)  7 (-hx - t, -hy - c)

In centre mode the zone is a disc, replaced by the regular ``4 (k + 1)``-gon with
vertex j at angle ``-pi/2 + (j + 0.5) * 2 pi / n`` (vertex 0 in the (+x, -y)
quadrant), radius ``c / cos(pi / n)``.

3D: the path lies in the plane of the start (linear in z when the goal's altitude
differs). A box whose z-range misses the altitude interval [z_start, z_goal] by dz
blocks a disc of radius ``sqrt(c^2 - dz^2)`` in that plane (nothing when dz >= c);
this is conservative over the whole interval. The result is re-checked in 3D.
"""

from __future__ import annotations

import heapq
import math
from typing import Sequence

import numpy as np

from ..params import ParamSpec
from ..geometry import Box
from ..planning import (Deadline, ErrorCode, Planner, PlanningError, PlanningProblem,
                        PlanResult)
from .planar import PlanarWorld

#: Outward offset added to the clearance [m] so that polygon vertices and edges pass
#: the shared checker despite rounding.
EPSILON = 1e-6


def inflated_vertices(box: Box, clearance: float, arc_segments: int = 1,
                      mode: str = 'surface') -> list[tuple[float, float]]:
    """Vertices (x, y) [m] of the polygon circumscribing ``box``'s clearance zone.

    Args:
        box: the obstacle (its xy footprint is used).
        clearance: radius of the zone [m]; :data:`EPSILON` is *not* added here
            (the planner adds it).
        arc_segments: k >= 1; surface mode: polygon edges per 90 deg arc (k = 1: the
            octagon), ``4 (k + 1)`` vertices; centre mode: a regular
            ``4 (k + 1)``-gon.
        mode: ``'surface'`` or ``'center'``.

    Returns:
        Vertices counter-clockwise from the (+x, -y) corner (see the module docstring).
    """
    k = int(arc_segments)
    if k < 1:
        raise ValueError(f'arc_segments must be >= 1, got {arc_segments}')
    c = float(clearance)
    cx, cy = float(box.center[0]), float(box.center[1])
    if mode == 'center':
        n = 4 * (k + 1)
        r = c / math.cos(math.pi / n)
        return [(cx + r * math.cos(a), cy + r * math.sin(a))
                for a in (-math.pi / 2 + (j + 0.5) * 2 * math.pi / n for j in range(n))]
    if mode != 'surface':
        raise ValueError(f"mode must be 'surface' or 'center', got {mode!r}")
    hx, hy = 0.5 * float(box.size[0]), 0.5 * float(box.size[1])
    # Tangent directions around one corner, from the start of its 90 deg arc: the flat
    # side (0), k chamfers at (j + 0.5) * 90/k deg, the next flat side (90 deg). Each
    # vertex is the intersection of two consecutive tangents of the circle of radius c.
    tang = [0.0] + [(j + 0.5) * (math.pi / 2) / k for j in range(k)] + [math.pi / 2]
    local = []
    for a0, a1 in zip(tang[:-1], tang[1:]):
        mid, half = 0.5 * (a0 + a1), 0.5 * (a1 - a0)
        r = c / math.cos(half)
        local.append((r * math.cos(mid), r * math.sin(mid)))
    out = []
    # (corner sign x, corner sign y, start angle of its arc) in CCW order.
    for sx, sy, a_start in ((1, -1, -math.pi / 2), (1, 1, 0.0),
                            (-1, 1, math.pi / 2), (-1, -1, math.pi)):
        ca, sa = math.cos(a_start), math.sin(a_start)
        for lx, ly in local:
            out.append((cx + sx * hx + ca * lx - sa * ly, cy + sy * hy + sa * lx + ca * ly))
    return out


class VisibilityPlanner(Planner):
    """Shortest path through the vertices of circumscribed clearance polygons.

    Parameters (keyword arguments):
        arc_segments (int, default 1): polygon edges per 90 deg of a rounded corner
            (surface mode) / per quadrant of a disc (centre mode); 1 = octagons.
        max_arc_segments (int, default 8): when no path exists with ``arc_segments``,
            retry with twice as many, up to this many. A narrow gap between two
            zones can be passable although every coarse polygon vertex in it lies in
            the neighbour's zone; finer polygons hug the zones and find it. Set it to
            ``arc_segments`` to never refine (fixed vertex ids).
            ``info['arc_segments']`` says which resolution produced the path.

    ``result.info['vertex_ids']`` holds ``(obstacle_index, vertex_index)`` for each
    interior waypoint (indices into ``problem.obstacles`` and into
    :func:`inflated_vertices`).
    """

    id = 'visibility'
    param_schema = (
        ParamSpec('arc_segments', 1, 'polygon edges per 90 deg of a rounded corner '
                  '(1 = octagon)', 1, 32),
        ParamSpec('max_arc_segments', 8, 'refine the polygons (x2) up to this when no path '
                  'is found (narrow gaps)', 1, 64),
    )

    def __init__(self, arc_segments: int = 1, max_arc_segments: int = 8, **params):
        super().__init__(arc_segments=arc_segments, max_arc_segments=max_arc_segments,
                         **params)
        if int(arc_segments) < 1:
            raise ValueError(f'arc_segments must be >= 1, got {arc_segments}')
        self.arc_segments = int(arc_segments)
        self.max_arc_segments = max(int(max_arc_segments), self.arc_segments)

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        k = self.arc_segments
        while True:
            try:
                return self._plan_k(problem, deadline, k)
            except PlanningError as exc:
                if exc.code != ErrorCode.NO_VALID_PATH or 2 * k > self.max_arc_segments:
                    raise
                k *= 2

    def _plan_k(self, problem: PlanningProblem, deadline: Deadline, k: int) -> PlanResult:
        start = np.asarray(problem.start, dtype=float)
        goal = np.asarray(problem.goal, dtype=float)
        world = PlanarWorld(problem)
        free_edges = world.segments_free

        # Nodes: 0 = start, 1 = goal, then free polygon vertices.
        nodes = [start[:2], goal[:2]]
        ids: list[tuple[int, int] | None] = [None, None]
        for j, i in enumerate(world.owners):
            verts = inflated_vertices(problem.obstacles[i], world.radius[j] + EPSILON,
                                      k, problem.mode)
            for v_idx, (x, y) in enumerate(verts):
                nodes.append(np.array((x, y)))
                ids.append((i, v_idx))
        deadline.check('visibility graph')
        pts = np.asarray(nodes)
        # Drop vertices outside the bounds or inside another obstacle's zone.
        ok = world.points_free(pts)
        ok[:2] = True
        keep = np.flatnonzero(ok)
        pts = pts[keep]
        ids = [ids[m] for m in keep]
        n = len(pts)

        # Straight line first: the common easy case.
        if free_edges(pts[0:1], pts[1:2])[0]:
            return self._result(world, problem, [start, goal], [], 0, k)

        iu, ju = np.triu_indices(n, k=1)
        visible = np.zeros(len(iu), dtype=bool)
        chunk = 4096
        for s in range(0, len(iu), chunk):
            deadline.check('visibility graph')
            visible[s:s + chunk] = free_edges(pts[iu[s:s + chunk]], pts[ju[s:s + chunk]])
        adj: list[list[tuple[int, float]]] = [[] for _ in range(n)]
        w = np.linalg.norm(pts[iu] - pts[ju], axis=1)
        for a_, b_, w_ in zip(iu[visible], ju[visible], w[visible]):
            adj[a_].append((int(b_), float(w_)))
            adj[b_].append((int(a_), float(w_)))

        # A* with the straight-line heuristic (admissible, consistent).
        gpt = pts[1]
        h = np.linalg.norm(pts - gpt, axis=1)
        dist = np.full(n, np.inf)
        prev = np.full(n, -1, dtype=int)
        dist[0] = 0.0
        heap = [(h[0], 0.0, 0)]
        while heap:
            _, d_u, u = heapq.heappop(heap)
            if d_u > dist[u]:
                continue
            if u == 1:
                break
            for v, wv in adj[u]:
                nd = d_u + wv
                if nd < dist[v] - 1e-12:
                    dist[v] = nd
                    prev[v] = u
                    heapq.heappush(heap, (nd + h[v], nd, v))
        if not math.isfinite(dist[1]):
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'goal is not reachable around the inflated obstacles '
                                f'(polygons with {k} edge(s) per quarter turn)')
        order = [1]
        while order[-1] != 0:
            order.append(int(prev[order[-1]]))
        order.reverse()
        interior = order[1:-1]
        return self._result(world, problem, [start] + [pts[m] for m in interior] + [goal],
                            [ids[m] for m in interior], len(pts), k)

    def _result(self, world: PlanarWorld, problem: PlanningProblem,
                pts2d: Sequence[np.ndarray], vertex_ids: list, n_nodes: int,
                k: int) -> PlanResult:
        return PlanResult(waypoints=world.lift(pts2d, problem.start, problem.goal),
                          planner_id=self.id,
                          info={'vertex_ids': [tuple(v) for v in vertex_ids],
                                'graph_nodes': n_nodes,
                                'arc_segments': k})
