"""Multi-frame obstacle tracker for a static world: associate, smooth, confirm, drop.

Each frame's 3D boxes are matched to known tracks (greedy by horizontal centre
distance inside a gate, labels must agree unless one is generic). A track is published
(``confirmed``) after ``confirm_frames`` hits, and dropped after ``max_misses`` frames in
which it *should* have been seen but was not. Whether a track should have been seen is
the caller's business (``expected`` callback: in the field of view, in range, not
occluded): in a static world an obstacle behind the camera has not gone away. Positions
and sizes are averaged (running mean for the first frames, then an exponential moving
average); ids are stable ('v1', 'v2', ... never reused).

A *partial* detection (cut by the image border: the box seen is smaller than the
obstacle) never shrinks a track: until a track has been seen whole, partial views are
united (the box grows to cover every part seen); once it has, they only keep it alive.
The first whole view replaces the partial geometry.

Pure Python/numpy; nothing here imports rclpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable, Sequence

import numpy as np

from fm_planner_core.geometry import Box

GENERIC_LABELS = frozenset({'', 'obstacle', 'unknown'})
#: Largest gap [m] between a partial track's footprint and a whole one's for both to be
#: one obstacle.
TOUCH_TOLERANCE = 0.1


@dataclass(frozen=True)
class TrackerConfig:
    """Tracker parameters.

    Attributes:
        confirm_frames: hits before a track is published (k).
        max_misses: consecutive expected-but-unseen frames before it is dropped (m).
        gate: largest horizontal centre distance for an association [m].
        smoothing: weight of a new observation once the running mean has settled
            (0 < smoothing <= 1; 1 = no smoothing).
    """

    confirm_frames: int = 3
    max_misses: int = 5
    gate: float = 0.6
    smoothing: float = 0.3

    def __post_init__(self):
        if self.confirm_frames < 1 or self.max_misses < 1:
            raise ValueError('confirm_frames and max_misses must be >= 1')
        if not (self.gate > 0.0 and math.isfinite(self.gate)):
            raise ValueError(f'gate must be > 0, got {self.gate}')
        if not 0.0 < self.smoothing <= 1.0:
            raise ValueError(f'smoothing must be in (0, 1], got {self.smoothing}')


@dataclass
class Track:
    """One tracked obstacle."""

    id: str
    center: np.ndarray
    size: np.ndarray
    label: str
    confidence: float
    hits: int = 1
    misses: int = 0
    confirmed: bool = False
    last_seen: float = 0.0
    whole: bool = True          # seen whole at least once (else: partial views only)
    geometry_hits: int = 1      # whole views averaged into centre and size

    def box(self) -> Box:
        return Box(tuple(self.center), tuple(self.size), id=self.id, label=self.label,
                   confidence=float(min(1.0, max(0.0, self.confidence))))


def _footprints_touch(a: Track, b: Track, tol: float = TOUCH_TOLERANCE) -> bool:
    """Whether the horizontal footprints of two tracks overlap or lie within ``tol`` [m]."""
    gap = np.abs(a.center[:2] - b.center[:2]) - 0.5 * (a.size[:2] + b.size[:2])
    return bool(np.all(gap <= tol))


def _labels_compatible(a: str, b: str) -> bool:
    return a == b or a in GENERIC_LABELS or b in GENERIC_LABELS


class Tracker:
    """Tracks obstacles over frames; see the module docstring."""

    def __init__(self, config: TrackerConfig | None = None):
        self.config = config or TrackerConfig()
        self.tracks: list[Track] = []
        self._next_id = 1

    def reset(self) -> None:
        self.tracks.clear()

    def confirmed(self) -> list[Box]:
        """Boxes of the confirmed tracks, ordered by id number."""
        return [t.box() for t in sorted(self.tracks, key=lambda t: int(t.id[1:]))
                if t.confirmed]

    def update(self, detections: Iterable[Box], stamp: float = 0.0,
               expected: Callable[[Track], bool] | None = None,
               partial: Sequence[bool] | None = None) -> list[Box]:
        """Fold one frame's detections in; returns the confirmed boxes afterwards.

        Args:
            detections: 3D boxes seen in this frame (map frame).
            stamp: frame time [s] (kept as ``last_seen``).
            expected: whether an unmatched track should have been visible in this
                frame (counts as a miss); None = every unmatched track misses.
            partial: per detection, whether it is cut by the image border (see the
                module docstring); None = all whole.
        """
        cfg = self.config
        dets = [d for d in detections]
        part = [bool(x) for x in partial] if partial is not None else [False] * len(dets)
        if len(part) != len(dets):
            raise ValueError(f'{len(part)} partial flags for {len(dets)} detections')
        pairs = []
        for ti, t in enumerate(self.tracks):
            for di, d in enumerate(dets):
                if not _labels_compatible(t.label, d.label):
                    continue
                dist = math.hypot(t.center[0] - d.center[0], t.center[1] - d.center[1])
                if dist <= cfg.gate:
                    pairs.append((dist, ti, di))
        pairs.sort()
        used_t, used_d = set(), set()
        for _, ti, di in pairs:
            if ti in used_t or di in used_d:
                continue
            used_t.add(ti)
            used_d.add(di)
            self._fold(self.tracks[ti], dets[di], stamp, part[di])
        keep = []
        for ti, t in enumerate(self.tracks):
            if ti not in used_t and (expected is None or expected(t)):
                t.misses += 1
                if t.misses >= cfg.max_misses or (not t.confirmed and t.misses >= 2):
                    continue  # gone (unconfirmed candidates die fast: likely noise)
            keep.append(t)
        self.tracks = keep
        for di, d in enumerate(dets):
            if di not in used_d:
                self.tracks.append(Track(f'v{self._next_id}', np.array(d.center, float),
                                         np.array(d.size, float), d.label or 'obstacle',
                                         float(d.confidence), last_seen=stamp,
                                         confirmed=cfg.confirm_frames <= 1,
                                         whole=not part[di]))
                self._next_id += 1
        self._merge_overlapping()
        return self.confirmed()

    def _fold(self, t: Track, d: Box, stamp: float, partial: bool = False) -> None:
        cfg = self.config
        t.hits += 1
        t.misses = 0
        t.last_seen = stamp
        if partial:
            if not t.whole:  # grow to cover every part seen so far
                lo = np.minimum(t.center - 0.5 * t.size, np.asarray(d.lo, float))
                hi = np.maximum(t.center + 0.5 * t.size, np.asarray(d.hi, float))
                t.center, t.size = 0.5 * (lo + hi), hi - lo
        elif not t.whole:  # the first whole view replaces the partial geometry
            t.whole = True
            t.geometry_hits = 1
            t.center = np.asarray(d.center, float).copy()
            t.size = np.asarray(d.size, float).copy()
        else:
            t.geometry_hits += 1
            a = max(cfg.smoothing, 1.0 / t.geometry_hits)
            t.center = (1.0 - a) * t.center + a * np.asarray(d.center, float)
            t.size = (1.0 - a) * t.size + a * np.asarray(d.size, float)
        a = max(cfg.smoothing, 1.0 / t.hits)
        t.confidence = (1.0 - a) * t.confidence + a * float(d.confidence)
        if t.label in GENERIC_LABELS and d.label not in GENERIC_LABELS:
            t.label = d.label
        if t.hits >= cfg.confirm_frames:
            t.confirmed = True

    def _merge_overlapping(self) -> None:
        """Two tracks whose centres came within half the gate describe one obstacle; so
        do a partial-only track and a whole one whose footprints touch (a sliver of an
        obstacle's edge, seen cut by the image border, is that obstacle)."""
        half = 0.5 * self.config.gate
        out: list[Track] = []
        for t in sorted(self.tracks, key=lambda t: (not t.whole, -t.hits)):
            if any(_labels_compatible(t.label, o.label)
                   and (math.hypot(t.center[0] - o.center[0], t.center[1] - o.center[1]) < half
                        or (not t.whole and o.whole and _footprints_touch(t, o)))
                   for o in out):
                continue
            out.append(t)
        self.tracks = out
