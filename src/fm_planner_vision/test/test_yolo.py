"""YOLO decoding/NMS on constructed tensors; ONNX export + load + inference."""

import numpy as np
import pytest

from fm_planner_vision.yolo_onnx import (Letterbox, ModelError, YoloOnnxDetector, decode,
                                         letterbox, nms, read_class_names)


def make_output(rows, nc=3, n=20):
    """(1, 4 + nc, n) tensor; rows = [(cx, cy, w, h, cls, score)], other anchors empty."""
    out = np.zeros((1, 4 + nc, n), dtype=np.float32)
    for j, (cx, cy, w, h, c, s) in enumerate(rows):
        out[0, :4, j] = (cx, cy, w, h)
        out[0, 4 + c, j] = s
    return out


def test_nms_suppresses_overlaps_best_first():
    boxes = np.array([[0, 0, 10, 10], [1, 1, 11, 11], [20, 20, 30, 30]], dtype=float)
    keep = nms(boxes, np.array([0.8, 0.9, 0.5]), 0.5)
    assert list(keep) == [1, 2]
    assert list(nms(boxes, np.array([0.8, 0.9, 0.5]), 0.99)) == [1, 0, 2]


def test_decode_threshold_per_class_nms_and_filter():
    out = make_output([(100, 100, 40, 40, 0, 0.9), (102, 101, 40, 40, 0, 0.8),  # dup
                       (101, 100, 40, 40, 1, 0.7),  # same place, other class: kept
                       (300, 300, 20, 20, 2, 0.2),  # below threshold
                       (400, 200, 60, 30, 2, 0.6)])
    boxes, scores, cls = decode(out, conf_threshold=0.25, iou_threshold=0.5)
    assert list(cls) == [0, 1, 2]
    assert np.allclose(scores, [0.9, 0.7, 0.6])
    assert np.allclose(boxes[0], [80, 80, 120, 120])
    assert np.allclose(boxes[2], [370, 185, 430, 215])
    _, _, cls = decode(out, 0.25, 0.5, keep_classes=[2])
    assert list(cls) == [2]
    with pytest.raises(ModelError):
        decode(np.zeros((1, 3, 10)))


def test_letterbox_roundtrip():
    img = np.zeros((480, 640, 3), np.uint8)
    out, lb = letterbox(img, 640)
    assert out.shape == (640, 640, 3) and lb.scale == 1.0 and lb.pad_y == 80
    assert out[0, 0, 0] == 114 and out[320, 320, 0] == 0
    b = lb.to_image(np.array([[100, 180, 200, 280]]), 640, 480)
    assert np.allclose(b, [[100, 100, 200, 200]])
    lb2 = Letterbox(0.5, 0, 80)
    assert np.allclose(lb2.to_image(np.array([[10, 90, 20, 100]]), 1280, 960),
                       [[20, 20, 40, 40]])


torch = pytest.importorskip('torch')


class TinyYolo(torch.nn.Module):
    """A tiny network with YOLOv8's output layout (1, 4 + nc, N).

    Boxes and scores come from biases (so the test knows where they are) plus a small
    input-dependent term (so inference really runs the convolution).
    """

    def __init__(self, nc=3, n=64, box=(320.0, 320.0, 100.0, 80.0)):
        super().__init__()
        self.nc, self.n = nc, n
        self.conv = torch.nn.Conv2d(3, 4, 3, stride=16)
        self.pool = torch.nn.AdaptiveAvgPool2d(1)
        self.head = torch.nn.Linear(4, (4 + nc) * n)
        with torch.no_grad():
            self.head.weight.mul_(0.01)
            b = torch.zeros(4 + nc, n)
            b[4:, :] = -8.0  # logits: nothing detected ...
            b[:4, 0] = torch.tensor(box)  # ... except anchor 0
            b[4 + 1, 0] = 4.0  # class 1, sigmoid = 0.98
            self.head.bias.copy_(b.flatten())

    def forward(self, x):
        y = self.head(self.pool(torch.relu(self.conv(x))).flatten(1)).view(-1, 4 + self.nc,
                                                                           self.n)
        return torch.cat([y[:, :4], torch.sigmoid(y[:, 4:])], dim=1)


