"""Weights-free obstacle segmentation from depth, and the shared 2D -> 3D lifting.

Backend ``depth``: every valid depth pixel is back-projected into the map; pixels on or
near the floor, out of range, too high or outside an optional region of interest are
dropped; the rest is cut at depth discontinuities and grouped into connected regions.
Each region large enough becomes a :class:`Detection` (2D box + mask + confidence), and
:func:`lift` turns it into a 3D box from the spread of its points. Regions bigger than
any obstacle (walls, a room corner) are rejected as structure.

Backend ``yolo_onnx`` (see :mod:`.yolo_onnx`) gives 2D boxes only; :func:`lift` then picks
the largest depth-continuous foreground region inside the box, so floor or wall pixels
behind the object never pull its depth.

Pure numpy + OpenCV; nothing here imports rclpy.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import cv2
import numpy as np

from fm_planner_core.geometry import Bounds

from .projection import (BoxEstimate, CameraModel, FrameError, box_from_sorted_points,
                         quantile_1d, sorted_quantile)


@dataclass(frozen=True)
class DepthConfig:
    """Thresholds of the depth pipeline (both backends use the geometry part).

    Attributes:
        min_range, max_range: depth kept [m].
        floor_height: points with map z below this are floor [m].
        max_height: points above this are ignored (ceiling, lamps) [m].
        roi: optional map-frame crop box (the flight arena); None = no crop.
        min_region_px: smallest region kept, counted at full resolution [px].
        edge_rel: relative depth jump between neighbours that separates regions.
        max_obstacle_size: regions wider (x or y extent) are structure, not obstacles [m].
        max_obstacle_height: regions taller than this are structure [m].
        downsample: process every n-th pixel in each direction (1, 2 or 4).
        median_ksize: median filter on depth before anything else (0, 3 or 5): takes the
            range-squared stereo noise down without blurring depth edges.
        min_valid_fraction: a frame with fewer valid depth pixels is rejected.
        reject_side_regions: drop regions that touch the left or right image border,
            unless an ``roi`` is set. Walls seen beside a near obstacle are cut by the
            border into patches that look like box faces. With an ``roi`` (the flight
            arena) the walls are cropped away, so a region cut by the border is an
            obstacle partly in view: it is reported (``BoxEstimate.side_cut``, a
            partial box) because an obstacle passed close beside the vehicle may never
            be seen whole, if its near side is within ``side_cut_max_range``.
        side_cut_max_range: [m] farther regions cut by a side border are dropped even
            with an ``roi``: far walls leave noisy fragments inside the crop box, and a
            far obstacle is seen whole before it matters.
        noise_base, noise_coeff: expected depth noise sigma = base + coeff * z**2 [m]
            (D435i-like by default); depth edges must also exceed 3 sigma of the
            filtered depth, so range noise does not shatter far walls into fragments.
    """

    min_range: float = 0.3
    max_range: float = 8.0
    floor_height: float = 0.10
    max_height: float = 3.0
    roi: Bounds | None = None
    min_region_px: int = 300
    edge_rel: float = 0.04
    max_obstacle_size: float = 3.0
    max_obstacle_height: float = 2.5
    downsample: int = 2
    median_ksize: int = 5
    min_valid_fraction: float = 0.01
    reject_side_regions: bool = True
    side_cut_max_range: float = 3.0
    noise_base: float = 0.002
    noise_coeff: float = 0.005

    def __post_init__(self):
        if not (0.0 <= self.min_range < self.max_range) or not math.isfinite(self.max_range):
            raise ValueError(f'need 0 <= min_range < max_range, got {self.min_range}, '
                             f'{self.max_range}')
        if self.downsample not in (1, 2, 4):
            raise ValueError(f'downsample must be 1, 2 or 4, got {self.downsample}')
        if self.median_ksize not in (0, 1, 3, 5):
            raise ValueError(f'median_ksize must be 0, 3 or 5, got {self.median_ksize}')
        if self.min_region_px < 1 or not (self.edge_rel > 0.0):
            raise ValueError('min_region_px must be >= 1 and edge_rel > 0')
        if not (self.max_obstacle_size > 0.0 and self.max_obstacle_height > 0.0):
            raise ValueError('max obstacle size and height must be positive')


class EmptyDepthError(FrameError):
    """The depth image holds (almost) no valid pixels; no detection can be trusted."""


@dataclass
class Detection:
    """A 2D detection in the full-resolution image.

    Attributes:
        bbox: (x0, y0, x1, y1) [px], x1/y1 exclusive.
        confidence: in [0, 1].
        label: class name ('obstacle' for the depth backend).
        mask: optional boolean mask at the geometry's working resolution (read-only
            from the depth backend: :func:`lift` reuses what ``detect`` worked out
            from it).
    """

    bbox: tuple[int, int, int, int]
    confidence: float
    label: str = 'obstacle'
    class_id: int = -1
    mask: np.ndarray | None = field(default=None, repr=False)
    # The depth backend's _Region behind ``mask``, for lift().
    _region: _Region | None = field(default=None, init=False, repr=False, compare=False)

    def __getstate__(self):
        # The region belongs to a frame of this process (a weak reference): a pickled
        # or copied detection goes without it and lift() works from the mask.
        state = self.__dict__.copy()
        state['_region'] = None
        return state


def _f32_at_least(v: float) -> np.float32:
    """Smallest float32 >= v: for a float32 x, x >= v exactly when x >= it."""
    f = np.float32(v)
    return np.nextafter(f, np.float32(np.inf)) if float(f) < v else f


def _f32_at_most(v: float) -> np.float32:
    """Largest float32 <= v: for a float32 x, x <= v exactly when x <= it."""
    f = np.float32(v)
    return np.nextafter(f, np.float32(-np.inf)) if float(f) > v else f


class FrameGeometry:
    """One depth frame in the map: filtered depth, map points and the foreground mask.

    All arrays are at the working resolution (``downsample``). The map points are kept
    planar, ``xyz`` (3, h, w) [m], so that each coordinate is one contiguous pass and a
    region's points are gathered coordinate by coordinate; ``points`` is the same data
    as an (h, w, 3) view.
    """

    def __init__(self, depth_m: np.ndarray, camera: CameraModel, origin: np.ndarray,
                 r_map_optical: np.ndarray, config: DepthConfig):
        if depth_m.shape != (camera.height, camera.width):
            raise FrameError(f'depth is {depth_m.shape[1]}x{depth_m.shape[0]}, camera info '
                             f'says {camera.width}x{camera.height}')
        self.config = cfg = config
        self.full_camera = camera
        self.factor = f = cfg.downsample
        # Subsample first, into one float32 copy: every later pass runs on the working
        # image only. No data (NaN, +-inf) becomes 0 for the median filter.
        d = np.array(depth_m[::f, ::f] if f > 1 else depth_m, dtype=np.float32, order='C')
        np.copyto(d, np.float32(0.0), where=~np.isfinite(d))
        if cfg.median_ksize >= 3:
            d = cv2.medianBlur(d, cfg.median_ksize)
        self.camera = cam = camera.downsampled(f)
        # Depth beyond max_range is kept for connectivity: a region that runs on past
        # the range limit (a far wall, the floor) is cut by it into fragments that look
        # like small obstacles; such regions are recognised and dropped.
        valid = d >= cfg.min_range
        self.valid_fraction = float(np.count_nonzero(d > 0.0)) / d.size
        if self.valid_fraction < cfg.min_valid_fraction:
            raise EmptyDepthError(f'only {100 * self.valid_fraction:.2f} % of the depth '
                                  f'pixels are valid')
        self.depth = np.where(valid, d, np.float32(np.nan))
        self._filtered, self._valid = d, valid
        self.in_range = valid & (d <= cfg.max_range)
        self.origin = np.asarray(origin, dtype=np.float64)
        self.rotation = np.asarray(r_map_optical, dtype=np.float64)
        h, w = d.shape
        x = ((np.arange(w, dtype=np.float32) - cam.cx) / cam.fx)[None, :] * d
        y = ((np.arange(h, dtype=np.float32) - cam.cy) / cam.fy)[:, None] * d
        r = self.rotation.astype(np.float32)
        o = self.origin.astype(np.float32)
        # r @ (x, y, d) + o with the float32 operations in the order
        # ((r0 x + r1 y) + r2 d) + o: the same rounding whatever the layout.
        self.xyz = xyz = np.empty((3, h, w), dtype=np.float32)
        tmp = np.empty_like(d)
        for i in range(3):
            c = xyz[i]
            np.multiply(x, r[i, 0], out=c)
            c += np.multiply(y, r[i, 1], out=tmp)
            c += np.multiply(d, r[i, 2], out=tmp)
            c += o[i]
        z = xyz[2]
        # Like the range limit, max_height only marks points as unusable: a wall cut by
        # it must not leave a thin strip below the cut that looks like an obstacle.
        fg = valid & (z > cfg.floor_height)
        self.in_range &= z < cfg.max_height
        if cfg.roi is not None:
            lo, hi = cfg.roi.lo, cfg.roi.hi
            for i in range(3):
                # float32 bounds that select the same points as the float64 ones:
                # the comparisons then run without casting every point to float64.
                fg &= ((xyz[i] >= _f32_at_least(lo[i]))
                       & (xyz[i] <= _f32_at_most(hi[i])))
        self.foreground = fg
        self._edges = None

    @property
    def points(self) -> np.ndarray:
        """Map points (h, w, 3) [m]: a view of ``xyz``."""
        return np.moveaxis(self.xyz, 0, -1)

    @property
    def edges(self) -> np.ndarray:
        """Pixels next to a relative depth jump > ``edge_rel`` (or next to no data)."""
        if self._edges is None:
            cfg = self.config
            d = np.where(self._valid, self._filtered, np.float32(0.0))
            # A median of k*k samples has about 1.25 / k of the raw sigma.
            red = 1.25 / cfg.median_ksize if cfg.median_ksize >= 3 else 1.0
            # The threshold at the larger depth of two neighbours. Each float32 step of
            # it rounds monotonically for z >= 0, so thr(max(a, b)) == max(thr(a),
            # thr(b)) exactly: one pass of it over the image serves both directions.
            t = np.float32(cfg.edge_rel) * d + np.float32(3.0 * red) * (
                np.float32(cfg.noise_base) + np.float32(cfg.noise_coeff) * d * d)
            e = np.zeros(d.shape, dtype=bool)
            dx = np.abs(d[:, 1:] - d[:, :-1]) > np.maximum(t[:, 1:], t[:, :-1])
            dy = np.abs(d[1:, :] - d[:-1, :]) > np.maximum(t[1:, :], t[:-1, :])
            e[:, 1:] |= dx
            e[:, :-1] |= dx
            e[1:, :] |= dy
            e[:-1, :] |= dy
            self._edges = e
        return self._edges

    def regions(self, window: tuple[int, int, int, int] | None = None):
        """Connected depth-continuous foreground regions.

        Returns (labels, stats) as cv2.connectedComponentsWithStats gives them, for the
        whole working image or the (r0, r1, c0, c1) window in working pixels.
        """
        fg, e = self.foreground, self.edges
        if window is not None:
            r0, r1, c0, c1 = window
            fg, e = fg[r0:r1, c0:c1], e[r0:r1, c0:c1]
        m = fg > e  # foreground and not an edge
        n, labels, stats, _ = cv2.connectedComponentsWithStats(
            m.view(np.uint8), connectivity=4, ltype=cv2.CV_32S)
        return n, labels, stats

    def to_full_bbox(self, x0, y0, w, h) -> tuple[int, int, int, int]:
        f = self.factor
        fw, fh = self.full_camera.width, self.full_camera.height
        return (int(x0 * f), int(y0 * f), int(min(fw, (x0 + w) * f)), int(min(fh, (y0 + h) * f)))


class _Region:
    """The pixels ``m`` of a window of the working image (top left at r0, c0) and their
    map points, ``pts`` (3, N) [m], with what is derived from them computed once: the
    detector's tests and :func:`lift` need the same sorted coordinates and range."""

    def __init__(self, geom: FrameGeometry, m: np.ndarray, r0: int, c0: int):
        self.geom = weakref.ref(geom)  # a detection must not keep its frame alive
        self.m, self.r0, self.c0 = m, r0, c0
        self.mask = None  # the full-image mask handed out with it, if any
        win = (slice(r0, r0 + m.shape[0]), slice(c0, c0 + m.shape[1]))
        # Plane by plane: a 2D mask over the last two axes of a 3D view is 10x slower.
        self.pts = np.stack([geom.xyz[k][win][m] for k in range(3)])
        self.depth = geom.depth[win][m]
        self._origin = geom.origin
        self._sorted = None
        self._range = None

    @property
    def sorted(self) -> np.ndarray:
        """``pts`` with each coordinate sorted: one sort for every quantile."""
        if self._sorted is None:
            self._sorted = np.sort(self.pts, axis=1)
        return self._sorted

    @property
    def range(self) -> float:
        """5 % quantile of the horizontal distance camera -> points [m]."""
        if self._range is None:
            # As np.linalg.norm of the (N, 2) offsets: float64, sqrt(dx * dx + dy * dy).
            dx = self.pts[0] - self._origin[0]
            dy = self.pts[1] - self._origin[1]
            self._range = quantile_1d(np.sqrt(dx * dx + dy * dy), 0.05)
        return self._range


