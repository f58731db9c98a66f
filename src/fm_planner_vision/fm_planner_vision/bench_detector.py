"""Frames per second of the detector pipeline and of the synthetic camera at 640x480.

Times, on frames of the synthetic camera (paper scenario S2 and task T1, with sensor
imperfections), what the ``obstacle_detector`` node does per synchronised frame after
decoding the messages: depth unit conversion (16UC1 -> m), the backend, 3D lifting and
the tracker. Backends:

* ``depth`` — the weights-free default;
* ``yolo_onnx (tiny)`` — a tiny network with YOLOv8's output layout (pipeline overhead:
  letterbox, DNN call, decode, NMS, lifting);
* ``yolo_onnx (v8n-sized)`` — a stand-in with about YOLOv8n's compute (random weights,
  no weights can be downloaded here), for the cost of a real model on this CPU.

The ONNX models are exported on the fly with torch (skipped if torch is missing).
Prints a Markdown table headed by its provenance (commit, command line, date, load:
``eval_accuracy.provenance``); ``--out`` also writes it to a file.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time

import numpy as np

from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.scenarios import load_scenario

from .depth_detector import DepthConfig, DepthDetector
from .eval_accuracy import provenance, provenance_line
from .pipeline import Pipeline
from .projection import CameraModel, depth_to_meters


def _frames(noise: bool = True):
    from fm_planner_sim.camera import Imperfections, RGBDCamera, room_from_bounds
    out = []
    for name, pos, yaw in [('s2', (-1.0, 6.0, 0.5), -1.9), ('t1', (0.5, 0.3, 0.6), 1.57)]:
        sc = load_scenario(name)
        cam = RGBDCamera(sc.obstacles, room_from_bounds(sc.bounds),
                         imperfections=Imperfections.realsense() if noise else None, seed=1)
        q = quat_from_yaw(yaw)
        f = cam.render(pos, q)
        out.append((f.depth_16uc1(), f.color, pos, q))
    return out


def _export(model, path):
    import torch
    torch.onnx.export(model.eval(), torch.rand(1, 3, 640, 640), path, opset_version=12,
                      input_names=['images'], output_names=['output0'], dynamo=False)


def _tiny_model():
    import torch

    class Tiny(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.conv = torch.nn.Conv2d(3, 8, 3, stride=16)
            self.pool = torch.nn.AdaptiveAvgPool2d(1)
            self.head = torch.nn.Linear(8, 84 * 8400)

        def forward(self, x):
            y = self.head(self.pool(torch.relu(self.conv(x))).flatten(1)).view(-1, 84, 8400)
            return torch.cat([y[:, :4] * 0 + 320.0, torch.sigmoid(y[:, 4:] - 10.0)], 1)
    return Tiny()


def _v8n_sized():
    """Plain conv backbone + 3-scale head with YOLOv8n-like compute, output (1, 84, 8400)."""
    import torch
    nn = torch.nn

    def cbs(i, o, s=1):
        return nn.Sequential(nn.Conv2d(i, o, 3, s, 1, bias=False), nn.BatchNorm2d(o), nn.SiLU())

    class V8nSized(nn.Module):
        def __init__(self):
            super().__init__()
            self.s1 = nn.Sequential(cbs(3, 16, 2), cbs(16, 32, 2), cbs(32, 32), cbs(32, 32))
            self.s2 = nn.Sequential(cbs(32, 64, 2), cbs(64, 64), cbs(64, 64), cbs(64, 64))
            self.s3 = nn.Sequential(cbs(64, 128, 2), cbs(128, 128), cbs(128, 128))
            self.s4 = nn.Sequential(cbs(128, 256, 2), cbs(256, 256), cbs(256, 256))
            self.h = nn.ModuleList([nn.Sequential(cbs(c, 64), nn.Conv2d(64, 84, 1))
                                    for c in (64, 128, 256)])

        def forward(self, x):
            a = self.s2(self.s1(x))
            b = self.s3(a)
            c = self.s4(b)
            y = torch.cat([h(t).flatten(2) for h, t in zip(self.h, (a, b, c))], 2)
            return torch.cat([y[:, :4], torch.sigmoid(y[:, 4:])], 1)
    return V8nSized()


def _macs(model) -> float:
    import torch
    total = [0]

    def hook(m, i, o):
        total[0] += o.numel() * m.in_channels // m.groups * m.kernel_size[0] * m.kernel_size[1]
    hs = [m.register_forward_hook(hook) for m in model.modules()
          if isinstance(m, torch.nn.Conv2d)]
    with torch.no_grad():
        model.eval()(torch.rand(1, 3, 640, 640))
    for h in hs:
        h.remove()
    return total[0] / 1e9


def time_pipeline(pipe: Pipeline, frames, n: int) -> tuple[float, float]:
    """Mean and p95 time per frame [s] over ``n`` frames (cycling through ``frames``)."""
    cam = CameraModel(640, 480, 615.0, 615.0, 320.0, 240.0)
    times = []
    for i in range(n + 2):
        d16, rgb, pos, q = frames[i % len(frames)]
        t0 = time.perf_counter()
        depth = depth_to_meters(d16, '16UC1', 0.001)
        pipe.process(depth, cam, pos, q, rgb, stamp=0.1 * i)
        if i >= 2:  # first frames warm caches / the DNN
            times.append(time.perf_counter() - t0)
    return float(np.mean(times)), float(np.quantile(times, 0.95))


def time_camera(n: int) -> list[tuple[str, float]]:
    from fm_planner_sim.camera import Imperfections, RGBDCamera, room_from_bounds
    rows = []
    for name, noise in [('s2', False), ('s2', True), ('t1', False), ('t1', True)]:
        sc = load_scenario(name)
        cam = RGBDCamera(sc.obstacles, room_from_bounds(sc.bounds),
                         imperfections=Imperfections.realsense() if noise else None)
        q = quat_from_yaw(math.atan2(sc.goal[1] - sc.start[1], sc.goal[0] - sc.start[0]))
        cam.render(sc.start, q)
        t0 = time.perf_counter()
        for _ in range(n):
            f = cam.render(sc.start, q)
            f.depth_16uc1()
        rows.append((f"{name}, {'imperfections on' if noise else 'clean'}",
                     (time.perf_counter() - t0) / n))
    return rows


def markdown(rows, cam_rows, prov: dict) -> str:
    """The page: ``rows`` = (backend, GMACs, mean [s], p95 [s]) per backend, ``cam_rows`` =
    (scene, seconds per render), headed by ``prov`` (``eval_accuracy.provenance``, taken at
    the end of the run: its load is the load the timings ran under)."""
    lines = ['# Detector and camera speed', '', provenance_line(prov), '',
             'Detector pipeline at 640×480 (16UC1 -> m, backend, 3D lifting, tracker):', '',
             '| backend | model GMACs | mean ms / frame | p95 ms | fps |', '|---|---|---|---|---|']
    for label, macs, mean, p95 in rows:
        lines.append(f'| {label} | {macs} | {1000 * mean:.1f} | {1000 * p95:.1f} | '
                     f'{1.0 / mean:.1f} |')
    lines += ['', 'Synthetic camera render at 640×480 (colour + depth + 16UC1 conversion):', '',
              '| scene | ms / frame | fps |', '|---|---|---|']
    for label, t in cam_rows:
        lines.append(f'| {label} | {1000 * t:.1f} | {1.0 / t:.1f} |')
    return '\n'.join(lines) + '\n'


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--frames', type=int, default=30, help='timed frames per backend')
    ap.add_argument('--out', default='', help='also write the tables to this file')
    argv = sys.argv[1:] if argv is None else list(argv)
    a = ap.parse_args(argv)
    frames = _frames()
    rows = []
    pipe = Pipeline(DepthDetector(DepthConfig()))
    rows.append(('depth', '–', *time_pipeline(pipe, frames, a.frames)))
    try:
        import torch  # noqa: F401
        from .yolo_onnx import YoloOnnxDetector
        with tempfile.TemporaryDirectory() as tmp:
            for label, model in [('yolo_onnx (tiny, layout only)', _tiny_model()),
                                 ('yolo_onnx (YOLOv8n-sized stand-in)', _v8n_sized())]:
                path = os.path.join(tmp, 'm.onnx')
                _export(model, path)
                macs = _macs(model)
                det = YoloOnnxDetector(path, conf_threshold=0.25)
                pipe = Pipeline(det, DepthConfig(), min_confidence=0.25)
                rows.append((label, f'{macs:.2f}', *time_pipeline(pipe, frames,
                                                                   max(5, a.frames // 3))))
    except ImportError:
        print('torch not installed: yolo_onnx rows skipped', file=sys.stderr)
    cam_rows = time_camera(max(10, a.frames))
    prov = provenance('fm_planner_vision.bench_detector', argv, a.out or None)
    text = markdown(rows, cam_rows, prov)
    print(text)
    if a.out:
        with open(a.out, 'w', encoding='utf-8') as f:
            f.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
