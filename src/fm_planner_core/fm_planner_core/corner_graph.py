"""The one corner graph: inflated box corners, visibility between them, cost-to-go, paths.

Every search that bends a path only at the corners of the obstacles' clearance zones
uses this module: the ``visibility`` planner (exact shortest polyline), the
decoding masks of the small model's dialect (collision and guided modes)
(:mod:`fm_planner_llm.constrained`) and the refiner's detours
(:mod:`fm_planner_llm.refine`). The free-space tests are those of
:class:`~fm_planner_core.planners.planar.PlanarWorld`: in the horizontal plane,
obstacle ``j`` forbids the points closer than its *per-altitude* radius
``world.radius[j]`` (``sqrt(c^2 - dz^2)`` when the box misses the altitude interval by
dz), so boxes below or above the flight are respected the same way everywhere.

Corners: each clearance zone (a rounded rectangle in surface mode, a disc in centre
mode) is replaced by a *circumscribed* polygon (:func:`inflated_vertices`), so any
path along the polygon is valid; the shortest path among such polygons bends only at
their vertices. Edges are tested against the true zones, not the polygons.

Pure Python and numpy; nothing here imports rclpy.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from .geometry import Box
from .planners.planar import PlanarWorld

#: Outward offset added to the zone radius [m] so that polygon vertices and edges pass
#: the shared checker despite rounding.
EPSILON = 1e-6


def inflated_vertices(box: Box, clearance: float, arc_segments: int = 1,
                      mode: str = 'surface') -> list[tuple[float, float]]:
    """Vertices (x, y) [m] of the polygon circumscribing ``box``'s clearance zone.

    Vertex ordering (fixed: the small model's training labels and its dialect's
    ``v<j>`` words use it): counter-clockwise, starting at the (+x, -y) corner. In
    surface mode every corner contributes ``k + 1`` vertices, corners in the order
    (+x, -y), (+x, +y), (-x, +y), (-x, -y); for k = 1 the eight vertices are, relative
    to the box centre with half sizes (hx, hy) and t = c tan(22.5 deg)::

        0 (hx + t, -hy - c)   1 (hx + c, -hy - t)   2 (hx + c,  hy + t)   3 (hx + t,  hy + c)
        4 (-hx - t, hy + c)   5 (-hx - c, hy + t)   6 (-hx - c, -hy - t)  7 (-hx - t, -hy - c)

    In centre mode the zone is a disc, replaced by the regular ``4 (k + 1)``-gon with
    vertex j at angle ``-pi/2 + (j + 0.5) * 2 pi / n`` (vertex 0 in the (+x, -y)
    quadrant), radius ``c / cos(pi / n)``.

    Args:
        box: the obstacle (its xy footprint is used).
        clearance: radius of the zone [m]; :data:`EPSILON` is *not* added here.
        arc_segments: k >= 1; surface mode: polygon edges per 90 deg arc (k = 1: the
            octagon), ``4 (k + 1)`` vertices; centre mode: a regular
            ``4 (k + 1)``-gon.
        mode: ``'surface'`` or ``'center'``.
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


def zone_corners(world: PlanarWorld, obstacles: Sequence[Box], arc_segments: int = 1,
                 mode: str = 'surface', margin: float = EPSILON,
                 only: Iterable[int] | None = None
                 ) -> tuple[list[tuple[float, float]], list[tuple[int, int]]]:
    """Polygon vertices of the zones ``world`` keeps, at their per-altitude radii.

    Args:
        world: the planar view (its ``owners`` and ``radius``).
        obstacles: the obstacles ``world`` was built from (``owners`` index them).
        arc_segments, mode: see :func:`inflated_vertices`.
        margin: added to each zone radius [m].
        only: restrict to these obstacle indices (into ``obstacles``).

    Returns:
        (points [m], ids) with ``ids[m] = (obstacle index, vertex index)``.
    """
    keep = None if only is None else set(int(i) for i in only)
    pts: list[tuple[float, float]] = []
    ids: list[tuple[int, int]] = []
    for z, i in enumerate(world.owners):
        if keep is not None and i not in keep:
            continue
        verts = inflated_vertices(obstacles[i], float(world.radius[z]) + margin,
                                  arc_segments, mode)
        pts += verts
        ids += [(i, v) for v in range(len(verts))]
    return pts, ids


