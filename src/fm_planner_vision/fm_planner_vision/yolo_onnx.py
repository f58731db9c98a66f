"""Backend ``yolo_onnx``: YOLOv8 / YOLO11 detection models exported to ONNX.

Pre-processing is the ultralytics one: letterbox to a square ``imgsz`` (aspect kept,
grey 114 padding, centred), RGB, [0, 1] floats, NCHW. The exported model outputs
(1, 4 + nc, N): per anchor a box (cx, cy, w, h) in letterboxed input pixels and nc class
scores (already sigmoid-ed). Decoding: best class per anchor, confidence threshold,
class filter, per-class non-maximum suppression, boxes mapped back to the image.

Inference runs on OpenCV DNN (opencv-python-headless) or, when installed and asked
for, onnxruntime. Class names come from the model's metadata (ultralytics writes
``names``) or the ``class_names`` argument; COCO's 80 names are the fallback.

Pure numpy + OpenCV; nothing here imports rclpy.
"""

from __future__ import annotations

import ast
import os
from dataclasses import dataclass
from typing import Sequence

import cv2
import numpy as np

from .depth_detector import Detection, FrameGeometry

COCO_NAMES = (
    'person', 'bicycle', 'car', 'motorcycle', 'airplane', 'bus', 'train', 'truck', 'boat',
    'traffic light', 'fire hydrant', 'stop sign', 'parking meter', 'bench', 'bird', 'cat',
    'dog', 'horse', 'sheep', 'cow', 'elephant', 'bear', 'zebra', 'giraffe', 'backpack',
    'umbrella', 'handbag', 'tie', 'suitcase', 'frisbee', 'skis', 'snowboard', 'sports ball',
    'kite', 'baseball bat', 'baseball glove', 'skateboard', 'surfboard', 'tennis racket',
    'bottle', 'wine glass', 'cup', 'fork', 'knife', 'spoon', 'bowl', 'banana', 'apple',
    'sandwich', 'orange', 'broccoli', 'carrot', 'hot dog', 'pizza', 'donut', 'cake', 'chair',
    'couch', 'potted plant', 'bed', 'dining table', 'toilet', 'tv', 'laptop', 'mouse',
    'remote', 'keyboard', 'cell phone', 'microwave', 'oven', 'toaster', 'sink',
    'refrigerator', 'book', 'clock', 'vase', 'scissors', 'teddy bear', 'hair drier',
    'toothbrush')


class ModelError(RuntimeError):
    """The model file is missing, unreadable or has an unexpected output layout."""


@dataclass(frozen=True)
class Letterbox:
    """How an image was fitted into the square network input."""

    scale: float
    pad_x: float
    pad_y: float

    def to_image(self, boxes_xyxy: np.ndarray, width: int, height: int) -> np.ndarray:
        """Map (N, 4) input-pixel boxes back to the original image (clipped)."""
        b = boxes_xyxy.astype(np.float64).copy()
        b[:, [0, 2]] = (b[:, [0, 2]] - self.pad_x) / self.scale
        b[:, [1, 3]] = (b[:, [1, 3]] - self.pad_y) / self.scale
        b[:, [0, 2]] = np.clip(b[:, [0, 2]], 0, width)
        b[:, [1, 3]] = np.clip(b[:, [1, 3]], 0, height)
        return b


def letterbox(image: np.ndarray, size: int = 640, color: int = 114
              ) -> tuple[np.ndarray, Letterbox]:
    """Resize keeping the aspect ratio and pad (centred) to ``size`` x ``size``."""
    h, w = image.shape[:2]
    s = min(size / h, size / w)
    nw, nh = int(round(w * s)), int(round(h * s))
    resized = cv2.resize(image, (nw, nh), interpolation=cv2.INTER_LINEAR) \
        if (nw, nh) != (w, h) else image
    px, py = (size - nw) / 2.0, (size - nh) / 2.0
    top, left = int(round(py - 0.1)), int(round(px - 0.1))
    out = cv2.copyMakeBorder(resized, top, size - nh - top, left, size - nw - left,
                             cv2.BORDER_CONSTANT, value=(color, color, color))
    return out, Letterbox(s, float(left), float(top))


