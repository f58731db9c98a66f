"""Box obstacles, workspace bounds and the one collision checker every package uses.

Geometry conventions (see docs/architecture.md, "Geometry"):

* Obstacles are axis-aligned boxes with an explicit full size [m].
* ``clearance`` [m] is the smallest allowed distance from any box *surface* to the
  vehicle *centre*; it already includes the vehicle radius
  (``clearance = vehicle_radius + safety_margin``).
* The paper's own rule ("1.2 m safety margin") is offered as ``mode="center"``:
  the vehicle centre must stay ``clearance`` away from each obstacle *centre*.
* The workspace envelope is an obstacle too: the vehicle centre must stay
  ``bounds_clearance`` [m] inside every face of the bounds (floor, ceiling, walls).

Everything here is plain numpy; nothing imports rclpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

Point = Sequence[float]

#: Surface clearance used for the paper scenarios [m]: 0.2 m vehicle radius + 0.5 m
#: margin. 1.0 m (or more) makes S1's goal unreachable, since the goal lies 1.0 m from
#: the face of the 1 m cube at (0, -5.5); 0.9 m closes the gap in S2.
DEFAULT_CLEARANCE = 0.7
#: Vehicle body radius [m] (QAV250).
VEHICLE_RADIUS = 0.2
#: How far [m] the vehicle centre must stay inside every face of the workspace bounds
#: (floor, ceiling, walls): the body radius only. Walls are known geometry, so the 0.5 m
#: detection margin of :data:`DEFAULT_CLEARANCE` does not apply; and the full 0.7 m
#: would make the paper scenarios infeasible (they fly at 0.5 m altitude, S2's goal is
#: 0.5 m from a wall). The one place this default is defined.
DEFAULT_BOUNDS_CLEARANCE = VEHICLE_RADIUS


@dataclass(frozen=True)
class Box:
    """Axis-aligned box obstacle.

    Attributes:
        center: box centre (x, y, z) [m].
        size: full extent (sx, sy, sz) [m].
        id: stable identifier (scenario index or tracker id).
        label: class label.
        confidence: detection confidence in [0, 1].
    """

    center: tuple[float, float, float]
    size: tuple[float, float, float] = (1.0, 1.0, 1.0)
    id: str = ''
    label: str = 'box'
    confidence: float = 1.0

    def __post_init__(self):
        c = tuple(float(v) for v in self.center)
        s = tuple(float(v) for v in self.size)
        if len(c) != 3 or len(s) != 3:
            raise ValueError('Box centre and size need three components')
        if not all(math.isfinite(v) for v in c + s):
            raise ValueError(f'Box {self.id!r} has a non-finite centre or size')
        if any(v <= 0.0 for v in s):
            raise ValueError(f'Box {self.id!r} needs a positive size, got {s}')
        object.__setattr__(self, 'center', c)
        object.__setattr__(self, 'size', s)

    @property
    def lo(self) -> np.ndarray:
        """Minimum corner [m]."""
        return np.asarray(self.center) - 0.5 * np.asarray(self.size)

    @property
    def hi(self) -> np.ndarray:
        """Maximum corner [m]."""
        return np.asarray(self.center) + 0.5 * np.asarray(self.size)

    def to_dict(self) -> dict:
        return {'id': self.id, 'label': self.label, 'confidence': self.confidence,
                'center': list(self.center), 'size': list(self.size)}

    @classmethod
    def from_dict(cls, d: dict) -> 'Box':
        size = d.get('size', (1.0, 1.0, 1.0))
        if isinstance(size, (int, float)):
            size = (size, size, size)
        return cls(center=tuple(d['center']), size=tuple(size), id=str(d.get('id', '')),
                   label=str(d.get('label', 'box')),
                   confidence=float(d.get('confidence', 1.0)))


@dataclass(frozen=True)
class Bounds:
    """Axis-aligned workspace the vehicle centre must stay in [m]."""

    xmin: float = -3.0
    xmax: float = 3.0
    ymin: float = -8.0
    ymax: float = 8.0
    zmin: float = 0.0
    zmax: float = 3.0

    def __post_init__(self):
        vals = (self.xmin, self.xmax, self.ymin, self.ymax, self.zmin, self.zmax)
        if not all(math.isfinite(v) for v in vals):
            raise ValueError('Bounds must be finite')
        if self.xmin >= self.xmax or self.ymin >= self.ymax or self.zmin > self.zmax:
            raise ValueError(f'Empty bounds {vals}')

    @property
    def lo(self) -> np.ndarray:
        return np.array([self.xmin, self.ymin, self.zmin])

    @property
    def hi(self) -> np.ndarray:
        return np.array([self.xmax, self.ymax, self.zmax])

    def contains(self, p: Point, tol: float = 1e-9, margin: float = 0.0) -> bool:
        """Whether point ``p`` lies at least ``margin`` [m] inside every face
        (inclusive, ``tol`` [m])."""
        # Plain floats: the simulator's judge asks once per physics step, and numpy's
        # per-call overhead was 12 % of a lockstep simulator's CPU.
        x, y, z = (float(v) for v in p)
        m = margin - tol
        return (self.xmin + m <= x <= self.xmax - m and self.ymin + m <= y <= self.ymax - m
                and self.zmin + m <= z <= self.zmax - m)

    def margin(self, p: Point) -> float:
        """How far [m] ``p`` lies inside the nearest face (negative outside)."""
        q = np.asarray(p, dtype=float)
        return float(min(np.min(q - self.lo), np.min(self.hi - q)))

    def shrunk(self, margin: float) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi) [m] of the box ``margin`` inside every face: where a vehicle centre
        may be. Empty on an axis (lo > hi) when the bounds are thinner than 2 margin."""
        return self.lo + margin, self.hi - margin

    def to_dict(self) -> dict:
        return {'x': [self.xmin, self.xmax], 'y': [self.ymin, self.ymax],
                'z': [self.zmin, self.zmax]}

    @classmethod
    def from_dict(cls, d: dict) -> 'Bounds':
        x, y = d.get('x', (-3.0, 3.0)), d.get('y', (-8.0, 8.0))
        z = d.get('z', (0.0, 3.0))
        return cls(float(x[0]), float(x[1]), float(y[0]), float(y[1]),
                   float(z[0]), float(z[1]))


