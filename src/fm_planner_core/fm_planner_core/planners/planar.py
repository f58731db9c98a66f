"""Planar (xy) view of a planning problem, shared by the classical planners.

The classical planners search in the horizontal plane of the start (z varies
linearly along the path when the goal's altitude differs). In that plane, obstacle
``j`` forbids the points closer than ``radius[j]`` to its footprint rectangle
(surface mode) or its centre (centre mode, a degenerate rectangle), where
``radius[j] = sqrt(c^2 - dz^2)`` and dz is how far the box's z-range misses the
altitude interval [z_start, z_goal]; boxes with dz >= c (and dz > 0) are dropped. For boxes that
span the flight altitude (every shipped scenario) this is exactly the shared
:class:`~fm_planner_core.geometry.CollisionChecker`; otherwise it is conservative
over the whole altitude interval. Every returned path is re-checked in 3D by
:func:`~fm_planner_core.planning.run_planner` anyway.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..planning import PlanningProblem


def segments_rects_distance(a: np.ndarray, b: np.ndarray, lo: np.ndarray,
                            hi: np.ndarray) -> np.ndarray:
    """2D distances between segments a[i]-b[i] (shape (m, 2)) and rects lo[j]..hi[j].

    Returns shape (m, n). Exact: 0 when a segment meets a rectangle, otherwise the
    smallest vertex-to-other-shape distance (two disjoint convex sets in the plane are
    closest at a vertex of one of them).
    """
    m, n = a.shape[0], lo.shape[0]
    if m == 0 or n == 0:
        return np.full((m, n), np.inf)
    A = a[:, None, :]
    B = b[:, None, :]
    LO = lo[None, :, :]
    HI = hi[None, :, :]

    def pt_rect(p):
        d = np.maximum(np.maximum(LO - p, 0.0), p - HI)
        return np.sqrt(np.sum(d * d, axis=-1))

    best = np.minimum(pt_rect(A), pt_rect(B))
    d = B - A                                   # (m, 1, 2)
    dd = np.sum(d * d, axis=-1)                  # (m, 1)
    for corner in ((lo[:, 0], lo[:, 1]), (hi[:, 0], lo[:, 1]),
                   (hi[:, 0], hi[:, 1]), (lo[:, 0], hi[:, 1])):
        q = np.stack(corner, axis=-1)[None, :, :]  # (1, n, 2)
        with np.errstate(divide='ignore', invalid='ignore'):
            t = np.where(dd > 0.0, np.sum((q - A) * d, axis=-1) / dd, 0.0)
        t = np.clip(t, 0.0, 1.0)
        r = A + t[..., None] * d - q
        best = np.minimum(best, np.sqrt(np.sum(r * r, axis=-1)))
    # Intersection (Liang-Barsky slab clipping); touching counts as distance 0.
    t0 = np.zeros((m, n))
    t1 = np.ones((m, n))
    for ax in range(2):
        da = d[..., ax]
        pa = A[..., ax]
        with np.errstate(divide='ignore', invalid='ignore'):
            ta = (LO[..., ax] - pa) / da
            tb = (HI[..., ax] - pa) / da
        tmin = np.minimum(ta, tb)
        tmax = np.maximum(ta, tb)
        parallel = np.broadcast_to(da == 0.0, (m, n))
        inside = (pa >= LO[..., ax]) & (pa <= HI[..., ax])
        t0 = np.where(parallel, np.where(inside, t0, 2.0), np.maximum(t0, tmin))
        t1 = np.where(parallel, np.where(inside, t1, -1.0), np.minimum(t1, tmax))
    return np.where(t0 <= t1, 0.0, best)


def points_rects_distance(p: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """2D distances (m, n) from points p (m, 2) to rectangles lo[j]..hi[j]."""
    d = np.maximum(np.maximum(lo[None, :, :] - p[:, None, :], 0.0),
                   p[:, None, :] - hi[None, :, :])
    return np.sqrt(np.sum(d * d, axis=-1))


def segment_rect_distance(ax: float, ay: float, bx: float, by: float, lx: float,
                           ly: float, hx: float, hy: float) -> float:
    """Scalar 2D distance between segment a-b and rectangle [lx, hx] x [ly, hy]."""
    dx, dy = bx - ax, by - ay
    t0, t1 = 0.0, 1.0
    hit = True
    for p, d, lo, hi in ((ax, dx, lx, hx), (ay, dy, ly, hy)):
        if d == 0.0:
            if p < lo or p > hi:
                hit = False
                break
        else:
            ta, tb = (lo - p) / d, (hi - p) / d
            if ta > tb:
                ta, tb = tb, ta
            t0, t1 = max(t0, ta), min(t1, tb)
            if t0 > t1:
                hit = False
                break
    if hit:
        return 0.0

    def pt_rect(x, y):
        ex = lx - x if x < lx else (x - hx if x > hx else 0.0)
        ey = ly - y if y < ly else (y - hy if y > hy else 0.0)
        return math.hypot(ex, ey)

    best = min(pt_rect(ax, ay), pt_rect(bx, by))
    dd = dx * dx + dy * dy
    for qx, qy in ((lx, ly), (hx, ly), (hx, hy), (lx, hy)):
        t = 0.0 if dd == 0.0 else min(1.0, max(0.0, ((qx - ax) * dx + (qy - ay) * dy) / dd))
        best = min(best, math.hypot(ax + t * dx - qx, ay + t * dy - qy))
    return best


class PlanarWorld:
    """The obstacles of a problem as planar zones, with vectorised free-space tests.

    Attributes:
        lo, hi: footprint rectangles (n, 2) [m] (equal in centre mode).
        radius: planar clearance radius per obstacle (n,) [m].
        owners: index into ``problem.obstacles`` of each kept obstacle.
        bounds: (xmin, xmax, ymin, ymax) [m] where the vehicle centre may be: the
            problem's bounds shrunk by its ``bounds_clearance`` (the walls are obstacles
            too; floor and ceiling are the caller's, via the start and goal altitudes).
        z0, z1: start and goal altitude [m].
    """

    def __init__(self, problem: PlanningProblem,
                 z_range: tuple[float, float] | None = None):
        """``z_range``: the altitude interval [m] the radii must hold over (default: the
        start's and goal's altitudes; the refiner passes its path's z extent)."""
        c = float(problem.clearance)
        z0, z1 = float(problem.start[2]), float(problem.goal[2])
        zlo, zhi = (min(z0, z1), max(z0, z1)) if z_range is None else \
            (float(min(z_range)), float(max(z_range)))
        lo, hi, radius, owners = [], [], [], []
        for i, box in enumerate(problem.obstacles):
            if problem.mode == 'center':
                blo = bhi = np.asarray(box.center, dtype=float)
            else:
                blo, bhi = box.lo, box.hi
            dz = max(blo[2] - zhi, zlo - bhi[2], 0.0)
            if dz > 0.0 and dz >= c:
                continue
            lo.append(blo[:2])
            hi.append(bhi[:2])
            radius.append(math.sqrt(c * c - dz * dz))
            owners.append(i)
        self.lo = np.asarray(lo, dtype=float).reshape(-1, 2)
        self.hi = np.asarray(hi, dtype=float).reshape(-1, 2)
        self.radius = np.asarray(radius, dtype=float)
        self.owners = owners
        inner_lo, inner_hi = problem.bounds.shrunk(float(problem.bounds_clearance))
        self.bounds = (float(inner_lo[0]), float(inner_hi[0]),
                       float(inner_lo[1]), float(inner_hi[1]))
        self.z0, self.z1 = z0, z1
        self._rects = [(float(l[0]), float(l[1]), float(h[0]), float(h[1]), float(r))
                       for l, h, r in zip(self.lo, self.hi, self.radius)]

    def in_bounds(self, p: np.ndarray) -> np.ndarray:
        p = np.atleast_2d(p)
        x0, x1, y0, y1 = self.bounds
        return ((p[:, 0] >= x0 - 1e-9) & (p[:, 0] <= x1 + 1e-9)
                & (p[:, 1] >= y0 - 1e-9) & (p[:, 1] <= y1 + 1e-9))

    def points_free(self, p: np.ndarray, inflate: float = 0.0) -> np.ndarray:
        """Boolean (m,): in bounds and at least ``sqrt(r_j^2 + inflate^2)`` from zone j.

        ``inflate`` = half the longest move of a grid makes every straight move between
        two such points valid: for x on segment pq (length L) and any obstacle point k,
        Stewart's theorem gives |x-k|^2 >= min(|p-k|^2, |q-k|^2) - L^2/4.
        """
        p = np.atleast_2d(np.asarray(p, dtype=float))
        ok = self.in_bounds(p)
        if self.radius.size:
            need = np.sqrt(self.radius ** 2 + inflate ** 2)
            d = points_rects_distance(p, self.lo, self.hi)
            # Touching or inside is a collision even at zero clearance (as in the checker).
            ok &= np.all((d >= need[None, :]) & (d > 0.0), axis=1)
        return ok

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Boolean (m,): segments a[i]-b[i] in bounds and clear of every zone."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        ok = self.in_bounds(a) & self.in_bounds(b)
        if self.radius.size:
            d = segments_rects_distance(a, b, self.lo, self.hi)
            ok &= np.all((d >= self.radius[None, :]) & (d > 0.0), axis=1)
        return ok

    def segment_free(self, a, b) -> bool:
        """One segment (pure Python: ~10x faster than the vectorised form for one)."""
        ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
        x0, x1, y0, y1 = self.bounds
        for x, y in ((ax, ay), (bx, by)):
            if not (x0 - 1e-9 <= x <= x1 + 1e-9 and y0 - 1e-9 <= y <= y1 + 1e-9):
                return False
        for lx, ly, hx, hy, r in self._rects:
            # Bounding-box reject: farther than r on some axis -> cannot be too close.
            if (min(ax, bx) - hx > r or lx - max(ax, bx) > r
                    or min(ay, by) - hy > r or ly - max(ay, by) > r):
                continue
            d = segment_rect_distance(ax, ay, bx, by, lx, ly, hx, hy)
            if d < r or d <= 0.0:
                return False
        return True

    def segment_blockers(self, a, b) -> list[int]:
        """Obstacles whose zone the segment a-b enters (indices into the problem's
        obstacles), deepest first (smallest distance minus radius); [] when clear.
        Bounds are not tested."""
        ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
        hits = []
        for owner, (lx, ly, hx, hy, r) in zip(self.owners, self._rects):
            if (min(ax, bx) - hx > r or lx - max(ax, bx) > r
                    or min(ay, by) - hy > r or ly - max(ay, by) > r):
                continue
            d = segment_rect_distance(ax, ay, bx, by, lx, ly, hx, hy)
            if d < r or d <= 0.0:
                hits.append((d - r, owner))
        return [owner for _, owner in sorted(hits)]

    def radius_of(self, obstacle: int) -> float | None:
        """Planar radius [m] of obstacle ``obstacle`` (problem index); None if dropped."""
        try:
            return float(self.radius[self.owners.index(obstacle)])
        except ValueError:
            return None

    def lift(self, xy: Sequence[Sequence[float]], start, goal) -> list[tuple[float, float, float]]:
        """Planar polyline -> 3D waypoints, z linear in planar arc length, ends pinned."""
        pts = np.asarray([p[:2] for p in xy], dtype=float)
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        total = float(seg.sum())
        if total > 0.0:
            frac = np.concatenate([[0.0], np.cumsum(seg) / total])
        else:
            frac = np.linspace(0.0, 1.0, len(pts))
        out = [(float(x), float(y), float(self.z0 + (self.z1 - self.z0) * f))
               for (x, y), f in zip(pts, frac)]
        out[0] = tuple(float(v) for v in start)
        out[-1] = tuple(float(v) for v in goal)
        return out


def compress_collinear(pts: Sequence[Sequence[float]], tol: float = 1e-9) -> list:
    """Drop points that lie on the straight line between their neighbours (and repeats)."""
    out: list = []
    for p in pts:
        p = tuple(float(v) for v in p)
        if out and math.dist(out[-1], p) <= tol:
            continue
        while len(out) >= 2:
            a, b = np.asarray(out[-2]), np.asarray(out[-1])
            u, v = b - a, np.asarray(p) - b
            cross = u[0] * v[1] - u[1] * v[0]
            if abs(cross) <= tol * max(1.0, np.linalg.norm(u) * np.linalg.norm(v)) \
                    and float(u @ v) > 0.0:
                out.pop()
            else:
                break
        out.append(p)
    return out