@dataclass
class CornerGraph:
    """Planar nodes, which of them are free, and the free straight segments between them.

    Attributes:
        points: (N, 2) node positions [m].
        free: (N,) the node lies in free space (in bounds, outside every zone), or was
            declared free (a request's start and goal: validated elsewhere).
        visible: (N, N) symmetric: both nodes are free and the segment between them is
            free (:meth:`PlanarWorld.segments_free`).
        lengths: (N, N) planar distances between nodes [m].
    """

    points: np.ndarray
    free: np.ndarray
    visible: np.ndarray
    lengths: np.ndarray

    @classmethod
    def build(cls, world: PlanarWorld, points: Sequence[Sequence[float]],
              always_free: Iterable[int] = (), deadline=None, chunk: int = 4096,
              **extra) -> 'CornerGraph':
        """Visibility among ``points`` (only pairs of free nodes are tested).

        Args:
            world: the free-space tests.
            points: node positions (x, y) [m] (further components are ignored).
            always_free: nodes counted as free whatever the test says.
            deadline: a :class:`~fm_planner_core.planning.Deadline` polled per chunk.
            chunk: segments tested per vectorised call.
            extra: further fields of a subclass.
        """
        pts = np.asarray([p[:2] for p in points], dtype=float).reshape(-1, 2)
        n = len(pts)
        free = world.points_free(pts) if n else np.zeros(0, dtype=bool)
        for m in always_free:
            free[m] = True
        visible = np.zeros((n, n), dtype=bool)
        iu, ju = np.triu_indices(n, k=1)
        both = free[iu] & free[ju]
        iu, ju = iu[both], ju[both]
        for s in range(0, len(iu), chunk):
            if deadline is not None:
                deadline.check('corner visibility')
            a, b = iu[s:s + chunk], ju[s:s + chunk]
            visible[a, b] = world.segments_free(pts[a], pts[b])
        visible |= visible.T
        lengths = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
        return cls(points=pts, free=free, visible=visible, lengths=lengths, **extra)

    def cost_to_go(self, target: int, no_through: Iterable[int] = ()) -> np.ndarray:
        """Shortest free path length [m] from every node to ``target`` (Dijkstra; inf = none).

        ``no_through``: nodes that get a cost but never relay one (e.g. a start that
        is never a waypoint).
        """
        n = len(self.free)
        cost = np.full(n, np.inf)
        cost[target] = 0.0
        done = np.zeros(n, dtype=bool)
        relay = np.ones(n, dtype=bool)
        relay[list(no_through)] = False
        for _ in range(n):
            cand = np.where(done | ~np.isfinite(cost), np.inf, cost)
            u = int(np.argmin(cand))
            if not np.isfinite(cand[u]):
                break
            done[u] = True
            if not relay[u]:
                continue
            nb = self.visible[u] & ~done
            cost[nb] = np.minimum(cost[nb], cost[u] + self.lengths[u, nb])
        return cost

    def shortest_path(self, source: int, target: int) -> list[int] | None:
        """Node indices of a shortest free path source -> target (A*), or None."""
        h = self.lengths[:, target]  # straight-line heuristic: admissible, consistent
        n = len(self.free)
        dist = np.full(n, np.inf)
        prev = np.full(n, -1, dtype=int)
        dist[source] = 0.0
        heap = [(h[source], 0.0, source)]
        while heap:
            _, d_u, u = heapq.heappop(heap)
            if d_u > dist[u]:
                continue
            if u == target:
                break
            for v in np.flatnonzero(self.visible[u]):
                nd = d_u + self.lengths[u, v]
                if nd < dist[v] - 1e-12:
                    dist[v] = nd
                    prev[v] = u
                    heapq.heappush(heap, (nd + h[v], nd, int(v)))
        if not math.isfinite(dist[target]):
            return None
        order = [target]
        while order[-1] != source:
            order.append(int(prev[order[-1]]))
        return order[::-1]