def is_finite_point(p) -> bool:
    """True for a length-3 sequence of finite floats."""
    try:
        q = np.asarray(p, dtype=float)
    except (TypeError, ValueError):
        return False
    return q.shape == (3,) and bool(np.all(np.isfinite(q)))


def point_box_distance(p: Point, box: Box) -> float:
    """Euclidean distance from point ``p`` to the surface of ``box`` (0 inside) [m]."""
    q = np.asarray(p, dtype=float)
    d = np.maximum(np.maximum(box.lo - q, 0.0), q - box.hi)
    return float(np.linalg.norm(d))


def segment_box_distance(a: Point, b: Point, box: Box) -> float:
    """Exact smallest distance between segment ``a``-``b`` and ``box`` [m].

    The squared distance along the segment is piecewise quadratic in the segment
    parameter t, with breaks where a coordinate crosses a box face; each piece is
    minimised in closed form.
    """
    return float(_segment_boxes_distance(np.asarray(a, float), np.asarray(b, float),
                                         box.lo[None, :], box.hi[None, :])[0])


def _segment_boxes_distance(a: np.ndarray, b: np.ndarray, lo: np.ndarray,
                            hi: np.ndarray) -> np.ndarray:
    """Vectorised segment-to-box distances for boxes ``lo[i]``..``hi[i]`` (shape (n, 3))."""
    n = lo.shape[0]
    if n == 0:
        return np.zeros(0)
    d = b - a
    # Breakpoints: t where a + t d crosses lo or hi on each axis, clipped into [0, 1].
    with np.errstate(divide='ignore', invalid='ignore'):
        t_lo = np.where(d != 0.0, (lo - a) / d, np.nan)
        t_hi = np.where(d != 0.0, (hi - a) / d, np.nan)
    ts = np.concatenate([np.zeros((n, 1)), np.ones((n, 1)), t_lo, t_hi], axis=1)
    ts = np.where(np.isfinite(ts), np.clip(ts, 0.0, 1.0), 0.0)
    ts.sort(axis=1)
    # Minimise on each interval [t_k, t_k+1]: inside it every axis term is linear. All
    # seven intervals of all boxes at once, shapes (n, 7[, 3]): a loop over the
    # intervals was most of a checked plan's time in small numpy calls.
    t0, t1 = ts[:, :-1], ts[:, 1:]
    pm = a + (0.5 * (t0 + t1))[..., None] * d
    lo3, hi3 = lo[:, None, :], hi[:, None, :]
    below = pm < lo3
    above = pm > hi3
    # Residual r(t) = c0 + t * c1 on active axes (0 on inactive ones).
    c1 = np.where(below, -d, np.where(above, d, 0.0))
    c0 = np.where(below, lo3 - a, np.where(above, a - hi3, 0.0))
    qa = np.einsum('nki,nki->nk', c1, c1)
    qb = np.einsum('nki,nki->nk', c0, c1)
    with np.errstate(divide='ignore', invalid='ignore'):
        tstar = np.where(qa > 0.0, -qb / qa, t0)
    tstar = np.clip(tstar, t0, t1)
    r = c0 + tstar[..., None] * c1
    best = np.einsum('nki,nki->nk', r, r).min(axis=1)
    return np.sqrt(np.maximum(best, 0.0))


