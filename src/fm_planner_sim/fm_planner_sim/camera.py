"""Synthetic forward-looking RGB-D camera (RealSense D435i-like), numpy, no rclpy.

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

OpenCV, where installed, only speeds up table lookups (the same values as numpy's); the
edge holes' dilation needs it.
"""

from __future__ import annotations

import functools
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
        color: HxWx3 uint8 RGB (None: rendered without colour, ``render(color=False)``).
        depth: HxW float32 z-depth [m], NaN where there is no data.
        surface: HxW int16: box index (>= 0) or NO_HIT/FLOOR/WALL/CEILING.
        visible: box id -> number of pixels where that box is seen.
        camera_position: optical centre in map [m].
        camera_rotation: rotation optical -> map.
    """

    color: np.ndarray | None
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
        seed: seed of the noise generator (same seed, same noise sequence; a render given
            a ``stamp_ns`` draws from a generator seeded with the seed and that stamp).

    One render at a time per camera: it reuses scratch arrays (and its noise generator)
    from frame to frame. The arrays of a returned Frame are its own.
    """

    def __init__(self, obstacles: Sequence[Box] = (), room: Bounds | None = None,
                 intrinsics: Intrinsics | None = None, mount: Mount | None = None,
                 imperfections: Imperfections | None = None, seed: int = 0):
        self.intrinsics = intrinsics or Intrinsics()
        self.mount = mount or Mount()
        self.imperfections = imperfections or Imperfections()
        self.room = room
        self.seed = int(seed)
        self.rng = np.random.default_rng(seed)
        # The noise pools (pre-drawn normals, see _normal) from a generator of their own:
        # the same pools whichever frame came first.
        self._pool_rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(1)[0])
        self._pool = None
        self._ipool, self._ipool_std = None, None
        self._ipool_pos = self._ipool_neg = None
        self._lut_surface, self._lut_surface_n = None, -1
        self._scratch: dict[str, np.ndarray] = {}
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

    def render(self, position: Sequence[float], orientation: Sequence[float],
               color: bool = True, stamp_ns: int | None = None) -> Frame:
        """Render one frame from the vehicle pose (base_link in map, quaternion w,x,y,z).

        ``color`` False: no colour image (``Frame.color`` None), for a reader of depth
        alone. The random draws of the colour's exposure and noise are made all the same,
        so depth, surfaces and every later frame are those of a render with colour.
        ``stamp_ns`` (the frame's time [ns], >= 0): its noise is a function of the seed
        and the stamp alone, not of how many frames were rendered before (a lockstep
        simulator's frames then look the same however many went by while the detector
        was still starting)."""
        if stamp_ns is not None:
            self.rng = np.random.default_rng([self.seed, int(stamp_ns)])
        origin, r_wo = self.camera_pose(position, orientation)
        o = origin.astype(np.float32)
        r = r_wo.astype(np.float32)
        shape = (self._v.size, self._u.size)
        buf = self._buf
        # World ray directions per axis (structure of arrays; z_opt = 1 so t = z-depth).
        d, inv = [], []
        for i in range(3):
            a = np.add(r[i, 0] * self._u[None, :], r[i, 1] * self._v[:, None],
                       out=buf(f'd{i}', shape))
            a += r[i, 2]
            zero = np.equal(a, 0.0, out=buf('mask', shape, bool))
            if zero.any():
                np.copyto(a, np.float32(1e-12), where=zero)
            d.append(a)
            inv.append(np.divide(np.float32(1.0), a, out=buf(f'inv{i}', shape)))
        # Colour-table code per pixel (see _shade; 0 = backdrop), 8 bit while the table fits:
        # cv2.LUT then maps codes to colours and surfaces, far faster than fancy indexing.
        code_type = np.uint8 if 8 + 6 * len(self.obstacles) <= 256 else np.uint16
        mask = buf('mask', shape, bool)  # a short-lived mask, reused
        if self.room is not None:
            depth, code, floor, finite = self._room(d, inv, o, code_type)
        else:
            depth = np.multiply(-o[2], inv[2])  # +inf where there is no floor
            floor = np.less(d[2], 0.0, out=buf('floor', shape, bool))
            floor &= np.greater(depth, 0.0, out=mask)
            np.copyto(depth, np.float32(np.inf), where=np.logical_not(floor, out=mask))
            code = buf('code', shape, code_type)
            np.copyto(code, floor)
            code *= 6
            finite = False
        self._floor_tiles(code, depth, floor, d, o)
        seen = self._boxes(depth, code, d, inv, o, origin, r_wo)

        surface = _lookup(code, self._surface_table())
        rgb = self._shade(code) if color else self._shade_draws(code.shape)
        if not finite:
            np.copyto(depth, np.float32(np.nan), where=np.isinf(depth, out=mask))
        depth = self._degrade_depth(depth)
        visible = {}
        for index, sl in seen:  # a box's pixels all lie in its window
            n = int(np.count_nonzero(surface[sl] == index))
            if n > 0:
                box = self.obstacles[index]
                visible[box.id or str(index)] = n
        return Frame(rgb, depth, surface, visible, origin, r_wo)

    def _buf(self, name: str, shape: tuple, dtype=np.float32) -> np.ndarray:
        """Scratch array ``name``, kept from frame to frame: fresh ones per step cost more
        than the arithmetic (the allocator hands big blocks back, to be faulted in again)."""
        b = self._scratch.get(name)
        if b is None or b.shape != shape or b.dtype != dtype:
            b = self._scratch[name] = np.empty(shape, dtype)
        return b

    def _room(self, d, inv, o, code_type):
        """Walls, floor and ceiling: depth [m] (+inf: no hit), colour codes, floor mask and
        whether every ray hits (no +inf in depth)."""
        shape, buf = d[0].shape, self._buf
        lo, hi = self.room.lo, self.room.hi
        c_lo = [np.float32(lo[i]) - o[i] for i in range(3)]
        c_hi = [np.float32(hi[i]) - o[i] for i in range(3)]
        # 1 mm inside every face: no t underflows to 0, so every ray hits at t > 0.
        inside = all(cl < -1e-3 and ch > 1e-3 for cl, ch in zip(c_lo, c_hi))
        if inside:
            # From inside, the face a ray runs towards has t > 0 and the opposite one t < 0
            # (+-inf where 1/d overflows), so the maximum is the value where() would pick.
            t_ax = []
            for i in range(3):
                a = np.multiply(c_hi[i], inv[i], out=buf(f't{i}', shape))
                t_ax.append(np.maximum(a, np.multiply(c_lo[i], inv[i], out=buf('t3', shape)),
                                       out=a))
        else:
            t_ax = [np.where(d[i] > 0.0, c_hi[i] * inv[i], c_lo[i] * inv[i])
                    for i in range(3)]
        x_nearer = np.less(t_ax[0], t_ax[1], out=buf('x_nearer', shape, bool))
        txy = np.minimum(t_ax[0], t_ax[1], out=t_ax[0])
        is_z = np.less(t_ax[2], txy, out=buf('is_z', shape, bool))
        neg = np.less(d[2], 0.0, out=buf('neg', shape, bool))
        floor = np.logical_and(is_z, neg, out=buf('floor', shape, bool))
        idx = buf('idx', shape, np.uint8)
        if inside:
            # All t finite and > 0 (|d| >= 1 on some axis): minimum is where(is_z, ...).
            depth = np.minimum(t_ax[2], txy)
            idx.fill(1)
        else:
            depth = np.where(is_z, t_ax[2], txy)
            ok = depth > 0.0
            np.copyto(depth, np.float32(np.inf), where=~ok)
            floor &= ok
            np.copyto(idx, ok)
        # _ROOM_CODES' index, bit by bit (Horner, adds: uint8 shifts are slow): 32 the ray
        # hits; 16 it ends on the floor or ceiling; 8 it runs -z; 4 the x wall is nearer
        # than the y one; 2, 1 it runs -x, -y.
        mask = buf('mask', shape, bool)
        for bit in (is_z, neg, x_nearer, 0, 1):
            if not isinstance(bit, np.ndarray):
                bit = np.less(d[bit], 0.0, out=mask)
            idx += idx
            idx += bit.view(np.uint8)
        code = _lookup(idx, _ROOM_CODES.astype(code_type), buf('code', shape, code_type))
        return depth, code, floor, inside

    def _floor_tiles(self, code, depth, floor, d, o) -> None:
        """Add the floor's 0.5 m checkerboard to ``code`` (6 -> 6 or 7 on floor pixels):
        texture for colour-based detectors to cope with."""
        rows = np.flatnonzero(floor.any(axis=1))
        if rows.size == 0:
            return
        cols = np.flatnonzero(floor.any(axis=0))
        # Only the floor's bounding window: elementwise, so the values are those of the
        # floor pixels alone.
        sl = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
        win = (slice(0, rows[-1] + 1 - rows[0]), slice(0, cols[-1] + 1 - cols[0]))
        x, y = self._buf('t0', depth.shape)[win], self._buf('t1', depth.shape)[win]
        chk = self._buf('chk', depth.shape, code.dtype)[win]
        tf = depth[sl]
        with np.errstate(invalid='ignore', over='ignore'):  # non-floor pixels: any value
            np.multiply(d[0][sl], tf, out=x)
            x += o[0]
            x *= 2.0
            np.floor(x, out=x)
            np.multiply(d[1][sl], tf, out=y)
            y += o[1]
            y *= 2.0
            np.floor(y, out=y)
            x += y
            # x % 2.0 of the integer x as x - 2 floor(x / 2), exact and 30x faster.
            np.multiply(x, 0.5, out=y)
            np.floor(y, out=y)
            y *= 2.0
            x -= y
            np.copyto(chk, x, casting='unsafe')
        np.multiply(chk, floor[sl], out=chk)
        code[sl] += chk

    def _boxes(self, depth, code, d, inv, o, origin, r_wo) -> list:
        """Ray-cast the boxes (slab method) into ``depth`` and ``code``, each in its pixel
        window; returns (index, window) of the boxes that hit any pixel."""
        shape, buf = depth.shape, self._buf
        seen = []
        for index, box in enumerate(self.obstacles):
            win = self._box_window(box, origin, r_wo)
            if win is None:
                continue
            sl = (slice(win[0], win[1]), slice(win[2], win[3]))
            ws = (slice(0, win[1] - win[0]), slice(0, win[3] - win[2]))
            tn, tf, a, b, near = (buf(f't{j}', shape)[ws] for j in range(5))
            face, face_i = buf('face', shape, code.dtype)[ws], buf('chk', shape, code.dtype)[ws]
            upd, hit = buf('mask', shape, bool)[ws], buf('hit', shape, bool)[ws]
            lo, hi = box.lo, box.hi
            for i in range(3):
                ii = inv[i][sl]
                np.multiply(np.float32(lo[i]) - o[i], ii, out=a)
                np.multiply(np.float32(hi[i]) - o[i], ii, out=b)
                # Face index 2*axis + (normal points +axis, i.e. the ray runs -axis).
                if i == 0:
                    np.minimum(a, b, out=tn)
                    np.maximum(a, b, out=tf)
                    np.copyto(face, np.less(d[0][sl], 0.0, out=upd))
                else:
                    np.minimum(a, b, out=near)
                    far = np.maximum(a, b, out=b)
                    np.copyto(face_i, np.less(d[i][sl], 0.0, out=hit))
                    face_i += 2 * i
                    np.greater(near, tn, out=upd)
                    np.copyto(tn, near, where=upd)
                    np.copyto(face, face_i, where=upd)
                    np.minimum(tf, far, out=tf)
            dsl = depth[sl]
            np.less_equal(tn, tf, out=hit)
            hit &= np.greater(tn, 0.0, out=upd)
            hit &= np.less(tn, dsl, out=upd)
            if not hit.any():
                continue
            np.copyto(dsl, tn, where=hit)
            face += 8 + 6 * index
            np.copyto(code[sl], face, where=hit)
            seen.append((index, sl))
        return seen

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

    def _surface_table(self) -> np.ndarray:
        """Surface code per colour code (int16, at least 256 entries for cv2.LUT)."""
        n = len(self.obstacles)
        if self._lut_surface is None or self._lut_surface_n != n:
            lut = np.full(max(256, 8 + 6 * n), NO_HIT, dtype=np.int16)
            lut[1:5] = WALL
            lut[5] = CEILING
            lut[6:8] = FLOOR
            lut[8:8 + 6 * n] = np.repeat(np.arange(n, dtype=np.int16), 6)
            self._lut_surface, self._lut_surface_n = lut, n
        return self._lut_surface

    def _shade(self, code: np.ndarray) -> np.ndarray:
        """RGB uint8 image from the per-pixel colour codes, with exposure and noise.

        Exposure scales the (tiny) colour table, not the image; colour noise comes from a
        pool of pre-drawn values, added with saturation as its + and - parts.
        """
        imp = self.imperfections
        lut = self._color_table()
        if imp.exposure_std > 0.0:
            lut = lut * np.float32(max(0.2, 1.0 + imp.exposure_std * self.rng.standard_normal()))
        lut8 = np.clip(lut, 0.0, 255.0).astype(np.uint8)
        # RGBx packed in one int32 per code: a single lookup per pixel, not three.
        packed = np.zeros((max(256, len(lut8)), 4), dtype=np.uint8)
        packed[:len(lut8), :3] = lut8
        rgbx = _lookup(code, packed.view(np.int32).ravel(),
                       self._buf('rgbx', code.shape, np.int32))
        rgbx = rgbx.view(np.uint8).reshape(code.shape + (4,))
        cv2 = _cv2()
        rgb = (cv2.cvtColor(rgbx, cv2.COLOR_RGBA2RGB) if cv2 is not None
               else np.ascontiguousarray(rgbx[..., :3]))
        if imp.color_noise_std <= 0.0:
            return rgb
        noise, pos, neg = self._int_noise(rgb.shape, imp.color_noise_std)
        if cv2 is not None and pos is not None:
            # clip(rgb + n, 0, 255) == rgb + max(n, 0) - max(-n, 0) with uint8 saturation
            # (one of the two is 0), without the int16 round trip.
            cv2.add(rgb, pos, dst=rgb)
            cv2.subtract(rgb, neg, dst=rgb)
            return rgb
        out = rgb.astype(np.int16)
        out += noise
        np.clip(out, 0, 255, out=out)
        return out.astype(np.uint8)

    def _shade_draws(self, shape: tuple) -> None:
        """The random draws :meth:`_shade` makes for an image of ``shape`` (H, W),
        without the image: the generator's stream stays that of a colour render."""
        imp = self.imperfections
        if imp.exposure_std > 0.0:
            self.rng.standard_normal()
        if imp.color_noise_std > 0.0:
            self._int_noise(shape + (3,), imp.color_noise_std)

    def _int_noise(self, shape, std: float):
        """Rounded N(0, std) int16 noise of ``shape`` from a seeded pool (see _normal), and
        its positive and negative parts as uint8 (None if rgb + noise can overflow int16)."""
        n = int(np.prod(shape))
        if self._ipool is None or self._ipool.size < 2 * n or self._ipool_std != std:
            self._ipool = np.rint(self._pool_rng.standard_normal(2 * n + 1, dtype=np.float32)
                                  * np.float32(std)).astype(np.int16)
            self._ipool_std = std
            if self._ipool.max() <= np.iinfo(np.int16).max - 255:
                self._ipool_pos = np.clip(self._ipool, 0, 255).astype(np.uint8)
                self._ipool_neg = np.negative(np.clip(self._ipool, -255, 0)).astype(np.uint8)
            else:
                self._ipool_pos = self._ipool_neg = None
        off = int(self.rng.integers(0, self._ipool.size - n))
        win = [None if p is None else p[off:off + n].reshape(shape)
               for p in (self._ipool, self._ipool_pos, self._ipool_neg)]
        return tuple(win)

    def _degrade_depth(self, depth: np.ndarray) -> np.ndarray:
        imp = self.imperfections
        rng = self.rng
        shape, buf = depth.shape, self._buf
        mask = buf('mask', shape, bool)
        with np.errstate(invalid='ignore'):
            if imp.edge_hole_px > 0 and imp.edge_hole_prob > 0.0:
                edge = self._depth_edges(depth, imp.edge_threshold)
                if imp.edge_hole_px > 1:
                    import cv2
                    size = 2 * imp.edge_hole_px - 1
                    edge = cv2.dilate(edge.view(np.uint8), np.ones((size, size), np.uint8),
                                      dst=buf('edge2', shape, np.uint8)).view(bool)
                # rng.random(out=...) draws the same values as rng.random(shape)
                rnd = rng.random(dtype=np.float32, out=buf('t0', shape))
                drop = np.less(rnd, imp.edge_hole_prob, out=mask)
                drop &= edge
                np.copyto(depth, np.float32(np.nan), where=drop)
            if imp.dropout_prob > 0.0:
                rnd = rng.random(dtype=np.float32, out=buf('t0', shape))
                np.copyto(depth, np.float32(np.nan),
                          where=np.less(rnd, imp.dropout_prob, out=mask))
            if imp.depth_noise_base > 0.0 or imp.depth_noise_coeff > 0.0:
                sigma = np.multiply(imp.depth_noise_coeff, depth, out=buf('t0', shape))
                sigma *= depth
                sigma += imp.depth_noise_base
                # nan_to_num in place (its own isnan/isinf masks cost 4x more)
                _nan_to_zero(sigma)
                np.minimum(sigma, np.finfo(np.float32).max, out=sigma)
                depth += np.multiply(self._normal(shape), sigma, out=sigma)
            out = np.less(depth, imp.min_range, out=mask)
            out |= np.greater(depth, imp.max_range, out=buf('hit', shape, bool))
            np.copyto(depth, np.float32(np.nan), where=out)
        return depth

    def _normal(self, shape) -> np.ndarray:
        """Standard normal noise of ``shape``, cut at a random offset from a seeded pool.

        Drawing 10^6 normals per frame costs more than the rendering; a window into a
        pool of 2 frames' worth is as random within a frame, and only a shift from the
        last frame's.
        """
        n = int(np.prod(shape))
        if self._pool is None or self._pool.size < 2 * n:
            self._pool = self._pool_rng.standard_normal(2 * n + 1, dtype=np.float32)
        off = int(self.rng.integers(0, self._pool.size - n))
        return self._pool[off:off + n].reshape(shape)

    def _depth_edges(self, depth: np.ndarray, rel: float) -> np.ndarray:
        """Pixels next to a relative depth jump larger than ``rel`` (or a missing value).

        ``depth`` holds no inf (nan_to_num would clip it). Returns a scratch array.
        """
        shape, buf = depth.shape, self._buf
        d = buf('t1', shape)
        np.copyto(d, depth)
        _nan_to_zero(d)
        edge = buf('edge', shape, bool)
        edge.fill(False)
        # Neighbours at flat offsets 1 and w: contiguous, so numpy's fast loops run (the
        # 2-D column-shifted views were 6x slower); the offset-1 pairs that straddle two
        # rows are dropped.
        w = shape[1]
        flat, eflat = d.ravel(), edge.ravel()
        for off in (1, w):
            a, b, m = flat[off:], flat[:-off], flat.size - off
            jump = np.subtract(a, b, out=buf('t2', shape).ravel()[:m])
            np.abs(jump, out=jump)
            lim = np.maximum(a, b, out=buf('t3', shape).ravel()[:m])
            lim *= rel
            big = np.greater(jump, lim, out=buf('hit', shape, bool).ravel()[:m])
            if off == 1:
                big[w - 1::w] = False
            eflat[off:] |= big
            eflat[:-off] |= big
        return edge


