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
from dataclasses import dataclass, field

import cv2
import numpy as np

from fm_planner_core.geometry import Bounds

from .projection import BoxEstimate, CameraModel, FrameError, box_from_points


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
        mask: optional boolean mask at the geometry's working resolution.
    """

    bbox: tuple[int, int, int, int]
    confidence: float
    label: str = 'obstacle'
    class_id: int = -1
    mask: np.ndarray | None = field(default=None, repr=False)


class FrameGeometry:
    """One depth frame in the map: filtered depth, map points and the foreground mask."""

    def __init__(self, depth_m: np.ndarray, camera: CameraModel, origin: np.ndarray,
                 r_map_optical: np.ndarray, config: DepthConfig):
        if depth_m.shape != (camera.height, camera.width):
            raise FrameError(f'depth is {depth_m.shape[1]}x{depth_m.shape[0]}, camera info '
                             f'says {camera.width}x{camera.height}')
        self.config = cfg = config
        self.full_camera = camera
        self.factor = f = cfg.downsample
        d = np.nan_to_num(depth_m.astype(np.float32, copy=False), nan=0.0,
                          posinf=0.0, neginf=0.0)
        if f > 1:
            d = np.ascontiguousarray(d[::f, ::f])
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
        self.in_range = valid & (d <= cfg.max_range)
        self.origin = np.asarray(origin, dtype=np.float64)
        self.rotation = np.asarray(r_map_optical, dtype=np.float64)
        h, w = d.shape
        x = ((np.arange(w, dtype=np.float32) - cam.cx) / cam.fx)[None, :] * d
        y = ((np.arange(h, dtype=np.float32) - cam.cy) / cam.fy)[:, None] * d
        r = self.rotation.astype(np.float32)
        o = self.origin.astype(np.float32)
        self.points = np.stack([r[i, 0] * x + r[i, 1] * y + r[i, 2] * d + o[i]
                                for i in range(3)], axis=-1)
        z = self.points[..., 2]
        # Like the range limit, max_height only marks points as unusable: a wall cut by
        # it must not leave a thin strip below the cut that looks like an obstacle.
        fg = valid & (z > cfg.floor_height)
        self.in_range &= z < cfg.max_height
        if cfg.roi is not None:
            lo, hi = cfg.roi.lo, cfg.roi.hi
            for i in range(3):
                fg &= (self.points[..., i] >= lo[i]) & (self.points[..., i] <= hi[i])
        self.foreground = fg
        self._edges = None

    @property
    def edges(self) -> np.ndarray:
        """Pixels next to a relative depth jump > ``edge_rel`` (or next to no data)."""
        if self._edges is None:
            cfg = self.config
            d = np.nan_to_num(self.depth, nan=0.0)
            # A median of k*k samples has about 1.25 / k of the raw sigma.
            red = 1.25 / cfg.median_ksize if cfg.median_ksize >= 3 else 1.0
            zmax_x = np.maximum(d[:, 1:], d[:, :-1])
            zmax_y = np.maximum(d[1:, :], d[:-1, :])

            def thr(z):
                return np.float32(cfg.edge_rel) * z + np.float32(3.0 * red) * (
                    np.float32(cfg.noise_base) + np.float32(cfg.noise_coeff) * z * z)
            e = np.zeros(d.shape, dtype=bool)
            dx = np.abs(d[:, 1:] - d[:, :-1]) > thr(zmax_x)
            dy = np.abs(d[1:, :] - d[:-1, :]) > thr(zmax_y)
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
        m = self.foreground & ~self.edges
        if window is not None:
            r0, r1, c0, c1 = window
            m = m[r0:r1, c0:c1]
        n, labels, stats, _ = cv2.connectedComponentsWithStats(
            m.astype(np.uint8), connectivity=4, ltype=cv2.CV_32S)
        return n, labels, stats

    def to_full_bbox(self, x0, y0, w, h) -> tuple[int, int, int, int]:
        f = self.factor
        fw, fh = self.full_camera.width, self.full_camera.height
        return (int(x0 * f), int(y0 * f), int(min(fw, (x0 + w) * f)), int(min(fh, (y0 + h) * f)))


def _is_structure(points: np.ndarray, cfg: DepthConfig) -> bool:
    lo = np.quantile(points, 0.02, axis=0)
    hi = np.quantile(points, 0.98, axis=0)
    return bool(hi[0] - lo[0] > cfg.max_obstacle_size or hi[1] - lo[1] > cfg.max_obstacle_size
                or hi[2] - lo[2] > cfg.max_obstacle_height)


def _is_background(geom: FrameGeometry, mask: np.ndarray, r0: int, r1: int, c0: int,
                   c1: int, pad: int = 3) -> bool:
    """Whether a region is seen only *behind* its neighbours (a wall patch between
    obstacles), never in front of anything.

    Looks at the pixels just outside the region (``pad`` working pixels, wider than
    the hole bands a stereo camera leaves along depth edges), ignoring floor, no-data
    and image-border pixels: an obstacle has farther surfaces (or nothing) around
    some of its silhouette; a piece of wall framed by nearer obstacles has only
    nearer ones. No data in the outermost ring (open space, beyond range) counts as
    farther.
    """
    hh, ww = mask.shape
    R0, R1, C0, C1 = max(0, r0 - pad), min(hh, r1 + pad), max(0, c0 - pad), min(ww, c1 + pad)
    m = mask[R0:R1, C0:C1].astype(np.uint8)
    kernel = np.ones((3, 3), np.uint8)
    ring = cv2.dilate(m, kernel, iterations=pad).astype(bool) & ~m.astype(bool)
    d = geom.depth[R0:R1, C0:C1]
    z = geom.points[R0:R1, C0:C1, 2]
    dz = np.where(m.astype(bool), np.nan_to_num(d, nan=0.0), 0.0).astype(np.float32)
    near_max = cv2.dilate(dz, kernel, iterations=pad)  # region depth next to each ring px
    dz_min = np.where(m.astype(bool), np.nan_to_num(d, nan=np.inf), np.inf).astype(np.float32)
    near_min = cv2.erode(dz_min, kernel, iterations=pad)
    use = ring & np.isfinite(d) & (z > geom.config.floor_height) & (near_max > 0.0)
    # No data far from the silhouette (beyond the hole bands) is open space or out of
    # range: background, i.e. farther.
    inner = cv2.dilate(m, kernel, iterations=pad - 1).astype(bool)
    void = ring & ~inner & ~np.isfinite(d)
    n = int(np.count_nonzero(use)) + int(np.count_nonzero(void))
    if n < 20:
        return False
    rel = geom.config.edge_rel
    far = np.count_nonzero(use & (d > near_max * (1.0 + rel))) + np.count_nonzero(void)
    near = np.count_nonzero(use & (d < near_min * (1.0 - rel)))
    return bool(far < 0.05 * n and near >= 0.3 * n)


class DepthDetector:
    """Backend ``depth``: obstacles as connected above-floor regions of the depth image."""

    name = 'depth'

    def __init__(self, config: DepthConfig | None = None):
        self.config = config or DepthConfig()

    def _near(self, geom: FrameGeometry, mask: np.ndarray) -> bool:
        """Whether the region's nearest points are within ``side_cut_max_range``."""
        pts = geom.points[mask]
        d = np.linalg.norm(pts[:, :2] - geom.origin[:2], axis=1)
        return bool(d.size) and float(np.quantile(d, 0.05)) <= self.config.side_cut_max_range

    def detect(self, geom: FrameGeometry, color: np.ndarray | None = None) -> list[Detection]:
        """2D detections (with masks at working resolution) for one frame."""
        cfg = self.config
        n, labels, stats = geom.regions()
        min_px = max(1, cfg.min_region_px // (geom.factor ** 2))
        out = []
        for i in range(1, n):
            x0, y0, w, h, area = (int(v) for v in stats[i])
            if area < min_px:
                continue
            side = x0 == 0 or x0 + w >= geom.depth.shape[1]
            if cfg.reject_side_regions and side and cfg.roi is None:
                continue
            mask = labels == i
            inr = mask & geom.in_range
            n_in = int(np.count_nonzero(inr))
            if n_in < min_px or n_in < 0.8 * area:
                continue  # beyond range, or runs on past the range or height limit
            if cfg.reject_side_regions and side and not self._near(geom, inr):
                continue  # far and cut: wait until it is seen whole (noisy fragments)
            if _is_structure(geom.points[inr], cfg):
                continue
            if _is_background(geom, mask, y0, y0 + h, x0, x0 + w):
                continue
            mask = inr
            # Confidence: how much of the region's box has depth, and how big it is.
            fill = area / float(w * h)
            conf = min(1.0, area / (4.0 * min_px)) * min(1.0, 0.5 + fill)
            out.append(Detection(geom.to_full_bbox(x0, y0, w, h), float(conf), 'obstacle',
                                 -1, mask))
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
    if det.mask is not None:
        mask = det.mask
    else:
        r0, r1 = max(0, y0 // f), min(hh, -(-y1 // f))
        c0, c1 = max(0, x0 // f), min(ww, -(-x1 // f))
        if r1 <= r0 or c1 <= c0:
            return None
        n, labels, stats = geom.regions((r0, r1, c0, c1))
        if n <= 1:
            return None
        best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        mask = np.zeros((hh, ww), dtype=bool)
        mask[r0:r1, c0:c1] = labels == best
        inr = mask & geom.in_range
        if np.count_nonzero(inr) < 0.8 * np.count_nonzero(mask):
            return None
        mask = inr
    pts = geom.points[mask]
    if len(pts) < min_points:
        return None
    if _is_structure(pts, geom.config):
        return None
    # Edge filtering removed one working pixel along the silhouette: add its width back.
    pad = float(np.median(geom.depth[mask])) / geom.camera.fx
    box = box_from_points(pts, geom.origin, floor_z=0.0, snap_to_floor=snap_to_floor,
                          quantile=quantile, label=det.label, confidence=det.confidence,
                          lateral_pad=pad)
    d = np.linalg.norm(pts[:, :2] - geom.origin[:2], axis=1)
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    side_cut = bool(cols[0] == 0 or cols[-1] == ww - 1)
    truncated = bool(side_cut or rows[0] == 0 or rows[-1] == hh - 1)
    return BoxEstimate(box, int(len(pts)), float(np.quantile(d, 0.05)), truncated, side_cut)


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