def point_segment_distance(p: Point, a: Point, b: Point) -> float:
    """Distance from point ``p`` to segment ``a``-``b`` [m]."""
    p, a, b = (np.asarray(v, dtype=float) for v in (p, a, b))
    d = b - a
    dd = float(d @ d)
    t = 0.0 if dd == 0.0 else float(np.clip((p - a) @ d / dd, 0.0, 1.0))
    return float(np.linalg.norm(a + t * d - p))


@dataclass(frozen=True)
class Violation:
    """First place where a path breaks the rules."""

    kind: str            # 'collision', 'out_of_bounds' or 'non_finite'
    segment: int         # index of the offending segment (or point for single points)
    obstacle_id: str = ''
    distance: float = float('nan')   # distance to the obstacle [m] (collision only)
    obstacle_index: int = -1         # index into the checker's obstacles (collision only)

    def __str__(self) -> str:
        if self.kind == 'collision':
            return (f'segment {self.segment} passes {self.distance:.3f} m from obstacle '
                    f'{self.obstacle_id!r}')
        if self.kind == 'out_of_bounds':
            return (f'point/segment {self.segment} leaves the workspace bounds (or comes '
                    f'closer than the bounds clearance to a face)')
        return f'point {self.segment} is not a finite 3D point'


@dataclass
class CollisionChecker:
    """The shared collision checker: points, segments and whole paths.

    Args:
        obstacles: box obstacles.
        bounds: workspace the vehicle centre must stay in (None = unbounded).
        clearance: required distance [m] from a box surface (``mode="surface"``) or
            from a box centre (``mode="center"``) to the vehicle centre.
        mode: ``"surface"`` (default, the project's definition) or ``"center"``
            (the paper's literal 1.2 m rule).
        bounds_clearance: how far [m] the vehicle centre must stay inside every face
            of ``bounds`` (floor, ceiling, walls); default
            :data:`DEFAULT_BOUNDS_CLEARANCE`, the body radius.
    """

    obstacles: Sequence[Box] = field(default_factory=tuple)
    bounds: Bounds | None = field(default_factory=Bounds)
    clearance: float = DEFAULT_CLEARANCE
    mode: str = 'surface'
    bounds_clearance: float = DEFAULT_BOUNDS_CLEARANCE

    def __post_init__(self):
        if self.mode not in ('surface', 'center'):
            raise ValueError(f"mode must be 'surface' or 'center', got {self.mode!r}")
        if not (math.isfinite(self.clearance) and self.clearance >= 0.0):
            raise ValueError(f'clearance must be finite and >= 0, got {self.clearance}')
        if not (math.isfinite(self.bounds_clearance) and self.bounds_clearance >= 0.0):
            raise ValueError(f'bounds_clearance must be finite and >= 0, '
                             f'got {self.bounds_clearance}')
        self.obstacles = tuple(self.obstacles)
        if self.mode == 'surface':
            self._lo = np.array([o.lo for o in self.obstacles]).reshape(-1, 3)
            self._hi = np.array([o.hi for o in self.obstacles]).reshape(-1, 3)
        else:
            c = np.array([o.center for o in self.obstacles]).reshape(-1, 3)
            self._lo = c
            self._hi = c
        self._bounds_f = [(tuple(map(float, lo)), tuple(map(float, hi)))
                          for lo, hi in zip(self._lo, self._hi)]

    # -- distances ---------------------------------------------------------------
    def nearest(self, p: Point) -> tuple[int, float]:
        """(index, distance [m]) of the obstacle nearest to ``p`` ((-1, inf) without
        obstacles): :meth:`point_distances`' minimum in plain floats, for callers that
        ask once per physics step about a handful of boxes (numpy's per-call overhead
        was most of the cost there)."""
        x, y, z = (float(v) for v in p)
        best, best_d2 = -1, math.inf
        for i, (lo, hi) in enumerate(self._bounds_f):
            dx = lo[0] - x if x < lo[0] else (x - hi[0] if x > hi[0] else 0.0)
            dy = lo[1] - y if y < lo[1] else (y - hi[1] if y > hi[1] else 0.0)
            dz = lo[2] - z if z < lo[2] else (z - hi[2] if z > hi[2] else 0.0)
            d2 = dx * dx + dy * dy + dz * dz
            if d2 < best_d2:
                best, best_d2 = i, d2
        return best, math.sqrt(best_d2)

    def point_distances(self, p: Point) -> np.ndarray:
        """Distance from ``p`` to every obstacle (surface or centre, per mode) [m]."""
        q = np.asarray(p, dtype=float)
        d = np.maximum(np.maximum(self._lo - q, 0.0), q - self._hi)
        return np.linalg.norm(d, axis=1)

    def segment_distances(self, a: Point, b: Point) -> np.ndarray:
        """Smallest distance from segment ``a``-``b`` to every obstacle [m]."""
        return _segment_boxes_distance(np.asarray(a, float), np.asarray(b, float),
                                       self._lo, self._hi)

    def point_clearance(self, p: Point) -> float:
        """Distance to the nearest obstacle [m] (inf without obstacles)."""
        d = self.point_distances(p)
        return float(d.min()) if d.size else math.inf

    def segment_clearance(self, a: Point, b: Point) -> float:
        d = self.segment_distances(a, b)
        return float(d.min()) if d.size else math.inf

    def path_clearance(self, path: Sequence[Point]) -> float:
        """Smallest obstacle distance along a polyline [m]."""
        pts = np.asarray(path, dtype=float)
        if len(pts) == 1:
            return self.point_clearance(pts[0])
        return min((self.segment_clearance(pts[i], pts[i + 1])
                    for i in range(len(pts) - 1)), default=math.inf)

    # -- predicates ----------------------------------------------------------------
    def _too_close(self, d: float) -> bool:
        """Closer than the clearance, or touching/inside (so clearance 0 still blocks)."""
        return d < self.clearance or d <= 0.0

    def in_bounds(self, p: Point) -> bool:
        """Whether ``p`` is at least ``bounds_clearance`` inside every face of the bounds."""
        return self.bounds is None or self.bounds.contains(p, margin=self.bounds_clearance)

    def point_free(self, p: Point) -> bool:
        """True when ``p`` is finite, in bounds and at least ``clearance`` from obstacles."""
        if not is_finite_point(p) or not self.in_bounds(p):
            return False
        return not self._too_close(self.point_clearance(p))

    def blocking_obstacle(self, p: Point) -> Box | None:
        """The obstacle whose clearance zone contains ``p``, if any."""
        d = self.point_distances(p)
        if d.size and self._too_close(d.min()):
            return self.obstacles[int(d.argmin())]
        return None

    def segment_free(self, a: Point, b: Point) -> bool:
        if not (is_finite_point(a) and is_finite_point(b)):
            return False
        if not (self.in_bounds(a) and self.in_bounds(b)):
            return False  # the shrunk bounds are convex: inside at both ends = throughout
        return not self._too_close(self.segment_clearance(a, b))

    def first_violation(self, path: Sequence[Point]) -> Violation | None:
        """The first rule a polyline breaks, or None when it is collision-free."""
        pts = list(path)
        for i, p in enumerate(pts):
            if not is_finite_point(p):
                return Violation('non_finite', i)
            if not self.in_bounds(p):
                return Violation('out_of_bounds', i)
        if len(pts) == 1:
            d = self.point_distances(pts[0])
            if d.size and self._too_close(d.min()):
                j = int(d.argmin())
                return Violation('collision', 0, self.obstacles[j].id, float(d[j]), j)
        for i in range(len(pts) - 1):
            d = self.segment_distances(pts[i], pts[i + 1])
            if d.size and self._too_close(d.min()):
                j = int(d.argmin())
                return Violation('collision', i, self.obstacles[j].id, float(d[j]), j)
        return None

    def path_free(self, path: Sequence[Point]) -> bool:
        """True when every point and segment of ``path`` is valid (empty = False)."""
        return len(path) > 0 and self.first_violation(path) is None


