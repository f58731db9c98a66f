"""The detector node's whole per-frame pipeline, without ROS.

depth (+ colour) + intrinsics + vehicle pose at the image stamp -> backend detections ->
3D boxes -> tracker -> confirmed obstacles. The node, the benchmark and the accuracy
evaluation all run this same code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from fm_planner_core.geometry import Box

from .depth_detector import (DepthConfig, DepthDetector, EmptyDepthError, FrameGeometry,
                             detect_boxes)
from .projection import BoxEstimate, CameraModel, Mount, camera_in_map
from .tracking import Track, Tracker, TrackerConfig


@dataclass
class FrameResult:
    """What one frame produced."""

    estimates: list[BoxEstimate] = field(default_factory=list)
    obstacles: list[Box] = field(default_factory=list)  # confirmed tracks after the frame
    warning: str = ''  # why the frame gave no detections, if it was unusable


def make_backend(backend: str, depth_config: DepthConfig, model_path: str = '',
                 classes: Sequence[str] = (), conf_threshold: float = 0.25,
                 iou_threshold: float = 0.45, runtime: str = 'opencv', imgsz: int = 640):
    """Backend by name: 'depth' or 'yolo_onnx'."""
    if backend == 'depth':
        return DepthDetector(depth_config)
    if backend == 'yolo_onnx':
        from .yolo_onnx import YoloOnnxDetector
        return YoloOnnxDetector(model_path, classes, conf_threshold, iou_threshold,
                                imgsz=imgsz, runtime=runtime)
    raise ValueError(f"backend must be 'depth' or 'yolo_onnx', got {backend!r}")


#: The eight corners of a box, as signs of its half size.
_CORNER_SIGNS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])


class Pipeline:
    """Backend + lifting + tracker for one camera."""

    def __init__(self, backend, depth_config: DepthConfig | None = None,
                 tracker_config: TrackerConfig | None = None, mount: Mount | None = None,
                 min_confidence: float = 0.0):
        self.backend = backend
        self.depth_config = depth_config or DepthConfig()
        self.tracker = Tracker(tracker_config)
        self.mount = mount or Mount()
        self.min_confidence = min_confidence

    def process(self, depth_m: np.ndarray, camera: CameraModel, position: Sequence[float],
                orientation: Sequence[float], color: np.ndarray | None = None,
                stamp: float = 0.0) -> FrameResult:
        """Run one frame. Bad frames (no valid depth) give no detections and a warning;
        the tracker is not told about them, so they cost no track a miss.

        Raises:
            FrameError: sizes or intrinsics that do not fit the image.
        """
        origin, rot = camera_in_map(position, orientation, self.mount)
        try:
            geom = FrameGeometry(depth_m, camera, origin, rot, self.depth_config)
        except EmptyDepthError as e:
            return FrameResult(obstacles=self.tracker.confirmed(), warning=str(e))
        if color is not None and color.shape[:2] != depth_m.shape:
            from .projection import FrameError
            raise FrameError(f'colour is {color.shape[1]}x{color.shape[0]}, depth is '
                             f'{depth_m.shape[1]}x{depth_m.shape[0]} (not aligned?)')
        est = [e for e in detect_boxes(self.backend, geom, color)
               if e.box.confidence >= self.min_confidence]
        # Only a cut by the left/right border hides part of the footprint the planner
        # uses; a box cut at the top or bottom still shows its whole width.
        boxes = self.tracker.update([e.box for e in est], stamp,
                                    expected=lambda t: self.expected(t, geom),
                                    partial=[e.side_cut for e in est])
        return FrameResult(est, boxes)

    @staticmethod
    def expected(track: Track, geom: FrameGeometry, margin: float = 0.02) -> bool:
        """Should this frame have shown the track? Whole in view, in range, not hidden.

        "Whole" is horizontal: the detector drops regions cut by the left/right image
        border (see ``DepthConfig.reject_side_regions``), so a box partly beside the
        image must not count as missed; one cut at the top or bottom is still detected.
        """
        cam = geom.camera
        cfg = geom.config
        c = np.asarray(track.center, dtype=float)
        h = 0.5 * np.asarray(track.size, dtype=float)
        corners = c + h * _CORNER_SIGNS
        pc = (corners - geom.origin) @ geom.rotation  # rows: corners in the optical frame
        if np.any(pc[:, 2] <= cfg.min_range) or np.all(pc[:, 2] >= cfg.max_range):
            return False
        u = cam.fx * pc[:, 0] / pc[:, 2] + cam.cx
        if u.min() < margin * cam.width or u.max() > (1.0 - margin) * cam.width:
            return False
        p = geom.rotation.T @ (c - geom.origin)
        uc = cam.fx * p[0] / p[2] + cam.cx
        vc = cam.fy * p[1] / p[2] + cam.cy
        if not 0 <= vc < cam.height:
            return False
        r0, c0 = int(vc), int(uc)
        win = geom.depth[max(0, r0 - 2):r0 + 3, max(0, c0 - 2):c0 + 3]
        win = win[np.isfinite(win)]
        if win.size == 0:
            return False  # no data there: can't tell
        half = 0.5 * float(max(track.size[0], track.size[1]))
        return bool(np.median(win) > p[2] - half - 0.3)  # nearer surface = occluded