def nms(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float) -> np.ndarray:
    """Indices kept by greedy non-maximum suppression, best score first."""
    if len(boxes) == 0:
        return np.zeros(0, dtype=int)
    x0, y0, x1, y1 = boxes.T
    area = np.maximum(0.0, x1 - x0) * np.maximum(0.0, y1 - y0)
    order = np.argsort(-scores, kind='stable')
    keep = []
    while order.size:
        i = order[0]
        keep.append(i)
        rest = order[1:]
        iw = np.maximum(0.0, np.minimum(x1[i], x1[rest]) - np.maximum(x0[i], x0[rest]))
        ih = np.maximum(0.0, np.minimum(y1[i], y1[rest]) - np.maximum(y0[i], y0[rest]))
        inter = iw * ih
        iou = inter / np.maximum(area[i] + area[rest] - inter, 1e-12)
        order = rest[iou <= iou_threshold]
    return np.asarray(keep, dtype=int)


def decode(output: np.ndarray, conf_threshold: float = 0.25, iou_threshold: float = 0.45,
           keep_classes: Sequence[int] | None = None, max_det: int = 100
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Decode a YOLOv8/YOLO11 output (1, 4 + nc, N) into boxes, scores, class ids.

    Returns (M, 4) xyxy boxes in network-input pixels, (M,) scores and (M,) class ids
    after the threshold, the class filter and per-class NMS, best first.

    Raises:
        ModelError: the tensor does not have the (1, 4 + nc, N) layout.
    """
    out = np.asarray(output)
    if out.ndim == 3 and out.shape[0] == 1:
        out = out[0]
    if out.ndim != 2 or out.shape[0] < 5:
        raise ModelError(f'expected a (1, 4 + nc, N) output, got {np.shape(output)}')
    pred = out.T.astype(np.float32)  # (N, 4 + nc)
    scores_all = pred[:, 4:]
    cls = np.argmax(scores_all, axis=1)
    score = scores_all[np.arange(len(pred)), cls]
    ok = score >= conf_threshold
    if keep_classes is not None:
        ok &= np.isin(cls, np.asarray(list(keep_classes), dtype=int))
    ok &= np.all(np.isfinite(pred[:, :4]), axis=1)
    pred, cls, score = pred[ok], cls[ok], score[ok]
    cx, cy, w, h = pred[:, 0], pred[:, 1], pred[:, 2], pred[:, 3]
    boxes = np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], axis=1)
    keep_all = []
    for c in np.unique(cls):
        idx = np.flatnonzero(cls == c)
        keep_all.extend(idx[nms(boxes[idx], score[idx], iou_threshold)])
    keep_all = np.asarray(keep_all, dtype=int)
    if keep_all.size:
        keep_all = keep_all[np.argsort(-score[keep_all], kind='stable')][:max_det]
    return boxes[keep_all], score[keep_all], cls[keep_all]


def read_class_names(model_path: str) -> list[str] | None:
    """Class names from an ultralytics ONNX file's metadata (``names``), if present."""
    try:
        import onnx
        m = onnx.load(model_path, load_external_data=False)
    except Exception:  # noqa: BLE001 - no onnx package or a file onnx can't parse
        return None
    for prop in m.metadata_props:
        if prop.key == 'names':
            try:
                names = ast.literal_eval(prop.value)
            except (ValueError, SyntaxError):
                return None
            if isinstance(names, dict):
                return [str(names[k]) for k in sorted(names)]
            if isinstance(names, (list, tuple)):
                return [str(n) for n in names]
    return None


class YoloOnnxDetector:
    """YOLOv8/YOLO11 ONNX detector (2D boxes; :func:`~.depth_detector.lift` adds 3D).

    Args:
        model_path: the .onnx file.
        classes: class names or ids to keep (empty = all).
        conf_threshold, iou_threshold: decoding thresholds.
        imgsz: network input size [px] (the export's, 640 by default).
        runtime: 'opencv' or 'onnxruntime'.
        class_names: overrides the names in the model's metadata.
    """

    name = 'yolo_onnx'
    #: Whether :meth:`detect` reads the colour image (the node subscribes to it only then).
    uses_color = True

    def __init__(self, model_path: str, classes: Sequence[str | int] = (),
                 conf_threshold: float = 0.25, iou_threshold: float = 0.45,
                 imgsz: int = 640, runtime: str = 'opencv',
                 class_names: Sequence[str] | None = None):
        if not model_path or not os.path.isfile(model_path):
            raise ModelError(f'no ONNX model at {model_path!r} (see the README: export one '
                             f'with `yolo export model=yolov8n.pt format=onnx opset=12`)')
        if not 0.0 <= conf_threshold <= 1.0 or not 0.0 <= iou_threshold <= 1.0:
            raise ValueError('thresholds must be in [0, 1]')
        self.model_path = model_path
        self.imgsz = int(imgsz)
        self.conf_threshold, self.iou_threshold = conf_threshold, iou_threshold
        self.runtime = runtime
        if runtime == 'opencv':
            try:
                self._net = cv2.dnn.readNetFromONNX(model_path)
            except cv2.error as e:
                raise ModelError(f'OpenCV DNN cannot load {model_path}: {e}') from e
        elif runtime == 'onnxruntime':
            try:
                import onnxruntime as ort
            except ImportError as e:
                raise ModelError('runtime onnxruntime asked for but not installed '
                                 '(pip install onnxruntime)') from e
            self._sess = ort.InferenceSession(model_path, providers=['CPUExecutionProvider'])
            self._input = self._sess.get_inputs()[0].name
        else:
            raise ValueError(f'runtime must be opencv or onnxruntime, got {runtime!r}')
        self.names = list(class_names) if class_names else (read_class_names(model_path)
                                                             or list(COCO_NAMES))
        self.keep = self._resolve_classes(classes)

    def _resolve_classes(self, classes) -> list[int] | None:
        if not classes:
            return None
        ids = []
        for c in classes:
            if isinstance(c, (int, np.integer)) or (isinstance(c, str) and c.isdigit()):
                ids.append(int(c))
            elif c in self.names:
                ids.append(self.names.index(c))
            else:
                raise ValueError(f'class {c!r} is not in the model ({len(self.names)} '
                                 f'classes: {", ".join(self.names[:10])}, ...)')
        return ids

    def infer(self, blob: np.ndarray) -> np.ndarray:
        """Raw network output for an NCHW float32 blob."""
        if self.runtime == 'opencv':
            self._net.setInput(blob)
            return self._net.forward()
        return self._sess.run(None, {self._input: blob})[0]

    def predict(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Boxes (xyxy, image pixels), scores and class ids for an HxWx3 RGB image."""
        if rgb.ndim != 3 or rgb.shape[2] != 3:
            raise ValueError(f'expected an HxWx3 RGB image, got {rgb.shape}')
        img, lb = letterbox(rgb, self.imgsz)
        blob = np.ascontiguousarray(img.transpose(2, 0, 1)[None], dtype=np.float32) / 255.0
        out = self.infer(blob)
        boxes, scores, cls = decode(out, self.conf_threshold, self.iou_threshold, self.keep)
        return lb.to_image(boxes, rgb.shape[1], rgb.shape[0]), scores, cls

    def detect(self, geom: FrameGeometry | None, color: np.ndarray | None) -> list[Detection]:
        """2D detections (no masks: lifting picks the object's pixels in each box)."""
        if color is None:
            raise ValueError('the yolo_onnx backend needs the colour image')
        boxes, scores, cls = self.predict(color)
        out = []
        for b, s, c in zip(boxes, scores, cls):
            x0, y0, x1, y1 = (int(round(v)) for v in b)
            if x1 - x0 < 2 or y1 - y0 < 2:
                continue
            name = self.names[c] if 0 <= c < len(self.names) else str(int(c))
            out.append(Detection((x0, y0, x1, y1), float(s), name, int(c)))
        return out