@pytest.fixture(scope='module')
def onnx_model(tmp_path_factory):
    import onnx
    path = tmp_path_factory.mktemp('yolo') / 'tiny_yolo.onnx'
    model = TinyYolo().eval()
    torch.onnx.export(model, torch.rand(1, 3, 640, 640), str(path), opset_version=12,
                      input_names=['images'], output_names=['output0'], dynamo=False)
    m = onnx.load(str(path))
    # ultralytics stores the class names like this
    m.metadata_props.add(key='names', value="{0: 'box', 1: 'chair', 2: 'person'}")
    onnx.save(m, str(path))
    return path, model


def test_onnx_load_and_inference_matches_torch(onnx_model):
    path, model = onnx_model
    assert read_class_names(str(path)) == ['box', 'chair', 'person']
    det = YoloOnnxDetector(str(path), conf_threshold=0.5)
    blob = np.random.default_rng(0).random((1, 3, 640, 640), dtype=np.float32)
    out = det.infer(blob)
    ref = model(torch.from_numpy(blob)).detach().numpy()
    assert out.shape == (1, 7, 64)
    assert np.allclose(out, ref, atol=1e-4)
    # full predict on a 640x480 image: the box at (320, 320) in the letterboxed input
    # is at (320, 240) in the image (80 px of padding on top)
    boxes, scores, cls = det.predict(np.zeros((480, 640, 3), np.uint8))
    assert list(cls) == [1] and scores[0] > 0.95
    assert np.allclose(boxes[0], [270, 200, 370, 280], atol=1.0)
    assert det.detect(None, np.zeros((480, 640, 3), np.uint8))[0].label == 'chair'


def test_onnx_class_filter_and_errors(onnx_model, tmp_path):
    path, _ = onnx_model
    assert YoloOnnxDetector(str(path), classes=['person']).predict(
        np.zeros((480, 640, 3), np.uint8))[0].shape == (0, 4)
    with pytest.raises(ValueError):
        YoloOnnxDetector(str(path), classes=['giraffe'])
    with pytest.raises(ModelError):
        YoloOnnxDetector(str(tmp_path / 'missing.onnx'))
    bad = tmp_path / 'bad.onnx'
    bad.write_bytes(b'not a model')
    with pytest.raises(ModelError):
        YoloOnnxDetector(str(bad))


def test_yolo_backend_end_to_end_on_a_synthetic_frame(tmp_path):
    """A YOLO box around a cube (plus floor and sky) lifts to the cube's 3D box."""
    import math
    camera = pytest.importorskip('fm_planner_sim.camera')
    from fm_planner_core.frames import quat_from_yaw
    from fm_planner_core.geometry import Box
    from fm_planner_vision.pipeline import Pipeline
    from fm_planner_vision.projection import CameraModel
    # The cube's face spans u 218..422, v 138..342 at 3 m; the network's box is larger
    # (letterboxed input: v + 80 px of padding).
    path = tmp_path / 'around_cube.onnx'
    torch.onnx.export(TinyYolo(box=(320.0, 320.0, 260.0, 250.0)).eval(),
                      torch.rand(1, 3, 640, 640), str(path), opset_version=12,
                      input_names=['images'], output_names=['output0'], dynamo=False)
    cube = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b')
    q = quat_from_yaw(math.pi / 2)
    f = camera.RGBDCamera([cube], None, imperfections=camera.Imperfections.realsense(),
                          seed=2).render((0.0, 0.0, 0.5), q)
    pipe = Pipeline(YoloOnnxDetector(str(path), class_names=['box', 'chair', 'person']))
    res = pipe.process(f.depth, CameraModel(640, 480, 615.0, 615.0, 320.0, 240.0),
                       (0.0, 0.0, 0.5), q, f.color)
    assert len(res.estimates) == 1
    b = res.estimates[0].box
    assert b.label == 'chair'
    assert math.dist(b.center[:2], cube.center[:2]) < 0.06
    assert np.allclose(b.size, cube.size, atol=0.1)
