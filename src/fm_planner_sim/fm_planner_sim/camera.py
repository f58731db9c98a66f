"""Synthetic forward-looking RGB-D camera (RealSense D435i-like), pure numpy, no rclpy.

Renders, by vectorised ray casting, what a camera mounted on the simulated vehicle sees:
axis-aligned box obstacles, a floor (z = 0) and the walls/ceiling of a room. Outputs are
what the RealSense ROS driver publishes: an rgb8 colour image, depth aligned to colour
(z-depth along the optical axis, the driver's 16UC1 millimetres with 0 = no data, or 32FC1
metres with NaN = no data) and pinhole intrinsics.

Frames:

* world: ``map``, ENU (REP-103), z up.
* body: ``base_link``, FLU (x forward, y left, z up); the vehicle pose gives body -> map.
* camera link: the mount's frame (x forward), placed by :class:`Mount` in base_link.
  ``pitch > 0`` tilts the camera down (right-handed rotation about the left axis).
* optical: z forward, x right, y down (REP-103 ``*_optical_frame``).

Imperfections (all off by default, seeded): depth noise whose sigma grows with the square
of the range like an active stereo camera's, holes along depth edges (where stereo
matching fails), random dropouts, range limits, per-frame exposure jitter and per-pixel
colour noise. The noise is spatially uncorrelated, which is kinder than a real D435i's
(its errors are correlated over a few pixels).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np

from fm_planner_core.frames import quat_from_euler, quat_to_matrix
from fm_planner_core.geometry import Bounds, Box

#: Optical frame axes expressed in the camera link frame (columns: x right, y down, z fwd).
R_LINK_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])

#: Surface codes in :attr:`Frame.surface` (box hits carry the box index >= 0).
NO_HIT, FLOOR, WALL, CEILING = -1, -2, -3, -4


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics [px] of an undistorted image (D435i colour at 640x480 default)."""

    width: int = 640
    height: int = 480
    fx: float = 615.0
    fy: float = 615.0
    cx: float = 320.0
    cy: float = 240.0

    def __post_init__(self):
        if self.width <= 0 or self.height <= 0:
            raise ValueError(f'image size must be positive, got {self.width}x{self.height}')
        vals = (self.fx, self.fy, self.cx, self.cy)
        if not all(math.isfinite(v) for v in vals) or self.fx <= 0 or self.fy <= 0:
            raise ValueError(f'invalid intrinsics {vals}')


@dataclass(frozen=True)
class Mount:
    """Camera link pose in base_link: position [m] and roll, pitch, yaw [rad] (ZYX)."""

    xyz: tuple[float, float, float] = (0.1, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def rotation_body_optical(self) -> np.ndarray:
        """Rotation taking optical-frame vectors to base_link."""
        return quat_to_matrix(quat_from_euler(*self.rpy)) @ R_LINK_OPTICAL


@dataclass(frozen=True)
class Imperfections:
    """Sensor imperfections; every value 0 disables that effect.

    Attributes:
        min_range, max_range: depth outside [min_range, max_range] reads as no data [m].
        depth_noise_base: constant part of the depth sigma [m].
        depth_noise_coeff: sigma = base + coeff * z**2 [1/m] (D435i: about 0.005).
        edge_hole_px: pixels on each side of a depth edge that may lose their depth.
        edge_hole_prob: probability that such a pixel is a hole.
        edge_threshold: relative depth jump between neighbours that counts as an edge.
        dropout_prob: probability that any pixel has no depth.
        color_noise_std: per-pixel colour noise sigma [0-255 units].
        exposure_std: per-frame relative gain jitter (0.05 = 5 %).
    """

    min_range: float = 0.3
    max_range: float = 10.0
    depth_noise_base: float = 0.0
    depth_noise_coeff: float = 0.0
    edge_hole_px: int = 0
    edge_hole_prob: float = 0.0
    edge_threshold: float = 0.05
    dropout_prob: float = 0.0
    color_noise_std: float = 0.0
    exposure_std: float = 0.0

    def __post_init__(self):
        if not (0.0 <= self.min_range < self.max_range) or not math.isfinite(self.max_range):
            raise ValueError(f'need 0 <= min_range < max_range, got '
                             f'{self.min_range}, {self.max_range}')
        for name in ('depth_noise_base', 'depth_noise_coeff', 'edge_threshold',
                     'color_noise_std', 'exposure_std'):
            v = getattr(self, name)
            if not math.isfinite(v) or v < 0.0:
                raise ValueError(f'{name} must be finite and >= 0, got {v}')
        for name in ('edge_hole_prob', 'dropout_prob'):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f'{name} must be in [0, 1], got {v}')
        if self.edge_hole_px < 0:
            raise ValueError('edge_hole_px must be >= 0')

    @classmethod
    def realsense(cls, **overrides) -> 'Imperfections':
        """Values resembling a D435i indoors (about 2 % depth error at 2 m)."""
        base = cls(depth_noise_base=0.002, depth_noise_coeff=0.005, edge_hole_px=2,
                   edge_hole_prob=0.6, dropout_prob=0.01, color_noise_std=4.0,
                   exposure_std=0.05)
        return replace(base, **overrides)