def _is_structure(sorted_pts: np.ndarray, cfg: DepthConfig) -> bool:
    """Whether points, (3, N) with each coordinate sorted, span more than an obstacle."""
    lo = sorted_quantile(sorted_pts, 0.02)
    hi = sorted_quantile(sorted_pts, 0.98)
    return bool(hi[0] - lo[0] > cfg.max_obstacle_size or hi[1] - lo[1] > cfg.max_obstacle_size
                or hi[2] - lo[2] > cfg.max_obstacle_height)


def _is_background(geom: FrameGeometry, m: np.ndarray, r0: int, r1: int, c0: int,
                   c1: int, pad: int = 3) -> bool:
    """Whether a region is seen only *behind* its neighbours (a wall patch between
    obstacles), never in front of anything.

    ``m`` is the region's mask in the window r0:r1, c0:c1 of the working image: its
    box, widened by ``pad`` working pixels where the image allows.

    Looks at the pixels just outside the region (``pad`` working pixels, wider than
    the hole bands a stereo camera leaves along depth edges), ignoring floor, no-data
    and image-border pixels: an obstacle has farther surfaces (or nothing) around
    some of its silhouette; a piece of wall framed by nearer obstacles has only
    nearer ones. No data in the outermost ring (open space, beyond range) counts as
    farther.
    """
    m8 = m.view(np.uint8)
    kernel = np.ones((3, 3), np.uint8)
    ring = cv2.dilate(m8, kernel, iterations=pad) > m8  # dilated and not the region
    d = geom.depth[r0:r1, c0:c1]
    z = geom.xyz[2, r0:r1, c0:c1]
    # Region pixels are foreground, so they all have depth.
    dz = np.where(m, d, np.float32(0.0))
    near_max = cv2.dilate(dz, kernel, iterations=pad)  # region depth next to each ring px
    dz_min = np.where(m, d, np.float32(np.inf))
    near_min = cv2.erode(dz_min, kernel, iterations=pad)
    has_d = np.isfinite(d)
    use = ring & has_d & (z > geom.config.floor_height) & (near_max > 0.0)
    # No data far from the silhouette (beyond the hole bands) is open space or out of
    # range: background, i.e. farther.
    inner = cv2.dilate(m8, kernel, iterations=pad - 1).view(bool)
    void = ring > (inner | has_d)
    n = int(np.count_nonzero(use)) + int(np.count_nonzero(void))
    if n < 20:
        return False
    rel = geom.config.edge_rel
    far = np.count_nonzero(use & (d > near_max * (1.0 + rel))) + np.count_nonzero(void)
    near = np.count_nonzero(use & (d < near_min * (1.0 - rel)))
    return bool(far < 0.05 * n and near >= 0.3 * n)