def path_length(path: Sequence[Point]) -> float:
    """Length of a polyline [m]."""
    pts = np.asarray(path, dtype=float)
    if len(pts) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())


def interpolate(path: Sequence[Point], step: float = 0.5) -> list[tuple[float, float, float]]:
    """Euclidean interpolation: insert points so no gap exceeds ``step`` [m].

    Every original waypoint is kept (the path's shape is unchanged); each segment is
    split into ``ceil(length / step)`` equal pieces. Duplicate consecutive points
    are dropped.
    """
    if not (math.isfinite(step) and step > 0.0):
        raise ValueError(f'interpolation step must be > 0, got {step}')
    pts = [np.asarray(p, dtype=float) for p in path]
    if not pts:
        return []
    out = [tuple(pts[0])]
    for a, b in zip(pts[:-1], pts[1:]):
        seg = float(np.linalg.norm(b - a))
        if seg < 1e-9:
            continue
        n = max(1, math.ceil(seg / step - 1e-9))
        for k in range(1, n + 1):
            out.append(tuple(a + (b - a) * (k / n)))
    return [tuple(float(v) for v in p) for p in out]


def simplify(path: Sequence[Point], checker: CollisionChecker) -> list[tuple[float, ...]]:
    """Greedy shortcutting: drop waypoints whose neighbours see each other freely.

    ``checker``: anything with ``segment_free(a, b)``: the shared checker, or a faster
    conservative screen such as :class:`~fm_planner_core.planners.planar.PlanarWorld`
    (whose result the caller then re-checks).
    """
    pts = [tuple(float(v) for v in p) for p in path]
    if len(pts) <= 2:
        return pts
    out = [pts[0]]
    i = 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1 and not checker.segment_free(pts[i], pts[j]):
            j -= 1
        out.append(pts[j])
        i = j
    return out


def boxes_from_iterable(items: Iterable) -> list[Box]:
    """Accept Box objects or dicts (``center``/``size``) and return Boxes."""
    return [b if isinstance(b, Box) else Box.from_dict(b) for b in items]
