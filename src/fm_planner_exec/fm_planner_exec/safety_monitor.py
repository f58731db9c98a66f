"""Executor-side safety monitor (pure: no rclpy): stop first, then think.

The planner may take seconds (the paper's models: ~10 s per plan) and the camera may run
at 1 fps on a loaded machine; the vehicle must be safe meanwhile. This module decides,
from the latest obstacles and what the camera has actually observed, where along the
path ahead the vehicle must be stopped *at the latest*. The offboard controller turns
that into a braking profile of its path follower (the carrot never passes the stop
point), so braking starts within one control period of an obstacle message, whatever
the planner does. It is the executor's counterpart of PX4's collision prevention
(which limits the commanded velocity so the vehicle stops before an obstacle seen by a
range sensor), but it works on the path and on box obstacles.

Three limits, the tightest wins (all distances along the path ahead of the vehicle [m]):

* **Obstacles** (:meth:`SafetyMonitor.assess`): the first point where the remaining
  path comes closer to an obstacle than the path's *accepted threshold* (see
  :meth:`SafetyMonitor.check_new_path`; normally ``clearance - tolerance``, the
  planner's own replan trigger, so detection jitter of a few cm does not brake). The
  vehicle must stop ``stop_margin`` before it; this is a *violation*: the controller
  holds there until a new path passes the check.
* **Known space** (``perception='camera'``): the vehicle never outruns what has been
  seen. A path point counts as known free when it was inside the camera frustum
  (field of view shrunk by the body radius, between min and max range), not hidden
  behind a known obstacle, within the last ``known_free_horizon`` s; points within
  ``blind_radius`` of the vehicle count as known (the camera cannot see its own
  body and the vehicle occupies that space). The vehicle must stop ``known_margin``
  before the first unknown point, which bounds the speed by
  ``v = sqrt(2 a (d_known - margin))``. With ``perception='known_map'`` the obstacles
  are given (ground truth, a prior map) and everything else is known free.
* **Stale perception** (camera only): no obstacle message for ``perception_timeout`` s
  means no fresh information: slow to a stop at ``max_accel``.

Whatever the limits say, the stop point is never nearer than the vehicle's stopping
distance ``v * response_time + v^2 / (2 max_accel)``: closer than that cannot be
reached, so the controller then brakes as hard as it can from now on.

Positions are map ENU [m], velocities [m/s], times [s] on the caller's clock.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from fm_planner_core.geometry import (DEFAULT_CLEARANCE, Box, CollisionChecker,
                                      point_segment_distance)

from .safety import norm3

PERCEPTION_MODES = ('camera', 'known_map')


@dataclass(frozen=True)
class CameraFrustum:
    """What the depth camera observes (defaults: the simulated D435i-like camera).

    Attributes:
        hfov, vfov: full horizontal / vertical field of view [rad] (the sim's 640x480
            fx = fy = 615 camera: 55 x 43 deg).
        min_range, max_range: depth range the detector uses [m] (detector.yaml).
        mount_xyz: optical centre in base_link (FLU) [m].
        mount_pitch: camera pitch in base_link, > 0 looks down [rad].
    """

    hfov: float = math.radians(55.0)
    vfov: float = math.radians(42.6)
    min_range: float = 0.3
    max_range: float = 8.0
    mount_xyz: tuple[float, float, float] = (0.1, 0.0, 0.0)
    mount_pitch: float = 0.0

    def __post_init__(self):
        if not (0.0 < self.hfov < math.pi and 0.0 < self.vfov < math.pi):
            raise ValueError(f'camera fov must be in (0, 180) deg, got {self.hfov}, {self.vfov}')
        if not (0.0 <= self.min_range < self.max_range and math.isfinite(self.max_range)):
            raise ValueError(f'need 0 <= min_range < max_range, got {self.min_range}, '
                             f'{self.max_range}')
        xyz = tuple(float(v) for v in self.mount_xyz)
        if len(xyz) != 3 or not all(math.isfinite(v) for v in xyz + (self.mount_pitch,)):
            raise ValueError('camera mount must be finite')
        object.__setattr__(self, 'mount_xyz', xyz)


@dataclass(frozen=True)
class MonitorConfig:
    """Safety monitor settings (distances [m], times [s], accelerations [m/s^2]).

    Attributes:
        clearance: obstacle surface to vehicle centre, incl. the body radius (the
            planner's ``clearance``; 0.7 m).
        clearance_mode: ``'surface'`` or ``'center'`` (the planner's ``clearance_mode``).
        tolerance: hysteresis: a path counts as invalidated only below
            ``clearance - tolerance`` (the planner's ``replan_tolerance``).
        body_radius: vehicle radius; no accepted path may come closer than this.
        max_accel: braking the controller plans with (the follower's ``max_accel``).
        response_time: lag of the vehicle's velocity response to a setpoint (the
            follower's ``response_time``); travelled at full speed before braking bites.
        stop_margin: the hold point lies this far before the first violating point.
        perception: ``'camera'`` (obstacles from the detector: bound the speed by what
            was seen) or ``'known_map'`` (obstacles given: no known-space bound).
        known_free_horizon: camera observations older than this no longer count.
        known_margin: the vehicle stops this far before the first unseen point.
        perception_timeout: camera mode: no obstacle message for this long = stale.
        blind_radius: points this close to the vehicle count as known [m] (mount +
            min range + body radius: the space the camera cannot see from the body).
        max_speed: the fastest the vehicle may fly; sets how far ahead known space is
            evaluated [m/s].
        sample_step: spacing of the path samples of the known-space test [m].
        max_views: camera observations kept (the oldest go first).
        camera: the frustum.
    """

    clearance: float = DEFAULT_CLEARANCE
    clearance_mode: str = 'surface'
    tolerance: float = 0.1
    body_radius: float = 0.2
    max_accel: float = 0.7
    response_time: float = 0.55
    stop_margin: float = 0.15
    perception: str = 'camera'
    known_free_horizon: float = 5.0
    known_margin: float = 0.3
    perception_timeout: float = 2.0
    blind_radius: float = 0.6
    max_speed: float = 2.0
    sample_step: float = 0.1
    max_views: int = 40
    camera: CameraFrustum = field(default_factory=CameraFrustum)

    def __post_init__(self):
        if self.perception not in PERCEPTION_MODES:
            raise ValueError(f'perception must be one of {PERCEPTION_MODES}, got '
                             f'{self.perception!r}')
        if self.clearance_mode not in ('surface', 'center'):
            raise ValueError(f"clearance_mode must be 'surface' or 'center', got "
                             f'{self.clearance_mode!r}')
        for name in ('max_accel', 'known_free_horizon', 'perception_timeout', 'max_speed',
                     'sample_step'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f'{name} must be finite and > 0, got {v}')
        for name in ('clearance', 'tolerance', 'body_radius', 'response_time', 'stop_margin',
                     'known_margin', 'blind_radius'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise ValueError(f'{name} must be finite and >= 0, got {v}')
        if self.tolerance > self.clearance:
            raise ValueError('tolerance must not exceed clearance')
        if self.max_views < 1:
            raise ValueError('max_views must be >= 1')

    @property
    def threshold(self) -> float:
        """Distance below which a path counts as invalidated [m]."""
        return max(self.body_radius, self.clearance - self.tolerance)


@dataclass(frozen=True)
class Decision:
    """Where the vehicle must be stopped at the latest, and why.

    Attributes:
        stop: distance along the path ahead (from the vehicle's projection) where the
            vehicle must be stopped [m]; ``inf``: no limit.
        speed_bound: the speed from which the vehicle can still stop there with
            ``max_accel`` [m/s] (``inf``: unbounded).
        limit: which limit binds: '' (none), 'obstacle', 'known space', 'perception stale'.
        violation: set when newer obstacles invalidate the path (the controller holds):
            what and where.
        brake_now: the stop point is the stopping distance: the wanted one was nearer.
        reason: the binding limit in words.
    """

    stop: float = math.inf
    speed_bound: float = math.inf
    limit: str = ''
    violation: str = ''
    brake_now: bool = False
    reason: str = ''


@dataclass(frozen=True)
class _View:
    time: float
    origin: np.ndarray          # optical centre, map [m]
    rot: np.ndarray             # columns: camera forward, left, up in map


def stopping_distance(speed: float, max_accel: float, response_time: float) -> float:
    """Distance to stop from ``speed`` [m/s]: ``v * response_time + v^2 / (2 a)`` [m]."""
    v = max(0.0, float(speed))
    return v * response_time + v * v / (2.0 * max_accel)


def _polyline_s(pts: np.ndarray) -> np.ndarray:
    if len(pts) < 2:
        return np.zeros(len(pts))
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])


def resample(path: Sequence[Sequence[float]], step: float, max_length: float = math.inf
             ) -> tuple[np.ndarray, np.ndarray]:
    """Points every ``step`` [m] along a polyline up to ``max_length``; (s, points)."""
    pts = np.asarray(path, dtype=float).reshape(-1, 3)
    s = _polyline_s(pts)
    total = float(s[-1]) if len(s) else 0.0
    end = min(total, max_length)
    ss = np.arange(0.0, end + 1e-9, step)
    if len(ss) == 0 or ss[-1] < end - 1e-9:
        ss = np.append(ss, end)
    if len(pts) == 1:
        return ss[:1], pts[:1].copy()
    out = np.empty((len(ss), 3))
    for k in range(3):
        out[:, k] = np.interp(ss, s, pts[:, k])
    return ss, out


def _segments_hit_boxes(a: np.ndarray, b: np.ndarray, lo: np.ndarray, hi: np.ndarray
                        ) -> np.ndarray:
    """Whether segment a[i]-b[i] passes through any box lo[j]..hi[j] (slab test), (n,)."""
    if lo.shape[0] == 0 or a.shape[0] == 0:
        return np.zeros(a.shape[0], dtype=bool)
    d = (b - a)[:, None, :]                               # (n, 1, 3)
    a3 = a[:, None, :]
    with np.errstate(divide='ignore', invalid='ignore'):
        t1 = (lo[None, :, :] - a3) / d
        t2 = (hi[None, :, :] - a3) / d
    tmin = np.minimum(t1, t2)
    tmax = np.maximum(t1, t2)
    # Axes the segment is parallel to: inside the slab = any t, outside = never.
    par = d == 0.0
    inside = (a3 >= lo[None]) & (a3 <= hi[None])
    tmin = np.where(par, np.where(inside, -np.inf, np.inf), tmin)
    tmax = np.where(par, np.where(inside, np.inf, -np.inf), tmax)
    enter = np.max(tmin, axis=2)
    leave = np.min(tmax, axis=2)
    # Stop just short of the end point: it is the point tested, not an occluder.
    hit = (enter <= leave) & (leave >= 0.0) & (enter <= 1.0 - 1e-6)
    return np.any(hit, axis=1)


class SafetyMonitor:
    """Latest obstacles + recent camera views -> :class:`Decision` for the path ahead."""

    #: Vehicle poses kept to place a camera view at its image's stamp [s].
    POSE_HISTORY = 3.0
    #: Farthest an image stamp may lie outside the pose history [s].
    POSE_TOLERANCE = 0.25
    #: A vehicle already inside the clearance zone may fly on at its current distance
    #: less this (detection jitter) [m].
    JITTER = 0.05

    def __init__(self, config: MonitorConfig | None = None):
        self.config = config or MonitorConfig()
        self.obstacles: tuple[Box, ...] = ()
        self.obstacles_time: Optional[float] = None     # receipt time of the latest set
        self.messages = 0
        self._views: deque[_View] = deque(maxlen=self.config.max_views)
        self._poses: deque[tuple[float, tuple[float, float, float], float]] = deque()
        self._checker = CollisionChecker((), None, 0.0, self.config.clearance_mode)
        #: Exact segment distances for the current obstacle set, by segment: the remaining
        #: path keeps its vertices from tick to tick, so only the leg from the vehicle's
        #: projection is new (profiled: these distances were 40 % of the executor's CPU).
        self._seg_memo: dict[bytes, np.ndarray] = {}
        #: By end point: the exactly measured segment ending there that keeps farthest
        #: from the obstacles, (start [m], its least distance [m]). The leg from the
        #: vehicle's projection is new on every tick but lies on such a segment (see
        #: :meth:`_leg_clear`; profiled: its exact distances were about a fifth of a
        #: tick).
        self._anchors: dict[bytes, tuple[np.ndarray, float]] = {}
        #: The boxes' corners for the camera's occlusion test (in either clearance mode).
        self._box_lo = self._box_hi = np.zeros((0, 3))

    #: Most segments :attr:`_seg_memo` holds before it starts over [-].
    SEG_MEMO_MAX = 512
    #: :meth:`_leg_clear` must prove this much more than the threshold [m]: far above the
    #: rounding of the distances (~1e-15 m), so it clears only what the exact
    #: distances would clear too.
    ANCHOR_MARGIN = 1e-9

    def _set_checker(self, obstacles: tuple, mode: str) -> None:
        self._checker = CollisionChecker(obstacles, None, 0.0, mode)
        self._seg_memo = {}
        self._anchors = {}
        self._box_lo = np.array([o.lo for o in obstacles]).reshape(-1, 3)
        self._box_hi = np.array([o.hi for o in obstacles]).reshape(-1, 3)

    def _segment_distances(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Exact distances of segment ``a``-``b`` to every obstacle [m], memoised."""
        key = a.tobytes() + b.tobytes()
        d = self._seg_memo.get(key)
        if d is None:
            if len(self._seg_memo) >= self.SEG_MEMO_MAX:
                self._seg_memo = {}
                self._anchors = {}
            d = self._seg_memo[key] = self._checker.segment_distances(a, b)
            end = b.tobytes()
            old = self._anchors.get(end)
            if d.size and (old is None or d.min() > old[1]):
                self._anchors[end] = (a.copy(), float(d.min()))
        return d

    def _leg_clear(self, a: np.ndarray, b: np.ndarray, threshold: float) -> bool:
        """Whether segment ``a``-``b`` keeps at least ``threshold`` [m] from every obstacle,
        proven without measuring it: moving a segment's start by e moves none of its
        points by more than e, so it keeps the least distance of a measured segment
        ``a0``-``b`` less the distance e of ``a`` from that segment (about 0 for the
        vehicle's leg, which lies on a path segment). False: not proven (measure it)."""
        anchor = self._anchors.get(b.tobytes())
        if anchor is None:
            return False
        a0, d0 = anchor
        return d0 - point_segment_distance(a, a0, b) >= threshold + self.ANCHOR_MARGIN

    # -- inputs -------------------------------------------------------------------------

    def set_config(self, config: MonitorConfig) -> None:
        self.config = config
        self._views = deque(self._views, maxlen=config.max_views)
        self._set_checker(self.obstacles, config.clearance_mode)

    def add_pose(self, t: float, position: Sequence[float], yaw: float) -> None:
        """Vehicle pose at time ``t`` [s] (map ENU [m], yaw ENU [rad])."""
        try:
            # Plain floats: called on every control tick (numpy's checks cost more).
            x, y, z = position
            p = (float(x), float(y), float(z))
        except (TypeError, ValueError):
            return
        if not (math.isfinite(p[0]) and math.isfinite(p[1]) and math.isfinite(p[2])
                and math.isfinite(yaw) and math.isfinite(t)):
            return
        if self._poses and t <= self._poses[-1][0]:
            if t < self._poses[-1][0] - self.POSE_HISTORY:
                self._poses.clear()          # clock jumped back
            else:
                return
        self._poses.append((float(t), p, float(yaw)))
        while self._poses and self._poses[0][0] < t - self.POSE_HISTORY:
            self._poses.popleft()

    def _pose_at(self, t: float) -> Optional[tuple[tuple[float, float, float], float]]:
        if not self._poses:
            return None
        best = min(self._poses, key=lambda e: abs(e[0] - t))
        if abs(best[0] - t) > self.POSE_TOLERANCE:
            return None
        return best[1], best[2]

    def view_from(self, position: Sequence[float], yaw: float, t: float) -> _View:
        """The camera view of a level vehicle at ``position`` [m] with ``yaw`` [rad]."""
        cam = self.config.camera
        cy, sy = math.cos(yaw), math.sin(yaw)
        r_yaw = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
        cp, sp = math.cos(cam.mount_pitch), math.sin(cam.mount_pitch)
        # Pitch > 0 looks down: forward tilts to -z.
        r_pitch = np.array([[cp, 0.0, -sp], [0.0, 1.0, 0.0], [sp, 0.0, cp]]).T
        rot = r_yaw @ r_pitch
        origin = np.asarray(position, dtype=float) + r_yaw @ np.asarray(cam.mount_xyz)
        return _View(float(t), origin, rot)

    def set_obstacles(self, now: float, boxes: Sequence[Box],
                      stamp: Optional[float] = None) -> bool:
        """The latest obstacle set, received at ``now`` [s], observed at ``stamp`` [s].

        Camera mode: each message is one processed frame; its view is placed at the
        vehicle pose nearest ``stamp`` (within :attr:`POSE_TOLERANCE`). Returns whether
        a view was recorded.
        """
        boxes = tuple(boxes)
        if boxes != self.obstacles:      # the same set again (ground truth): keep the memo
            self._set_checker(boxes, self.config.clearance_mode)
        self.obstacles = boxes
        self.obstacles_time = float(now)
        self.messages += 1
        if self.config.perception != 'camera':
            return False
        pose = self._pose_at(now if stamp is None else stamp)
        if pose is None:
            return False
        t_view = now if stamp is None else stamp
        # Spread max_views over the horizon (at 30 fps, 40 views would cover only 1.3 s):
        # the newest view always counts; older ones are kept about `spacing` apart.
        view = self.view_from(pose[0], pose[1], t_view)
        spacing = self.config.known_free_horizon / self.config.max_views
        v = self._views
        if len(v) >= 2 and 0.0 <= v[-1].time - v[-2].time < spacing:
            v[-1] = view
        else:
            v.append(view)
        return True

    # -- geometry -----------------------------------------------------------------------

    def stopping_distance(self, speed: float) -> float:
        """Distance to stop from ``speed`` [m/s] with the response lag and max_accel [m]."""
        return stopping_distance(speed, self.config.max_accel, self.config.response_time)

    def speed_for(self, distance: float) -> float:
        """Highest speed that can stop within ``distance`` [m] with max_accel [m/s]."""
        if math.isinf(distance):
            return math.inf
        return math.sqrt(2.0 * self.config.max_accel * max(0.0, distance))

    def clearances(self, points: np.ndarray) -> np.ndarray:
        """Distance of each point to the nearest obstacle (per clearance mode) [m]."""
        if not self.obstacles or len(points) == 0:
            return np.full(len(points), math.inf)
        lo, hi = self._checker._lo, self._checker._hi
        d = np.maximum(np.maximum(lo[None] - points[:, None], 0.0), points[:, None] - hi[None])
        return np.linalg.norm(d, axis=2).min(axis=1)

    def first_violation(self, path: Sequence[Sequence[float]], threshold: float
                        ) -> Optional[tuple[float, float, str]]:
        """First arc length where ``path`` comes closer than ``threshold`` [m] to an
        obstacle: (s, distance, obstacle id), or None."""
        pts = np.asarray(path, dtype=float).reshape(-1, 3)
        if not self.obstacles or len(pts) == 0:
            return None
        s = _polyline_s(pts)
        if len(pts) == 1:
            d = self._checker.point_distances(pts[0])
            j = int(d.argmin())
            return (0.0, float(d[j]), self.obstacles[j].id) if d[j] < threshold else None
        # Cheap lower bound first (midpoint distance less half the length, vectorised):
        # only segments that may come closer than the threshold get the exact distance.
        mid = 0.5 * (pts[:-1] + pts[1:])
        half = 0.5 * np.diff(s)
        near = np.nonzero(self.clearances(mid) - half < threshold)[0]
        for i in near:
            key = pts[i].tobytes() + pts[i + 1].tobytes()
            if key not in self._seg_memo and self._leg_clear(pts[i], pts[i + 1], threshold):
                continue
            d = self._segment_distances(pts[i], pts[i + 1])
            if d.min() >= threshold:
                continue
            # Locate the first sample below the threshold on this segment (5 cm apart).
            seg = float(s[i + 1] - s[i])
            n = max(2, int(math.ceil(seg / 0.05)) + 1)
            t = np.linspace(0.0, 1.0, n)
            q = pts[i][None] + t[:, None] * (pts[i + 1] - pts[i])[None]
            dq = self.clearances(q)
            bad = np.nonzero(dq < threshold)[0]
            k = int(bad[0]) if len(bad) else int(np.argmin(dq))
            # The sample before the first bad one is still clear: the crossing is between.
            s_hit = float(s[i] + seg * t[max(0, k - 1)]) if k > 0 else float(s[i])
            j = int(d.argmin())
            return s_hit, float(d[j]), self.obstacles[j].id
        return None

    def check_new_path(self, path: Sequence[Sequence[float]],
                       position: Optional[Sequence[float]] = None) -> tuple[float, str]:
        """The threshold a new path is held to, and '' or why it fails the check.

        A path must keep ``clearance - tolerance`` from the latest obstacles; where the
        vehicle (or the path's start) is already closer than that (an obstacle seen
        late: the planner's escape leg), the path must never come closer than the
        vehicle already is, and never closer than ``body_radius``. The returned
        threshold is what :meth:`assess` holds the path to from then on.
        """
        c = self.config
        thr = c.threshold
        pts = np.asarray(path, dtype=float).reshape(-1, 3)
        starts = [pts[0]] + ([np.asarray(position, float)] if position is not None else [])
        here = float(self.clearances(np.asarray(starts)).min())
        if here < thr + c.tolerance:
            thr = max(c.body_radius, min(thr, here - c.tolerance))
        hit = self.first_violation(pts, thr)
        if hit is None:
            return thr, ''
        return thr, (f'passes {hit[1]:.2f} m from obstacle {hit[2]!r} {hit[0]:.1f} m along '
                     f'the path (needs {thr:.2f} m)')

    def known_distance(self, now: float, ahead: Sequence[Sequence[float]]) -> float:
        """Distance along ``ahead`` to the first point not known to be free [m] (inf:
        all of it, up to the distance that matters at ``max_speed``)."""
        c = self.config
        if c.perception != 'camera':
            return math.inf
        reach = (self.stopping_distance(c.max_speed) + c.known_margin + c.blind_radius
                 + c.sample_step)
        ss, pts = resample(ahead, c.sample_step, reach)
        known = np.linalg.norm(pts - pts[0][None], axis=1) <= c.blind_radius
        views = [v for v in self._views if now - v.time <= c.known_free_horizon]
        todo = ~known
        if views and np.any(todo):
            cam = c.camera
            th, tv = math.tan(cam.hfov / 2.0), math.tan(cam.vfov / 2.0)
            # The whole body must be inside the frustum: shrink it by the body radius.
            mh = c.body_radius / math.cos(cam.hfov / 2.0)
            mv = c.body_radius / math.cos(cam.vfov / 2.0)
            q = pts[todo]
            seen = np.zeros(len(q), dtype=bool)
            lo, hi = self._box_lo, self._box_hi
            for v in reversed(views):                  # newest first: usually enough
                rest = ~seen
                if not np.any(rest):
                    break
                rel = (q[rest] - v.origin[None]) @ v.rot      # forward, left, up
                x, y, z = rel[:, 0], rel[:, 1], rel[:, 2]
                ok = ((x >= cam.min_range) & (x <= cam.max_range)
                      & (np.abs(y) <= x * th - mh) & (np.abs(z) <= x * tv - mv))
                if np.any(ok) and lo.shape[0]:
                    idx = np.nonzero(ok)[0]
                    b = q[rest][idx]
                    # Only boxes that overlap the bounding box of these sight lines can
                    # hide a point: on the others the slab test finds no hit, to the bit
                    # (a box strictly beyond both ends on an axis gives t >= 1 or < 0),
                    # and most boxes are elsewhere (profiled: the test was a quarter of
                    # the known-space test).
                    span_lo = np.minimum(b.min(axis=0), v.origin)
                    span_hi = np.maximum(b.max(axis=0), v.origin)
                    occ = np.all((lo <= span_hi) & (hi >= span_lo), axis=1)
                    if np.any(occ):
                        a = np.repeat(v.origin[None], len(idx), axis=0)
                        ok[idx] &= ~_segments_hit_boxes(a, b, lo[occ], hi[occ])
                sub = np.nonzero(rest)[0]
                seen[sub[ok]] = True
            known[todo] = seen
        unknown = np.nonzero(~known)[0]
        if len(unknown) == 0:
            return math.inf
        return float(ss[unknown[0]])

    # -- the decision -------------------------------------------------------------------

    def stale(self, now: float) -> bool:
        """Camera mode: no obstacle message within ``perception_timeout``."""
        if self.config.perception != 'camera':
            return False
        return (self.obstacles_time is None
                or now - self.obstacles_time > self.config.perception_timeout)

    def assess(self, now: float, ahead: Sequence[Sequence[float]],
               velocity: Optional[Sequence[float]], threshold: Optional[float] = None
               ) -> Decision:
        """Where the vehicle must stop along ``ahead`` (the remaining path from the
        vehicle's projection, map ENU [m]) given its ``velocity`` [m/s]."""
        c = self.config
        thr = c.threshold if threshold is None else threshold
        v = 0.0 if velocity is None else norm3([float(x) for x in velocity])
        if not math.isfinite(v):
            v = 0.0
        candidates: list[tuple[float, str, str]] = []
        violation = ''
        pts = np.asarray(ahead, dtype=float).reshape(-1, 3)
        # One point: the checker's plain-float nearest (same value as clearances()).
        here = self._checker.nearest(pts[0])[1] if len(pts) else math.inf
        if here < thr + self.JITTER:
            # Already closer than that (an obstacle seen late, an escape leg): what
            # counts is getting closer still, down to the body radius.
            thr = max(c.body_radius, min(thr, here - self.JITTER))
        hit = self.first_violation(pts, thr)
        if hit is not None:
            s_hit, dist, oid = hit
            violation = (f'the path passes {dist:.2f} m from obstacle {oid!r}, closer than '
                         f'{thr:.2f} m from {s_hit:.1f} m ahead')
            candidates.append((s_hit - c.stop_margin, 'obstacle', violation))
        if self.stale(now):
            age = ('never received' if self.obstacles_time is None
                   else f'none for {now - self.obstacles_time:.1f} s')
            candidates.append((0.0, 'perception stale', f'perception stale (obstacles {age})'))
        else:
            d_known = self.known_distance(now, ahead)
            if math.isfinite(d_known):
                candidates.append((d_known - c.known_margin, 'known space',
                                   f'known free space ends {d_known:.1f} m ahead'))
        if not candidates:
            return Decision()
        stop, limit, why = min(candidates, key=lambda e: e[0])
        d_stop = self.stopping_distance(v)
        brake_now = stop < d_stop
        if brake_now and limit == 'obstacle':
            # Cannot stop before it with max_accel: brake as hard as the vehicle can
            # (the setpoint stays short of the obstacle, never behind the vehicle).
            stop = max(stop, 0.0)
        else:
            # Unseen space or stale perception: slow to a stop with max_accel.
            stop = max(stop, d_stop)
        return Decision(stop=stop, speed_bound=self.speed_for(stop), limit=limit,
                        violation=violation, brake_now=brake_now, reason=why)