@functools.cache
def _cv2():
    """OpenCV if installed (imported at the first render, not with this module), else None."""
    try:
        import cv2
    except ImportError:
        return None
    return cv2


def _nan_to_zero(a: np.ndarray) -> np.ndarray:
    """Replace NaN by 0 in the float32 array ``a``, in place; returns ``a``."""
    cv2 = _cv2()
    if cv2 is not None and a.flags.c_contiguous:
        cv2.patchNaNs(a, 0.0)
    else:
        np.copyto(a, np.float32(0.0), where=np.isnan(a))
    return a


def _lookup(index: np.ndarray, table: np.ndarray, out: np.ndarray | None = None
            ) -> np.ndarray:
    """``table[index]`` (into ``out`` if given): cv2.LUT for uint8 indices into a
    256-entry table, else np.take."""
    cv2 = _cv2()
    if cv2 is not None and index.dtype == np.uint8 and table.size == 256:
        return cv2.LUT(index, table, dst=out)
    return np.take(table, index, out=out)


def _room_codes() -> np.ndarray:
    """Colour code per room index (bits as in RGBDCamera._room), 256 entries."""
    lut = np.zeros(256, dtype=np.int64)
    for i in range(64):
        if not i & 32:
            continue  # no hit: backdrop
        if i & 16:
            lut[i] = 6 if i & 8 else 5  # floor (tiles added later) or ceiling
        elif i & 4:
            lut[i] = 1 + bool(i & 2)  # x wall: facing -x or +x
        else:
            lut[i] = 3 + bool(i & 1)  # y wall
    return lut


_ROOM_CODES = _room_codes()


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