@dataclass
class Frame:
    """One rendered frame.

    Attributes:
        color: HxWx3 uint8 RGB.
        depth: HxW float32 z-depth [m], NaN where there is no data.
        surface: HxW int16: box index (>= 0) or NO_HIT/FLOOR/WALL/CEILING.
        visible: box id -> number of pixels where that box is seen.
        camera_position: optical centre in map [m].
        camera_rotation: rotation optical -> map.
    """

    color: np.ndarray
    depth: np.ndarray
    surface: np.ndarray
    visible: dict[str, int]
    camera_position: np.ndarray
    camera_rotation: np.ndarray

    def depth_16uc1(self) -> np.ndarray:
        """Depth as the RealSense driver's 16UC1: millimetres, 0 = no data."""
        d = np.nan_to_num(self.depth, nan=0.0) * 1000.0
        return np.clip(np.rint(d), 0, 65535).astype(np.uint16)

    def depth_32fc1(self) -> np.ndarray:
        """Depth as 32FC1 metres, NaN = no data (REP-118)."""
        return self.depth.astype(np.float32, copy=False)


# Colour palette for boxes (RGB), picked to be distinct from the grey floor and walls.
_PALETTE = np.array([[220, 60, 50], [40, 120, 220], [240, 170, 30], [60, 170, 80],
                     [170, 70, 200], [30, 190, 190], [230, 110, 170], [140, 100, 50]],
                    dtype=np.float32)
# Shading per hit face: index = 2 * axis + (1 if the face normal points +axis).
_FACE_SHADE = np.array([0.70, 0.85, 0.60, 0.78, 0.55, 1.0], dtype=np.float32)


def room_from_bounds(bounds: Bounds, margin: float = 1.0) -> Bounds:
    """A room around a workspace: walls ``margin`` [m] outside it, floor at z = 0."""
    return Bounds(bounds.xmin - margin, bounds.xmax + margin, bounds.ymin - margin,
                  bounds.ymax + margin, 0.0, bounds.zmax + margin)


