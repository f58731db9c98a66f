"""Depth -> 3D: intrinsics, back-projection, mount and pose transforms, boxes from points.

Frames: pixel (u right, v down) -> camera optical frame (z forward, x right, y down) ->
``base_link`` (FLU) through the camera mount -> ``map`` (ENU) through the vehicle pose at
the image's timestamp, interpolated from a :class:`PoseBuffer`.

Pure numpy; nothing here imports rclpy.
"""

from __future__ import annotations

import bisect
import enum
import math
import threading
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from fm_planner_core.frames import quat_from_euler, quat_to_matrix
from fm_planner_core.geometry import Box

#: Optical axes (x right, y down, z forward) in a camera link frame (x fwd, y left, z up).
R_LINK_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


class FrameError(ValueError):
    """A frame that cannot be used (bad intrinsics, wrong sizes, unknown encoding)."""


@dataclass(frozen=True)
class CameraModel:
    """Pinhole model of an undistorted (rectified/aligned) image [px]."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    def __post_init__(self):
        vals = (self.fx, self.fy, self.cx, self.cy)
        if self.width <= 0 or self.height <= 0:
            raise FrameError(f'image size must be positive, got {self.width}x{self.height}')
        if not all(math.isfinite(v) for v in vals) or self.fx <= 0.0 or self.fy <= 0.0:
            raise FrameError(f'invalid intrinsics fx, fy, cx, cy = {vals}')

    @classmethod
    def from_k(cls, width: int, height: int, k: Sequence[float]) -> 'CameraModel':
        """From CameraInfo's row-major 3x3 ``k``."""
        if len(k) != 9:
            raise FrameError(f'K needs 9 values, got {len(k)}')
        return cls(int(width), int(height), float(k[0]), float(k[4]), float(k[2]),
                   float(k[5]))

    def downsampled(self, factor: int) -> 'CameraModel':
        """Model of ``image[::factor, ::factor]`` (pixel centres kept)."""
        if factor == 1:
            return self
        return CameraModel(-(-self.width // factor), -(-self.height // factor),
                           self.fx / factor, self.fy / factor, self.cx / factor,
                           self.cy / factor)

    def backproject(self, u, v, z) -> np.ndarray:
        """Pixels (u, v) [px] at z-depth z [m] -> (N, 3) optical-frame points [m]."""
        u, v, z = (np.asarray(a, dtype=np.float64) for a in (u, v, z))
        return np.stack([(u - self.cx) / self.fx * z, (v - self.cy) / self.fy * z, z],
                        axis=-1)

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(N, 3) optical-frame points -> (u, v) [px] and z [m] (u, v NaN behind)."""
        p = np.atleast_2d(np.asarray(points, dtype=np.float64))
        z = p[:, 2]
        with np.errstate(divide='ignore', invalid='ignore'):
            u = np.where(z > 0.0, self.fx * p[:, 0] / z + self.cx, np.nan)
            v = np.where(z > 0.0, self.fy * p[:, 1] / z + self.cy, np.nan)
        return u, v, z


@dataclass(frozen=True)
class Mount:
    """Camera link in base_link: position [m] and roll, pitch, yaw [rad] (pitch > 0 = down)."""

    xyz: tuple[float, float, float] = (0.1, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        if len(self.xyz) != 3 or len(self.rpy) != 3 or not all(
                math.isfinite(v) for v in tuple(self.xyz) + tuple(self.rpy)):
            raise ValueError(f'mount needs finite xyz and rpy, got {self.xyz}, {self.rpy}')

    def rotation_body_optical(self) -> np.ndarray:
        """Rotation taking optical-frame vectors to base_link."""
        return quat_to_matrix(quat_from_euler(*self.rpy)) @ R_LINK_OPTICAL


def camera_in_map(position: Sequence[float], orientation: Sequence[float],
                  mount: Mount) -> tuple[np.ndarray, np.ndarray]:
    """Optical centre [m] and rotation optical -> map from a base_link pose in map.

    Args:
        position: base_link origin in map [m].
        orientation: base_link attitude, quaternion (w, x, y, z).
    """
    r_wb = quat_to_matrix(orientation)
    origin = np.asarray(position, dtype=float) + r_wb @ np.asarray(mount.xyz, dtype=float)
    return origin, r_wb @ mount.rotation_body_optical()


# --------------------------------------------------------------------------- poses

class PoseLookupError(LookupError):
    """No pose for an image stamp; ``code`` says why."""

    class Code(enum.Enum):
        EMPTY = 'no pose received yet'
        TOO_OLD = 'image is older than the pose buffer'
        TOO_NEW = 'image is newer than the latest pose (beyond the tolerance)'

    def __init__(self, code: 'PoseLookupError.Code', message: str):
        super().__init__(f'{code.value}: {message}')
        self.code = code


def _slerp(q0: np.ndarray, q1: np.ndarray, s: float) -> np.ndarray:
    d = float(np.dot(q0, q1))
    if d < 0.0:  # shortest arc
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + s * (q1 - q0)
    else:
        th = math.acos(d)
        q = (math.sin((1.0 - s) * th) * q0 + math.sin(s * th) * q1) / math.sin(th)
    return q / np.linalg.norm(q)


class PoseBuffer:
    """Short history of stamped vehicle poses; interpolates the pose at an image stamp.

    Args:
        length: seconds of history kept [s].
        tolerance: how far past the newest pose (or before the oldest) a lookup may
            reach, answered with that end pose [s]. Cameras and pose sources run on
            separate clocks and rates; a camera frame usually lands between two poses.

    Thread-safe: the detector node adds poses and looks them up from two callback
    groups of a MultiThreadedExecutor.
    """

    def __init__(self, length: float = 2.0, tolerance: float = 0.05):
        if not (length > 0.0 and math.isfinite(length)) or not (tolerance >= 0.0):
            raise ValueError(f'need length > 0 and tolerance >= 0, got {length}, {tolerance}')
        self.length = float(length)
        self.tolerance = float(tolerance)
        self._t: list[float] = []
        self._p: list[np.ndarray] = []
        self._q: list[np.ndarray] = []
        # The three lists change together: one lock, re-entrant (add() may clear()).
        self._lock = threading.RLock()

    def __len__(self) -> int:
        with self._lock:
            return len(self._t)

    def clear(self) -> None:
        with self._lock:
            self._t.clear(); self._p.clear(); self._q.clear()  # noqa: E702

    def add(self, t: float, position: Sequence[float], orientation: Sequence[float]) -> None:
        """Add a pose at time ``t`` [s]; non-finite or zero quaternions raise ValueError."""
        p = np.asarray(position, dtype=float)
        q = np.asarray(orientation, dtype=float)
        n = float(np.linalg.norm(q)) if q.shape == (4,) else 0.0
        if (p.shape != (3,) or not np.all(np.isfinite(p)) or not math.isfinite(t)
                or not math.isfinite(n) or n < 1e-6):
            raise ValueError(f'invalid pose at t={t}: {position}, {orientation}')
        q = q / n
        with self._lock:
            if self._t and t < self._t[-1] - self.length:
                self.clear()  # clock jumped back (bag loop, sim reset): start over
            i = bisect.bisect_right(self._t, t)
            if i > 0 and self._t[i - 1] == t:
                self._p[i - 1], self._q[i - 1] = p, q
            else:
                self._t.insert(i, t); self._p.insert(i, p); self._q.insert(i, q)  # noqa: E702
            while self._t and self._t[0] < self._t[-1] - self.length:
                del self._t[0], self._p[0], self._q[0]

    def lookup(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and quaternion (w, x, y, z) at time ``t`` [s].

        Raises:
            PoseLookupError: buffer empty, or ``t`` outside it by more than the tolerance.
        """
        with self._lock:
            return self._lookup(t)

    def _lookup(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        if not self._t:
            raise PoseLookupError(PoseLookupError.Code.EMPTY, f'at t={t:.3f}')
        if t <= self._t[0]:
            if self._t[0] - t > self.tolerance:
                raise PoseLookupError(PoseLookupError.Code.TOO_OLD,
                                      f'image t={t:.3f} s, oldest pose {self._t[0]:.3f} s')
            return self._p[0].copy(), self._q[0].copy()
        if t >= self._t[-1]:
            if t - self._t[-1] > self.tolerance:
                raise PoseLookupError(PoseLookupError.Code.TOO_NEW,
                                      f'image t={t:.3f} s, newest pose {self._t[-1]:.3f} s')
            return self._p[-1].copy(), self._q[-1].copy()
        i = bisect.bisect_right(self._t, t)
        t0, t1 = self._t[i - 1], self._t[i]
        s = (t - t0) / (t1 - t0)
        return (self._p[i - 1] + s * (self._p[i] - self._p[i - 1]),
                _slerp(self._q[i - 1], self._q[i], s))


# --------------------------------------------------------------------------- depth

def depth_to_meters(raw: np.ndarray, encoding: str, unit_scale: float = 0.001) -> np.ndarray:
    """Depth image -> float32 metres with NaN where there is no data.

    Args:
        raw: HxW array as received.
        encoding: '16UC1'/'mono16' (integer units of ``unit_scale`` m, 0 = no data) or
            '32FC1' (metres; 0, NaN and +-inf = no data).
        unit_scale: metres per unit for integer encodings (RealSense: 0.001).
    """
    if raw.ndim != 2:
        raise FrameError(f'depth must be single-channel, got shape {raw.shape}')
    enc = encoding.upper()
    if enc in ('16UC1', 'MONO16'):
        # One pass: the cast to float32 happens inside the multiply.
        d = np.multiply(raw, np.float32(unit_scale), dtype=np.float32)
        np.copyto(d, np.float32(np.nan), where=raw == 0)
        return d
    if enc == '32FC1':
        d = raw.astype(np.float32, copy=True)
        d[~np.isfinite(d) | (d <= 0.0)] = np.nan
        return d
    raise FrameError(f'unsupported depth encoding {encoding!r} (16UC1, mono16, 32FC1)')


@dataclass(frozen=True)
class BoxEstimate:
    """A 3D box from one detection, with what the camera could not see."""

    box: Box
    n_points: int
    range: float  # horizontal distance camera -> nearest point [m]
    truncated: bool  # the detection touches the image border
    side_cut: bool = False  # ... its left or right border (the footprint is partial)


def sorted_quantile(s: np.ndarray, q: float):
    """``np.quantile(x, q, axis=-1)`` (method 'linear', ``q`` a Python float) of an ``x``
    sorted along its last axis: the same value, bit for bit, without numpy's partition.

    A region needs a dozen quantiles of the same points; one sort serves them all, and
    each np.quantile call would copy and partition the points again. ``s`` may also be
    partitioned instead of sorted, at the two indexes around ``(n - 1) * q`` and at
    ``n - 1`` (the largest value, where NaN sorts: then the result is NaN, as numpy's).
    It follows numpy 2's own steps (test_detector_exact pins it to np.quantile).
    """
    if not 0.0 <= q <= 1.0:
        raise ValueError(f'quantile must be in [0, 1], got {q}')
    n = s.shape[-1]
    v = (n - 1) * q  # numpy's virtual index of the 'linear' method
    if v >= n - 1:  # numpy takes the last value twice, with gamma = v + 1
        i = j = n - 1
        t = v + 1.0
    else:
        i = math.floor(v)
        j = i + 1
        t = v - i
    a, b = s[..., i], s[..., j]
    diff = b - a
    # numpy's _lerp, in the array's dtype (a Python float t is weak: float32 stays float32)
    r = b - diff * (1.0 - t) if t >= 0.5 else a + diff * t
    last = s[..., n - 1]
    if np.any(np.isnan(last)):
        r = np.where(np.isnan(last), last, r)
    return r


def quantile_1d(values: np.ndarray, q: float) -> float:
    """``float(np.quantile(values, q))`` of a 1-D array, via one np.partition."""
    n = len(values)
    i = min(math.floor((n - 1) * q), n - 1)
    kth = sorted({i, min(i + 1, n - 1), n - 1})  # what sorted_quantile reads
    return float(sorted_quantile(np.partition(values, kth), q))


def sorted_histogram(values: np.ndarray, bins: int, first: float,
                     last: float) -> tuple[np.ndarray, np.ndarray]:
    """``np.histogram(values, bins, range=(first, last))`` of sorted 1-D ``values``:
    the same counts and edges, from one bisection per edge instead of a pass over
    every value. Bins are closed on the left, the last one on both sides."""
    if first > last:
        raise ValueError('max must be larger than min in range parameter.')
    if not (np.isfinite(first) and np.isfinite(last)):
        raise ValueError(f'supplied range of [{first}, {last}] is not finite')
    if first == last:
        first, last = first - 0.5, last + 0.5
    dtype = np.result_type(first, last, values)
    if np.issubdtype(dtype, np.integer):
        dtype = np.result_type(dtype, float)
    edges = np.linspace(first, last, bins + 1, endpoint=True, dtype=dtype)
    cum = np.concatenate((values.searchsorted(edges[:-1], 'left'),
                          values.searchsorted(edges[-1:], 'right')))
    return np.diff(cum), edges


def _face_peak(values: np.ndarray, lo: float, hi: float, low_side: bool) -> float:
    """Coordinate of the face nearest the camera along one axis [m].

    The points of a face turned towards the camera pile up at its coordinate, spread by
    the depth noise (symmetrically), so the histogram peak in the near half of the
    range locates the face without the noise bias a low quantile has. Falls back to the
    quantile when there is no clear peak (the face is not visible).

    ``values`` must be sorted (see :func:`sorted_histogram`).
    """
    span = hi - lo
    if span <= 0.04 or len(values) < 50:
        return lo if low_side else hi
    bins = int(min(60, max(8, span / 0.02)))
    hist, edges = sorted_histogram(values, bins, lo - 0.1 * span, hi + 0.1 * span)
    hist = np.convolve(hist, np.ones(3) / 3.0, mode='same')
    n = len(hist)
    half = slice(0, n // 2) if low_side else slice(n // 2, n)
    k = int(np.argmax(hist[half])) + (0 if low_side else n // 2)
    if hist[k] < 2.0 * hist.mean():
        return lo if low_side else hi
    # Centroid of the peak's three bins: sub-bin resolution.
    ks = np.arange(max(0, k - 1), min(n, k + 2))
    centres = 0.5 * (edges[ks] + edges[ks + 1])
    return float(np.sum(centres * hist[ks]) / max(np.sum(hist[ks]), 1e-9))


def box_from_points(points: np.ndarray, camera: np.ndarray, floor_z: float = 0.0,
                    snap_to_floor: float = 0.15, quantile: float = 0.01,
                    label: str = 'obstacle', confidence: float = 1.0,
                    min_size: float = 0.05, lateral_pad: float = 0.0) -> Box:
    """Axis-aligned box (map) from an object's visible surface points.

    A depth camera sees only the faces turned towards it, so the depth extent of an
    object is often unknown. We assume a square footprint: side = max(x extent,
    y extent); on an axis whose measured extent is smaller than that, the box is
    extended away from the camera from the near face. Near faces are located by the
    histogram peak of their points (unbiased under depth noise), far ends and lateral
    ends by the ``quantile`` / ``1 - quantile`` of the points, widened by
    ``lateral_pad`` [m] (what edge filtering removed at the silhouette). The bottom
    snaps to the floor when the lowest points are within ``snap_to_floor`` [m] of it
    (obstacles stand on the floor; the floor filter removed their lowest centimetres).

    Args:
        points: (N, 3) points in map [m], N >= 1.
        camera: optical centre in map [m].
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise ValueError(f'need (N, 3) points, got {p.shape}')
    s = np.ascontiguousarray(p.T)
    s.sort(axis=1)
    return box_from_sorted_points(s, camera, floor_z, snap_to_floor, quantile, label,
                                  confidence, min_size, lateral_pad)


def box_from_sorted_points(s: np.ndarray, camera: np.ndarray, floor_z: float = 0.0,
                           snap_to_floor: float = 0.15, quantile: float = 0.01,
                           label: str = 'obstacle', confidence: float = 1.0,
                           min_size: float = 0.05, lateral_pad: float = 0.0) -> Box:
    """:func:`box_from_points` of points given as (3, N) float64 coordinates [m], each
    row sorted (the coordinates need not come from the same points any more): callers
    that already sorted them for other quantiles save the sort."""
    lo = sorted_quantile(s, quantile)
    hi = sorted_quantile(s, 1.0 - quantile)
    near = {}
    for a in (0, 1):
        if camera[a] <= lo[a]:
            near[a] = 'lo'
            lo[a] = _face_peak(s[a], lo[a], hi[a], True)
            hi[a] += lateral_pad
        elif camera[a] >= hi[a]:
            near[a] = 'hi'
            hi[a] = _face_peak(s[a], lo[a], hi[a], False)
            lo[a] -= lateral_pad
        else:
            lo[a] -= lateral_pad
            hi[a] += lateral_pad
    ext = np.maximum(hi - lo, min_size)
    side = float(max(ext[0], ext[1]))
    c = np.empty(3)
    size = np.empty(3)
    for a in (0, 1):
        size[a] = side
        if ext[a] >= side - 1e-9 or a not in near:
            c[a] = 0.5 * (lo[a] + hi[a])
        elif near[a] == 'lo':
            c[a] = lo[a] + 0.5 * side  # camera on the low side: box goes +a
        else:
            c[a] = hi[a] - 0.5 * side
    z0 = floor_z if lo[2] - floor_z <= snap_to_floor else lo[2]
    z1 = max(hi[2], z0 + min_size)
    c[2], size[2] = 0.5 * (z0 + z1), z1 - z0
    return Box(tuple(c), tuple(size), label=label, confidence=float(confidence))
