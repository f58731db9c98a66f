"""Rate-independent path follower (pure; no ROS, no MAVLink).

The follower turns a polyline and the vehicle's *measured* position into a position +
velocity setpoint. Nothing advances per call: progress along the path is the projection
of the measured position onto the path, and the setpoint ("carrot") is a point that moves
along the path in *time* as a 1-D point mass (speed profile limited by the cruise speed,
the turn angle of upcoming corners and the braking distance to the goal, acceleration
limited), never more than ``lookahead`` ahead of the vehicle's projection. Calling
:meth:`PathFollower.update` at 2 Hz or at 250 Hz therefore yields the same flight, up to
the sample-and-hold of the setpoint, which is compensated by aiming at the middle of the
interval the setpoint is held for (``hold_time``).

The paper's follower stepped to the next waypoint on every tick, so at high setpoint
rates the setpoint outran the vehicle (0 % success at 60 Hz); this one cannot.

All positions are map ENU [m], velocities [m/s], yaw ENU [rad].
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .safety import limit_speed, limit_step, norm3


@dataclass(frozen=True)
class FollowerConfig:
    """Follower tuning.

    Attributes:
        cruise_speed: speed along straight path sections [m/s].
        lookahead: the most the carrot leads the vehicle's projection on the path, and the
            most the position setpoint is away from the vehicle [m].
        goal_tolerance: the goal counts as reached within this distance [m].
        max_accel: carrot acceleration/braking along the path [m/s^2].
        min_corner_speed: lowest speed through a sharp corner [m/s].
        corner_tolerance: how far the vehicle may swing wide of a corner [m]; with the
            vehicle's velocity response time it sets the corner speed.
        response_time: velocity response time of the vehicle's controller [s] (PX4 with
            MPC_XY_VEL_P_ACC 1.8: ~0.55 s).
        settle_speed: the goal counts as reached only below this speed [m/s] (when the
            caller passes the measured velocity), so NAV_LAND starts from a near-hover.
        max_speed: hard cap on the velocity feed-forward [m/s].
        velocity_feedforward: send the carrot's velocity with its position (PX4 uses it as
            feed-forward, removing the lag of a pure position setpoint).
        yaw_mode: ``'path'`` (face along the path) or ``'fixed'`` (keep the yaw it was
            given at construction).
    """

    cruise_speed: float = 1.0
    lookahead: float = 1.0
    goal_tolerance: float = 0.3
    max_accel: float = 0.7
    min_corner_speed: float = 0.2
    corner_tolerance: float = 0.1
    response_time: float = 0.55
    settle_speed: float = 0.25
    max_speed: float = 2.0
    velocity_feedforward: bool = True
    yaw_mode: str = 'path'

    def __post_init__(self):
        for name in ('cruise_speed', 'lookahead', 'goal_tolerance', 'max_accel', 'max_speed',
                     'corner_tolerance', 'response_time', 'settle_speed'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f'{name} must be finite and > 0, got {v}')
        if not (0.0 <= self.min_corner_speed <= self.cruise_speed):
            raise ValueError('min_corner_speed must be in [0, cruise_speed]')
        if self.cruise_speed > self.max_speed:
            raise ValueError(f'cruise_speed {self.cruise_speed} exceeds max_speed '
                             f'{self.max_speed}')
        if self.yaw_mode not in ('path', 'fixed'):
            raise ValueError(f"yaw_mode must be 'path' or 'fixed', got {self.yaw_mode!r}")


@dataclass(frozen=True)
class FollowerOutput:
    """One setpoint and the follower's view of progress.

    Attributes:
        position: position setpoint, map ENU [m].
        velocity: velocity feed-forward [m/s] (zeros when disabled or at the goal).
        yaw: heading setpoint, ENU [rad].
        progress: arc length of the vehicle's projection onto the path [m].
        carrot: arc length of the carrot [m].
        waypoint_index: index of the next path vertex ahead of the vehicle.
        distance_to_goal: remaining length along the path from the projection [m].
        reached: vehicle within ``goal_tolerance`` of the goal and the carrot at the goal.
    """

    position: tuple[float, float, float]
    velocity: tuple[float, float, float]
    yaw: float
    progress: float
    carrot: float
    waypoint_index: int
    distance_to_goal: float
    reached: bool


class PathFollower:
    """Follows one path; :meth:`replace` swaps in a new one without a jump."""

    #: How far back / ahead of the last projection the next projection is searched [m];
    #: keeps the progress from jumping across a path that passes close to itself.
    SEARCH_BACK = 1.0
    SEARCH_AHEAD = 3.0

    def __init__(self, path: Sequence[Sequence[float]], config: FollowerConfig,
                 position: Sequence[float], now: float, yaw: float = 0.0,
                 hold_time: float = 0.0):
        """Start following ``path`` from the projection of ``position`` [m] at ``now`` [s].

        ``hold_time`` [s] is how long each setpoint will be held (1 / setpoint rate).
        """
        self.config = config
        self.hold_time = max(0.0, float(hold_time))
        self._fixed_yaw = float(yaw)
        self._yaw = float(yaw)
        self._stop = math.inf
        self._set_path(path)
        self._start(position, now, speed=0.0)

    # -- path geometry ------------------------------------------------------------------

    def _set_path(self, path: Sequence[Sequence[float]]) -> None:
        pts = np.asarray(path, dtype=float).reshape(-1, 3)
        if len(pts) == 0 or not np.all(np.isfinite(pts)):
            raise ValueError('path must be a non-empty sequence of finite (x, y, z) points')
        keep = [0]
        for i in range(1, len(pts)):
            if np.linalg.norm(pts[i] - pts[keep[-1]]) > 1e-9:
                keep.append(i)
        self._orig_index = np.asarray(keep)
        self.points = pts[keep]
        seg = np.diff(self.points, axis=0)
        self._seg_len = np.linalg.norm(seg, axis=1)
        self._seg_dir = seg / self._seg_len[:, None] if len(seg) else np.zeros((0, 3))
        self.s = np.concatenate([[0.0], np.cumsum(self._seg_len)])
        self.length = float(self.s[-1])
        # Speed limit at each interior vertex from its turn angle.
        c = self.config
        n = len(self.points)
        self._vertex_speed = np.full(n, c.cruise_speed)
        self._vertex_speed[-1] = 0.0
        for i in range(1, n - 1):
            cos_t = float(np.clip(np.dot(self._seg_dir[i - 1], self._seg_dir[i]), -1.0, 1.0))
            # A velocity step through angle t makes the vehicle swing wide by about
            # v * response_time * sin(t): pick v so that stays within corner_tolerance.
            sin_t = math.sqrt(max(0.0, 1.0 - cos_t * cos_t))
            if cos_t < 0.0:
                v = c.min_corner_speed           # turning back on itself
            elif sin_t < 1e-9:
                v = c.cruise_speed
            else:
                v = c.corner_tolerance / (c.response_time * sin_t)
            self._vertex_speed[i] = min(c.cruise_speed, max(c.min_corner_speed, v))
        # The same geometry as plain floats for the per-tick queries: numpy's per-call
        # overhead on 3-vectors (~1-3 us a call, ~40 calls a tick) was most of their cost
        # (profiled). Same values, so the same arithmetic gives the same bits.
        self._pts_l = [tuple(q) for q in self.points.tolist()]
        self._dir_l = [tuple(q) for q in self._seg_dir.tolist()]
        self._len_l = self._seg_len.tolist()
        self._s_l = self.s.tolist()
        self._vspeed_l = self._vertex_speed.tolist()
        self._orig_l = self._orig_index.tolist()

    @property
    def goal(self) -> tuple[float, float, float]:
        g = self.points[-1]
        return (float(g[0]), float(g[1]), float(g[2]))

    def _segment(self, s: float) -> int:
        """Index of the segment that arc length ``s`` [m] (already clamped) lies on."""
        i = bisect_right(self._s_l, s) - 1
        return min(max(i, 0), len(self._len_l) - 1)

    def _point_at(self, s: float) -> tuple[float, float, float]:
        """:meth:`point_at` as a tuple [m]."""
        if len(self._pts_l) == 1:
            return self._pts_l[0]
        s = min(max(s, 0.0), self.length)
        i = self._segment(s)
        (ax, ay, az), (dx, dy, dz) = self._pts_l[i], self._dir_l[i]
        u = s - self._s_l[i]
        return (ax + dx * u, ay + dy * u, az + dz * u)

    def _tangent_at(self, s: float) -> tuple[float, float, float]:
        """:meth:`tangent_at` as a tuple (unit, or zeros on a one-point path)."""
        if len(self._pts_l) == 1:
            return (0.0, 0.0, 0.0)
        return self._dir_l[self._segment(min(max(s, 0.0), self.length))]

    def point_at(self, s: float) -> np.ndarray:
        """Point at arc length ``s`` [m] (clamped to the path)."""
        return np.array(self._point_at(s))

    def tangent_at(self, s: float) -> np.ndarray:
        """Unit direction of the path at arc length ``s`` [m] (clamped; zeros on a
        one-point path)."""
        return np.array(self._tangent_at(s))

    def project(self, position: Sequence[float], lo: float = -math.inf,
                hi: float = math.inf) -> float:
        """Arc length of the closest path point to ``position`` within [lo, hi] [m]."""
        if len(self._pts_l) == 1:
            return 0.0
        px, py, pz = (float(v) for v in position)
        s_l, n_seg = self._s_l, len(self._len_l)
        i0 = max(0, bisect_right(s_l, lo) - 1)
        i1 = max(min(n_seg, bisect_left(s_l, hi)), i0 + 1)
        best, best_s = math.inf, 0.0
        for i in range(i0, i1):
            (ax, ay, az), (dx, dy, dz) = self._pts_l[i], self._dir_l[i]
            s0, seg = s_l[i], self._len_l[i]
            t_lo = _clip(lo - s0, 0.0, seg)
            t_hi = _clip(hi - s0, t_lo, seg)
            qx, qy, qz = px - ax, py - ay, pz - az
            # x + z first, then y: the order numpy's einsum sums a 3-long row in (the
            # float version of this search reproduces the vectorised one bit for bit).
            t = _clip((qx * dx + qz * dz) + qy * dy, t_lo, t_hi)
            d = norm3((ax + dx * t - px, ay + dy * t - py, az + dz * t - pz))
            if d < best:                       # the first of equals, as np.argmin
                best, best_s = d, s0 + t
        return best_s

    def speed_limit(self, s: float) -> float:
        """Highest carrot speed at arc length ``s`` that can still brake for every
        upcoming corner and stop at the goal [m/s]."""
        c = self.config
        a = c.max_accel
        v = c.cruise_speed
        s_l, vs = self._s_l, self._vspeed_l
        last = len(s_l) - 1
        reach = (c.cruise_speed ** 2) / (2.0 * a) + 1e-9
        k = bisect_right(s_l, s)
        while k <= last:
            d = s_l[k] - s
            if d > reach and k < last:
                # Corners farther than the braking distance from cruise speed cannot
                # bind, and the vertices are in order: only the goal is left to check.
                k = last
                continue
            if d >= 0.0:
                v = min(v, math.sqrt(vs[k] ** 2 + 2.0 * a * d))
            k += 1
        return min(v, c.max_speed)

    # -- stop limit (the safety monitor's) ------------------------------------------------

    @property
    def progress(self) -> float:
        """Arc length of the vehicle's latest projection onto the path [m]."""
        return self._progress

    @property
    def carrot(self) -> float:
        """Arc length of the carrot [m]."""
        return self._carrot_s

    @property
    def stop(self) -> float:
        """Arc length the carrot never passes [m] (inf: none)."""
        return self._stop

    def set_stop(self, s: float) -> None:
        """Never lead the vehicle past arc length ``s`` [m] (inf: no limit).

        The carrot brakes with ``max_accel`` so that it stops at ``s``; when it is
        already past ``s`` (or too close to brake) it is pulled back onto ``s`` and
        stopped there, which makes the vehicle brake as hard as its controller allows.
        """
        self._stop = float(s) if not math.isnan(s) else 0.0

    def remaining(self) -> np.ndarray:
        """The path from the vehicle's projection to the goal, (n, 3) [m]."""
        s0 = self._progress
        return np.array([self._point_at(s0)] + self._pts_l[bisect_right(self._s_l, s0):])

    def _stop_speed(self, s: float) -> float:
        if math.isinf(self._stop):
            return math.inf
        return math.sqrt(2.0 * self.config.max_accel * max(0.0, self._stop - s))

    # -- following ----------------------------------------------------------------------

    def _start(self, position: Sequence[float], now: float, speed: float) -> None:
        self._progress = self.project(position)
        self._carrot_s = self._progress
        self._carrot_v = min(speed, self.speed_limit(self._carrot_s))
        self._t = float(now)

    def replace(self, path: Sequence[Sequence[float]], position: Sequence[float],
                now: float) -> None:
        """Follow ``path`` from now on, starting at the projection of ``position``.

        The carrot keeps its current speed (bounded by the new path's profile), so a
        replanned path that continues where the vehicle is causes no stop and no jump.
        """
        speed = self._carrot_v
        self._set_path(path)
        self._start(position, now, speed)

    def set_config(self, config: FollowerConfig) -> None:
        path = self.points.copy()
        self.config = config
        self._set_path(path)

    def update(self, position: Sequence[float], now: float,
               velocity: Sequence[float] | None = None) -> FollowerOutput:
        """Setpoint for the measured ``position`` [m] at time ``now`` [s].

        ``velocity`` [m/s], when known, gates goal arrival on ``settle_speed``.
        """
        c = self.config
        try:
            x, y, z = position
            p = (float(x), float(y), float(z))
        except (TypeError, ValueError):
            p = None
        if p is None or not all(math.isfinite(v) for v in p):
            raise ValueError(f'position must be 3 finite numbers, got {position!r}')
        dt = max(0.0, float(now) - self._t)
        self._t = float(now)

        self._progress = self.project(p, self._progress - self.SEARCH_BACK,
                                      self._progress + max(self.SEARCH_AHEAD, 3 * c.lookahead))
        # Carrot: a point mass along the path, integrated over elapsed time (not ticks).
        v_lim = min(self.speed_limit(self._carrot_s), self._stop_speed(self._carrot_s))
        v = min(self._carrot_v + c.max_accel * dt, v_lim)
        s_new = self._carrot_s + 0.5 * (self._carrot_v + v) * dt
        cap = min(self._progress + c.lookahead, self.length)
        if s_new >= self.length - 1e-9:
            s_new, v = self.length, 0.0
        if s_new > cap:
            s_new = cap
        self._carrot_s = max(s_new, min(self._progress, cap))
        if self._carrot_s >= self._stop:
            # Never past the stop point, even behind the vehicle: it must come back.
            self._carrot_s, v = max(0.0, min(self._stop, self.length)), 0.0
            cap = min(cap, self._carrot_s)
        self._carrot_v = min(v, self.speed_limit(self._carrot_s),
                             self._stop_speed(self._carrot_s))

        # Aim at the middle of the hold interval: the setpoint stays for hold_time.
        s_aim = min(self._carrot_s + self._carrot_v * 0.5 * self.hold_time, cap, self._stop)
        target = limit_step(p, self._point_at(s_aim), c.lookahead)
        tx, ty, tz = self._tangent_at(s_aim)
        vel = (0.0, 0.0, 0.0)
        if c.velocity_feedforward and self._carrot_s < self.length:
            cv = self._carrot_v
            vel = limit_speed((tx * cv, ty * cv, tz * cv), c.max_speed)
        if c.yaw_mode == 'path' and math.hypot(tx, ty) > 1e-6:
            self._yaw = math.atan2(ty, tx)
        elif c.yaw_mode == 'fixed':
            self._yaw = self._fixed_yaw

        gx, gy, gz = self._pts_l[-1]
        slow = velocity is None or norm3(velocity) <= c.settle_speed
        reached = (self._carrot_s >= self.length - 1e-9 and slow
                   and norm3((p[0] - gx, p[1] - gy, p[2] - gz)) <= c.goal_tolerance)
        idx = min(bisect_right(self._s_l, self._progress), len(self._pts_l) - 1)
        return FollowerOutput(
            position=target, velocity=vel, yaw=self._yaw, progress=self._progress,
            carrot=self._carrot_s, waypoint_index=self._orig_l[idx],
            distance_to_goal=max(0.0, self.length - self._progress), reached=reached)


def _clip(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one float (the same comparisons, so the same result, ties and
    signed zeros included) without numpy's per-call overhead."""
    x = x if x > lo else lo
    return x if x < hi else hi