class RGBDCamera:
    """Vectorised ray-casting RGB-D renderer.

    Args:
        obstacles: boxes in map [m].
        room: walls, floor and ceiling (interior of this box); None renders only an
            infinite floor at z = 0 (rays that miss everything have no depth).
        intrinsics, mount, imperfections: see the classes.
        seed: seed of the noise generator (same seed, same noise sequence).
    """

    def __init__(self, obstacles: Sequence[Box] = (), room: Bounds | None = None,
                 intrinsics: Intrinsics | None = None, mount: Mount | None = None,
                 imperfections: Imperfections | None = None, seed: int = 0):
        self.intrinsics = intrinsics or Intrinsics()
        self.mount = mount or Mount()
        self.imperfections = imperfections or Imperfections()
        self.room = room
        self.rng = np.random.default_rng(seed)
        self._pool = None
        self._ipool, self._ipool_std = None, None
        self.set_obstacles(obstacles)
        k = self.intrinsics
        u = (np.arange(k.width, dtype=np.float32) - k.cx) / k.fx
        v = (np.arange(k.height, dtype=np.float32) - k.cy) / k.fy
        # Optical-frame rays (u, v, 1): unit z, so a hit parameter t is the z-depth itself.
        self._u, self._v = u, v

    def set_obstacles(self, obstacles: Sequence[Box]) -> None:
        """Replace the obstacle set (e.g. when the simulator publishes a new one)."""
        self.obstacles = tuple(obstacles)
        self._lut = None

    def camera_pose(self, position: Sequence[float], orientation: Sequence[float]
                    ) -> tuple[np.ndarray, np.ndarray]:
        """Optical centre [m] and rotation optical -> map for a body pose in map.

        Args:
            position: base_link origin in map [m].
            orientation: base_link attitude in map, quaternion (w, x, y, z).
        """
        r_wb = quat_to_matrix(orientation)
        p = np.asarray(position, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f'invalid camera position {position}')
        origin = p + r_wb @ np.asarray(self.mount.xyz, dtype=float)
        return origin, r_wb @ self.mount.rotation_body_optical()

    def _box_window(self, box: Box, origin: np.ndarray, r_wo: np.ndarray):
        """Pixel window (r0, r1, c0, c1) that can contain the box, or None if unseen."""
        k = self.intrinsics
        lo, hi = box.lo, box.hi
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                            for z in (lo[2], hi[2])])
        pc = (corners - origin) @ r_wo  # rows: corners in the optical frame
        if np.all(pc[:, 2] <= 0.0):
            return None
        if np.any(pc[:, 2] <= 1e-3):
            return 0, k.height, 0, k.width
        u = k.fx * pc[:, 0] / pc[:, 2] + k.cx
        v = k.fy * pc[:, 1] / pc[:, 2] + k.cy
        c0, c1 = int(max(0, math.floor(u.min()) - 1)), int(min(k.width, math.ceil(u.max()) + 2))
        r0, r1 = int(max(0, math.floor(v.min()) - 1)), int(min(k.height, math.ceil(v.max()) + 2))
        if c0 >= c1 or r0 >= r1:
            return None
        return r0, r1, c0, c1

    def box_fully_in_view(self, box: Box, origin: np.ndarray, r_wo: np.ndarray,
                          margin_px: int = 2) -> bool:
        """Whether all 8 corners of ``box`` project inside the image (in front)."""
        k = self.intrinsics
        lo, hi = box.lo, box.hi
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                            for z in (lo[2], hi[2])])
        pc = (corners - origin) @ r_wo
        if np.any(pc[:, 2] <= 1e-3):
            return False
        u = k.fx * pc[:, 0] / pc[:, 2] + k.cx
        v = k.fy * pc[:, 1] / pc[:, 2] + k.cy
        return bool(u.min() >= margin_px and v.min() >= margin_px
                    and u.max() <= k.width - 1 - margin_px
                    and v.max() <= k.height - 1 - margin_px)

    def render(self, position: Sequence[float], orientation: Sequence[float]) -> Frame:
        """Render one frame from the vehicle pose (base_link in map, quaternion w,x,y,z)."""
        k = self.intrinsics
        h, w = k.height, k.width
        origin, r_wo = self.camera_pose(position, orientation)
        o = origin.astype(np.float32)
        r = r_wo.astype(np.float32)
        # World ray directions per axis (structure of arrays; z_opt = 1 so t = z-depth).
        d = [r[i, 0] * self._u[None, :] + r[i, 1] * self._v[:, None] + r[i, 2]
             for i in range(3)]
        for a in d:
            a[a == 0.0] = np.float32(1e-12)
        inv = [np.float32(1.0) / a for a in d]
        depth = np.full((h, w), np.inf, dtype=np.float32)
        # Colour-table code per pixel (see _shade); 0 = backdrop.
        code = np.zeros((h, w), dtype=np.int16)
        surface = np.full((h, w), NO_HIT, dtype=np.int16)

        if self.room is not None:
            lo, hi = self.room.lo, self.room.hi
            t_ax = [np.where(d[i] > 0.0, (np.float32(hi[i]) - o[i]) * inv[i],
                             (np.float32(lo[i]) - o[i]) * inv[i]) for i in range(3)]
            txy = np.minimum(t_ax[0], t_ax[1])
            is_z = t_ax[2] < txy
            t = np.where(is_z, t_ax[2], txy)
            ok = t > 0.0
            depth[ok] = t[ok]
            surface[ok] = WALL
            code[ok] = np.where(t_ax[0] < t_ax[1], 1 + (d[0] < 0.0), 3 + (d[1] < 0.0))[ok]
            floor = ok & is_z & (d[2] < 0.0)
            ceil = ok & is_z & (d[2] > 0.0)
            surface[floor] = FLOOR
            surface[ceil] = CEILING
            code[ceil] = 5
        else:
            floor = (d[2] < 0.0)
            t = -o[2] * inv[2]
            floor &= t > 0.0
            depth[floor] = t[floor]
            surface[floor] = FLOOR
        if np.any(floor):
            # 0.5 m checkerboard: texture for colour-based detectors to cope with.
            tf = depth[floor]
            chk = (np.floor((o[0] + d[0][floor] * tf) * 2.0)
                   + np.floor((o[1] + d[1][floor] * tf) * 2.0)) % 2.0
            code[floor] = 6 + chk.astype(np.int16)

        for index, box in enumerate(self.obstacles):
            win = self._box_window(box, origin, r_wo)
            if win is None:
                continue
            sl = (slice(win[0], win[1]), slice(win[2], win[3]))
            lo, hi = box.lo, box.hi
            tn = tf = None
            axis = None
            for i in range(3):
                ii = inv[i][sl]
                a = (np.float32(lo[i]) - o[i]) * ii
                b = (np.float32(hi[i]) - o[i]) * ii
                near, far = np.minimum(a, b), np.maximum(a, b)
                if tn is None:
                    tn, tf, axis = near, far, np.zeros(near.shape, np.int16)
                else:
                    upd = near > tn
                    tn = np.where(upd, near, tn)
                    axis[upd] = i
                    tf = np.minimum(tf, far)
            dsl = depth[sl]
            hit = (tn <= tf) & (tn > 0.0) & (tn < dsl)
            if not np.any(hit):
                continue
            dsl[hit] = tn[hit]
            surface[sl][hit] = index
            # Face index 2*axis + (normal points +axis, i.e. the ray runs -axis).
            ax = axis[hit]
            dh = np.where(ax == 0, d[0][sl][hit], np.where(ax == 1, d[1][sl][hit],
                                                            d[2][sl][hit]))
            code[sl][hit] = 8 + 6 * index + 2 * ax + (dh < 0.0)

        color = self._shade(code)
        depth[~np.isfinite(depth)] = np.nan
        depth = self._degrade_depth(depth)
        counts = np.bincount(surface[surface >= 0].ravel(), minlength=len(self.obstacles))
        visible = {(box.id or str(i)): int(counts[i]) for i, box in enumerate(self.obstacles)
                   if counts[i] > 0}
        return Frame(color, depth, surface, visible, origin, r_wo)

    def _color_table(self) -> np.ndarray:
        n = len(self.obstacles)
        if self._lut is None or len(self._lut) != 8 + 6 * n:
            lut = np.zeros((8 + 6 * n, 3), dtype=np.float32)
            lut[0] = (150.0, 170.0, 190.0)  # no hit: a pale backdrop
            wall = np.array([205.0, 195.0, 175.0], dtype=np.float32)
            for j in range(4):  # walls facing -x, +x, -y, +y
                lut[1 + j] = wall * (0.8 + 0.2 * _FACE_SHADE[j])
            lut[5] = (235.0, 235.0, 230.0)  # ceiling
            lut[6] = (95.0, 95.0, 90.0)  # floor tiles
            lut[7] = (130.0, 130.0, 123.0)
            for i in range(n):
                lut[8 + 6 * i: 14 + 6 * i] = (_PALETTE[i % len(_PALETTE)][None, :]
                                              * _FACE_SHADE[:, None])
            self._lut = lut
        return self._lut

    def _shade(self, code: np.ndarray) -> np.ndarray:
        """RGB uint8 image from the per-pixel colour codes, with exposure and noise.

        Exposure scales the (tiny) colour table, not the image; colour noise is added
        in int16 from a pool of pre-drawn values.
        """
        imp = self.imperfections
        lut = self._color_table()
        if imp.exposure_std > 0.0:
            lut = lut * np.float32(max(0.2, 1.0 + imp.exposure_std * self.rng.standard_normal()))
        lut8 = np.clip(lut, 0.0, 255.0).astype(np.uint8)
        rgb = lut8[code]
        if imp.color_noise_std <= 0.0:
            return rgb
        noise = self._int_noise(rgb.shape, imp.color_noise_std)
        out = rgb.astype(np.int16)
        out += noise
        np.clip(out, 0, 255, out=out)
        return out.astype(np.uint8)

    def _int_noise(self, shape, std: float) -> np.ndarray:
        """Rounded N(0, std) int16 noise of ``shape`` from a seeded pool (see _normal)."""
        n = int(np.prod(shape))
        if self._ipool is None or self._ipool.size < 2 * n or self._ipool_std != std:
            self._ipool = np.rint(self.rng.standard_normal(2 * n + 1, dtype=np.float32)
                                  * np.float32(std)).astype(np.int16)
            self._ipool_std = std
        off = int(self.rng.integers(0, self._ipool.size - n))
        return self._ipool[off:off + n].reshape(shape)

    def _degrade_depth(self, depth: np.ndarray) -> np.ndarray:
        imp = self.imperfections
        rng = self.rng
        with np.errstate(invalid='ignore'):
            if imp.edge_hole_px > 0 and imp.edge_hole_prob > 0.0:
                edge = self._depth_edges(depth, imp.edge_threshold)
                if imp.edge_hole_px > 1:
                    import cv2
                    size = 2 * imp.edge_hole_px - 1
                    edge = cv2.dilate(edge.astype(np.uint8),
                                      np.ones((size, size), np.uint8)).astype(bool)
                drop = edge & (rng.random(depth.shape, dtype=np.float32) < imp.edge_hole_prob)
                depth[drop] = np.nan
            if imp.dropout_prob > 0.0:
                depth[rng.random(depth.shape, dtype=np.float32) < imp.dropout_prob] = np.nan
            if imp.depth_noise_base > 0.0 or imp.depth_noise_coeff > 0.0:
                sigma = imp.depth_noise_base + imp.depth_noise_coeff * depth * depth
                depth += self._normal(depth.shape) * np.nan_to_num(sigma)
            depth[(depth < imp.min_range) | (depth > imp.max_range)] = np.nan
        return depth

    def _normal(self, shape) -> np.ndarray:
        """Standard normal noise of ``shape``, cut at a random offset from a seeded pool.

        Drawing 10^6 normals per frame costs more than the rendering; a window into a
        pool of 2 frames' worth is as random within a frame, and only a shift from the
        last frame's.
        """
        n = int(np.prod(shape))
        if self._pool is None or self._pool.size < 2 * n:
            self._pool = self.rng.standard_normal(2 * n + 1, dtype=np.float32)
        off = int(self.rng.integers(0, self._pool.size - n))
        return self._pool[off:off + n].reshape(shape)

    @staticmethod
    def _depth_edges(depth: np.ndarray, rel: float) -> np.ndarray:
        """Pixels next to a relative depth jump larger than ``rel`` (or a missing value)."""
        d = np.nan_to_num(depth, nan=0.0)
        edge = np.zeros(depth.shape, dtype=bool)
        dx = np.abs(d[:, 1:] - d[:, :-1]) > rel * np.maximum(d[:, 1:], d[:, :-1])
        dy = np.abs(d[1:, :] - d[:-1, :]) > rel * np.maximum(d[1:, :], d[:-1, :])
        edge[:, 1:] |= dx
        edge[:, :-1] |= dx
        edge[1:, :] |= dy
        edge[:-1, :] |= dy
        return edge


@dataclass(frozen=True)
class CameraInfoData:
    """The fields of sensor_msgs/CameraInfo for an undistorted pinhole camera."""

    width: int
    height: int
    k: tuple[float, ...]
    p: tuple[float, ...]
    d: tuple[float, ...] = field(default=(0.0, 0.0, 0.0, 0.0, 0.0))
    r: tuple[float, ...] = field(default=(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
    distortion_model: str = 'plumb_bob'

    @classmethod
    def from_intrinsics(cls, k: Intrinsics) -> 'CameraInfoData':
        return cls(k.width, k.height, (k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0),
                   (k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0))
