"""Pure safety checks of the executor: path validation against a geofence, speed limits.

A path that fails any check is rejected as a whole with a :class:`PathRejected` that says
which point broke which rule; the executor then keeps holding where it is.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

#: Points closer than this to their predecessor are dropped as duplicates [m].
DUPLICATE_EPS = 1e-6
#: Upper bound on accepted path size (a planner bug, not a plan, beyond this).
MAX_POINTS = 100_000


class RejectReason(enum.IntEnum):
    EMPTY = 1
    NON_FINITE = 2
    OUT_OF_GEOFENCE = 3
    WRONG_FRAME = 4
    TOO_LONG = 5
    UNSAFE = 6          # fails the safety monitor's check against the latest obstacles
    STALE = 7           # planned before the executor started, or older than max_path_age
    WRONG_GOAL = 8      # ends elsewhere than the latest goal_pose


class PathRejected(ValueError):
    """A path the executor refuses to fly; ``reason`` is a :class:`RejectReason`."""

    def __init__(self, reason: RejectReason, message: str, index: int = -1):
        super().__init__(message)
        self.reason = reason
        self.index = index

    def __str__(self) -> str:
        return f'{self.reason.name}: {self.args[0]}'


@dataclass(frozen=True)
class Geofence:
    """Axis-aligned box the vehicle must stay in, map frame (ENU) [m]."""

    x: tuple[float, float] = (-3.5, 3.5)
    y: tuple[float, float] = (-8.5, 8.5)
    z: tuple[float, float] = (0.0, 3.0)

    def __post_init__(self):
        for name in ('x', 'y', 'z'):
            lo, hi = (float(v) for v in getattr(self, name))
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ValueError(f'geofence {name} range must be finite with lo < hi, '
                                 f'got [{lo}, {hi}]')
            object.__setattr__(self, name, (lo, hi))

    @property
    def lo(self) -> np.ndarray:
        return np.array([self.x[0], self.y[0], self.z[0]])

    @property
    def hi(self) -> np.ndarray:
        return np.array([self.x[1], self.y[1], self.z[1]])

    def contains(self, p: Sequence[float], tol: float = 1e-9) -> bool:
        q = np.asarray(p, dtype=float)
        return bool(np.all(q >= self.lo - tol) and np.all(q <= self.hi + tol))

    def shrunk(self, margin: float) -> 'Geofence':
        """The fence moved inwards by ``margin`` [m] on every side (the body radius: the
        whole vehicle, not only its centre, must stay inside)."""
        m = float(margin)
        if not (math.isfinite(m) and m >= 0.0):
            raise ValueError(f'geofence margin must be finite and >= 0, got {m}')
        lo, hi = self.lo + m, self.hi - m
        if np.any(lo >= hi):
            raise ValueError(f'geofence is too small for a body radius of {m} m')
        return Geofence((lo[0], hi[0]), (lo[1], hi[1]), (lo[2], hi[2]))

    def clamp(self, p: Sequence[float]) -> tuple[float, float, float]:
        """Nearest point inside the fence [m]."""
        q = np.clip(np.asarray(p, dtype=float), self.lo, self.hi)
        return (float(q[0]), float(q[1]), float(q[2]))


def validate_path(points: Sequence[Sequence[float]], geofence: Geofence, frame_id: str = 'map',
                  expected_frame: str = 'map') -> list[tuple[float, float, float]]:
    """Check a path and return it as a list of (x, y, z) [m] without duplicate points.

    Raises:
        PathRejected: empty path, wrong frame, a NaN/inf coordinate, or a point outside
            the geofence (the message names the first offending point).
    """
    if frame_id.lstrip('/') != expected_frame.lstrip('/'):
        raise PathRejected(RejectReason.WRONG_FRAME,
                           f"path frame '{frame_id}' is not '{expected_frame}'")
    if len(points) == 0:
        raise PathRejected(RejectReason.EMPTY, 'path has no poses')
    if len(points) > MAX_POINTS:
        raise PathRejected(RejectReason.TOO_LONG,
                           f'path has {len(points)} poses (limit {MAX_POINTS})')
    out: list[tuple[float, float, float]] = []
    for i, p in enumerate(points):
        if len(p) != 3:
            raise PathRejected(RejectReason.NON_FINITE, f'pose {i} has {len(p)} coordinates', i)
        q = tuple(float(v) for v in p)
        if not all(math.isfinite(v) for v in q):
            raise PathRejected(RejectReason.NON_FINITE,
                               f'pose {i} is not finite: ({q[0]}, {q[1]}, {q[2]})', i)
        if not geofence.contains(q):
            raise PathRejected(
                RejectReason.OUT_OF_GEOFENCE,
                f'pose {i} ({q[0]:.2f}, {q[1]:.2f}, {q[2]:.2f}) is outside the geofence '
                f'x[{geofence.x[0]}, {geofence.x[1]}] y[{geofence.y[0]}, {geofence.y[1]}] '
                f'z[{geofence.z[0]}, {geofence.z[1]}]', i)
        if out and math.dist(out[-1], q) < DUPLICATE_EPS:
            continue
        out.append(q)
    return out


def check_path_fresh(stamp: float, now: float, started_at: float, max_age: float,
                     end: Sequence[float] | None = None, goal: Sequence[float] | None = None,
                     goal_tolerance: float = 0.3) -> None:
    """Refuse a path that is not for this executor's current task.

    ``planned_path`` is latched: a restarted executor receives the last path at once.
    Args:
        stamp: the path's header stamp [s] (0: unknown age, refused).
        now: receipt time, same clock [s].
        started_at: when the executor started [s]; older paths are refused.
        max_age: the most a path may be old at receipt [s].
        end: the path's last point [m]; goal: the latest goal_pose [m] (None: none seen).

    Raises:
        PathRejected: STALE or WRONG_GOAL.
    """
    if not (math.isfinite(stamp) and stamp > 0.0):
        raise PathRejected(RejectReason.STALE, 'path has no stamp (its age is unknown)')
    if stamp < started_at:
        raise PathRejected(RejectReason.STALE, f'path was planned {started_at - stamp:.1f} s '
                           'before the executor started (a latched leftover)')
    if now - stamp > max_age:
        raise PathRejected(RejectReason.STALE, f'path is {now - stamp:.1f} s old at receipt '
                           f'(max_path_age {max_age:.1f} s)')
    if end is not None and goal is not None and math.dist(end, goal) > goal_tolerance:
        raise PathRejected(RejectReason.WRONG_GOAL,
                           f'path ends at ({end[0]:.2f}, {end[1]:.2f}, {end[2]:.2f}), '
                           f'{math.dist(end, goal):.2f} m from the latest goal '
                           f'({goal[0]:.2f}, {goal[1]:.2f}, {goal[2]:.2f})')


def norm3(v: Sequence[float]) -> float:
    """Length of a 3-vector (same units as ``v``), in plain floats.

    The squares are summed in index order, as ``np.linalg.norm`` does for three
    elements, so the result is the same to the bit; at a tenth of its cost, which
    mattered on the executor's per-tick path (profiled).
    """
    x, y, z = v
    return math.sqrt(x * x + y * y + z * z)


def limit_speed(v: Sequence[float], max_speed: float) -> tuple[float, float, float]:
    """Scale a velocity [m/s] down to at most ``max_speed`` (direction kept)."""
    x, y, z = (float(c) for c in v)
    n = norm3((x, y, z))
    if not math.isfinite(n):
        return (0.0, 0.0, 0.0)
    if n > max_speed > 0.0:
        f = max_speed / n
        x, y, z = x * f, y * f, z * f
    elif max_speed <= 0.0:
        x = y = z = 0.0
    return (x, y, z)


def limit_step(origin: Sequence[float], target: Sequence[float],
               max_distance: float) -> tuple[float, float, float]:
    """``target`` moved towards ``origin`` so that it is at most ``max_distance`` away [m].

    Bounds how far a position setpoint leads the vehicle: PX4's position controller turns
    the offset into a velocity demand, so a capped offset caps the commanded speed.
    """
    ox, oy, oz = (float(c) for c in origin)
    dx, dy, dz = (float(c) - o for c, o in zip(target, (ox, oy, oz)))
    n = norm3((dx, dy, dz))
    if n > max_distance > 0.0:
        f = max_distance / n
        dx, dy, dz = dx * f, dy * f, dz * f
    return (ox + dx, oy + dy, oz + dz)