#: Working pixels around a region that :func:`_is_background` looks at.
_RING = 3


class DepthDetector:
    """Backend ``depth``: obstacles as connected above-floor regions of the depth image."""

    name = 'depth'
    #: Whether :meth:`detect` reads the colour image (the node subscribes to it only then).
    uses_color = False

    def __init__(self, config: DepthConfig | None = None):
        self.config = config or DepthConfig()

    def _near(self, region: _Region) -> bool:
        """Whether the region's nearest points are within ``side_cut_max_range``."""
        return bool(region.pts.shape[1]) and region.range <= self.config.side_cut_max_range

    def detect(self, geom: FrameGeometry, color: np.ndarray | None = None) -> list[Detection]:
        """2D detections (with masks at working resolution) for one frame."""
        cfg = self.config
        n, labels, stats = geom.regions()
        min_px = max(1, cfg.min_region_px // (geom.factor ** 2))
        hh, ww = geom.depth.shape
        out = []
        # Noise leaves many tiny regions: skip them before the Python loop.
        for i in (np.flatnonzero(stats[1:, cv2.CC_STAT_AREA] >= min_px) + 1).tolist():
            x0, y0, w, h, area = stats[i].tolist()
            side = x0 == 0 or x0 + w >= ww
            if cfg.reject_side_regions and side and cfg.roi is None:
                continue
            # No pixel of the region lies outside its box: every test below runs on
            # the box (widened by _is_background's ring), not on the whole image.
            r0, r1 = max(0, y0 - _RING), min(hh, y0 + h + _RING)
            c0, c1 = max(0, x0 - _RING), min(ww, x0 + w + _RING)
            region = labels[r0:r1, c0:c1] == i
            inr = region & geom.in_range[r0:r1, c0:c1]
            n_in = int(np.count_nonzero(inr))
            if n_in < min_px or n_in < 0.8 * area:
                continue  # beyond range, or runs on past the range or height limit
            reg = _Region(geom, inr, r0, c0)
            if cfg.reject_side_regions and side and not self._near(reg):
                continue  # far and cut: wait until it is seen whole (noisy fragments)
            if _is_structure(reg.sorted, cfg):
                continue
            if _is_background(geom, region, r0, r1, c0, c1, _RING):
                continue
            mask = np.zeros((hh, ww), dtype=bool)
            mask[r0:r1, c0:c1] = inr
            # Read-only: lift() trusts reg to describe it.
            mask.flags.writeable = False
            reg.mask = mask
            # Confidence: how much of the region's box has depth, and how big it is.
            fill = area / float(w * h)
            conf = min(1.0, area / (4.0 * min_px)) * min(1.0, 0.5 + fill)
            det = Detection(geom.to_full_bbox(x0, y0, w, h), float(conf), 'obstacle', -1,
                            mask)
            det._region = reg
            out.append(det)
        return out


def lift(det: Detection, geom: FrameGeometry, quantile: float = 0.01,
         snap_to_floor: float = 0.15, min_points: int = 20) -> BoxEstimate | None:
    """3D box of one detection, or None when too few valid points support it.

    Uses the detection's mask when it has one; otherwise (YOLO boxes) the largest
    depth-continuous foreground region inside its box. Points come from the filtered
    depth, so the box comes from a robust (median-filtered, in-range, above-floor) depth.
    """
    f = geom.factor
    hh, ww = geom.depth.shape
    x0, y0, x1, y1 = det.bbox
    reg = det._region
    if reg is not None and reg.mask is det.mask and reg.geom() is geom:
        pass  # the depth backend's region, with its points (and maybe more) worked out
    elif det.mask is not None:
        mask = np.asarray(det.mask, dtype=bool)
        if mask.shape != (hh, ww):
            raise ValueError(f'mask is {mask.shape}, the working image {(hh, ww)}')
        # Work on the mask's bounding box only.
        c0, r0, w, h = cv2.boundingRect(np.ascontiguousarray(mask).view(np.uint8))
        reg = _Region(geom, mask[r0:r0 + h, c0:c0 + w], r0, c0)
    else:
        r0, r1 = max(0, y0 // f), min(hh, -(-y1 // f))
        c0, c1 = max(0, x0 // f), min(ww, -(-x1 // f))
        if r1 <= r0 or c1 <= c0:
            return None
        n, labels, stats = geom.regions((r0, r1, c0, c1))
        if n <= 1:
            return None
        best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        region = labels == best
        m = region & geom.in_range[r0:r1, c0:c1]
        if np.count_nonzero(m) < 0.8 * int(stats[best, cv2.CC_STAT_AREA]):
            return None
        reg = _Region(geom, m, r0, c0)
    n = reg.pts.shape[1]
    if n < min_points:
        return None
    if _is_structure(reg.sorted, geom.config):
        return None
    # Edge filtering removed one working pixel along the silhouette: add its width back.
    pad = float(np.median(reg.depth)) / geom.camera.fx
    box = box_from_sorted_points(reg.sorted.astype(np.float64), geom.origin, floor_z=0.0,
                                 snap_to_floor=snap_to_floor, quantile=quantile,
                                 label=det.label, confidence=det.confidence,
                                 lateral_pad=pad)
    rows = np.flatnonzero(reg.m.any(axis=1)) + reg.r0
    cols = np.flatnonzero(reg.m.any(axis=0)) + reg.c0
    side_cut = bool(cols[0] == 0 or cols[-1] == ww - 1)
    truncated = bool(side_cut or rows[0] == 0 or rows[-1] == hh - 1)
    return BoxEstimate(box, int(n), reg.range, truncated, side_cut)


def detect_boxes(detector, geom: FrameGeometry, color: np.ndarray | None = None,
                 **lift_kw) -> list[BoxEstimate]:
    """Run a backend on one frame and lift every detection to a 3D box.

    With an ``roi``, a box whose centre lies outside it is dropped: it is made of the
    crop box's edge (depth noise of a wall just beyond it), not of an obstacle inside.
    """
    roi = geom.config.roi
    out = []
    for det in detector.detect(geom, color):
        est = lift(det, geom, **lift_kw)
        if est is None:
            continue
        if roi is not None and not (roi.xmin <= est.box.center[0] <= roi.xmax
                                    and roi.ymin <= est.box.center[1] <= roi.ymax):
            continue
        out.append(est)
    return out
