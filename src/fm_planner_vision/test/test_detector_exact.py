"""The depth detector's fast paths give what the straightforward computations give,
bit for bit: quantiles from one sort, histograms by bisection, float32 crop bounds,
the edge threshold computed once, and lift() reusing what detect() worked out."""

import math
import pickle

import numpy as np
import pytest

from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.geometry import Bounds, Box
from fm_planner_vision.depth_detector import (DepthConfig, DepthDetector, Detection,
                                              FrameGeometry, _f32_at_least, _f32_at_most,
                                              lift)
from fm_planner_vision.projection import (CameraModel, Mount, camera_in_map, quantile_1d,
                                          sorted_histogram, sorted_quantile)

MODEL = CameraModel(640, 480, 615.0, 615.0, 320.0, 240.0)
QS = (0.0, 0.01, 0.02, 0.05, 0.5, 0.98, 0.99, 1.0, 0.3141)


@pytest.mark.parametrize('dtype', [np.float32, np.float64])
def test_sorted_quantile_is_numpys_quantile(dtype):
    rng = np.random.default_rng(3)
    for n in (1, 2, 3, 20, 101, 1000, 4321):
        for ties in (False, True):
            x = (rng.normal(size=(n, 3)) * 2.0 + 4.0).astype(dtype)
            if ties:
                x = np.round(x, 1)
            s = np.sort(x.T, axis=1)
            for q in QS:
                want = np.quantile(x, q, axis=0)
                got = sorted_quantile(s, q)
                assert got.dtype == want.dtype and np.array_equal(got, want), (n, q)
                want1 = np.quantile(x[:, 1], q)
                got1 = sorted_quantile(s[1], q)
                assert type(got1) is type(want1) and got1 == want1, (n, q)
                assert quantile_1d(x[:, 2].copy(), q) == float(np.quantile(x[:, 2], q))
    with pytest.raises(ValueError):
        sorted_quantile(np.zeros(3), 1.5)


def test_sorted_histogram_is_numpys_histogram_also_on_the_edges():
    rng = np.random.default_rng(4)
    for dtype in (np.float64, np.float32):
        for trial in range(40):
            v = rng.normal(size=int(rng.integers(50, 3000))) * rng.uniform(0.05, 3.0)
            lo, hi = np.quantile(v, 0.01), np.quantile(v, 0.99)
            span = hi - lo
            bins = int(min(60, max(8, span / 0.02)))
            first, last = lo - 0.1 * span, hi + 0.1 * span
            e = np.linspace(first, last, bins + 1)
            # values right on, and one ulp beside, every edge
            v = np.concatenate([v, e, np.nextafter(e, np.inf), np.nextafter(e, -np.inf)])
            v = np.sort(v.astype(dtype))
            if dtype is np.float32:
                first, last = float(first), float(last)
            want, want_edges = np.histogram(v, bins=bins, range=(first, last))
            got, got_edges = sorted_histogram(v, bins, first, last)
            assert np.array_equal(got, want) and got.dtype == want.dtype
            assert np.array_equal(got_edges, want_edges) and got_edges.dtype == want_edges.dtype


def test_float32_crop_bounds_select_what_float64_bounds_select():
    rng = np.random.default_rng(5)
    for v in list(rng.normal(size=300) * 10.0) + [0.0, -0.0, 0.1, -0.5, 3.3, 1e-40]:
        f = np.float32(v)
        x = f + np.arange(-4, 5, dtype=np.float32) * np.spacing(f)
        x = np.concatenate([x, [np.nan, np.inf, -np.inf]]).astype(np.float32)
        assert np.array_equal(x >= np.float64(v), x >= _f32_at_least(v))
        assert np.array_equal(x <= np.float64(v), x <= _f32_at_most(v))


def _frame(noise=True, yaw=math.pi / 2, pos=(0.3, 0.0, 0.6)):
    from fm_planner_sim.camera import Imperfections, RGBDCamera
    boxes = [Box((0.0, 3.0, 0.5), (0.8, 0.8, 1.0)), Box((1.6, 4.5, 0.6), (0.6, 0.6, 1.2)),
             Box((-1.8, 2.2, 0.4), (0.5, 0.5, 0.8))]
    cam = RGBDCamera(boxes, Bounds(-4, 4, -2, 8, 0, 3),
                     imperfections=Imperfections.realsense() if noise else None, seed=2)
    q = quat_from_yaw(yaw)
    o, r = camera_in_map(pos, q, Mount())
    return cam.render(pos, q).depth, o, r


def test_edges_are_depth_jumps_above_the_threshold_at_the_larger_depth():
    pytest.importorskip('fm_planner_sim.camera')
    depth, o, r = _frame()
    cfg = DepthConfig()
    geom = FrameGeometry(depth, MODEL, o, r, cfg)
    d = np.nan_to_num(geom.depth, nan=0.0)
    red = 1.25 / cfg.median_ksize

    def thr(z):
        return np.float32(cfg.edge_rel) * z + np.float32(3.0 * red) * (
            np.float32(cfg.noise_base) + np.float32(cfg.noise_coeff) * z * z)
    dx = np.abs(d[:, 1:] - d[:, :-1]) > thr(np.maximum(d[:, 1:], d[:, :-1]))
    dy = np.abs(d[1:] - d[:-1]) > thr(np.maximum(d[1:], d[:-1]))
    want = np.zeros(d.shape, bool)
    want[:, 1:] |= dx
    want[:, :-1] |= dx
    want[1:] |= dy
    want[:-1] |= dy
    assert dx.any() and np.array_equal(geom.edges, want)
    assert np.shares_memory(geom.points, geom.xyz) and geom.points.shape == d.shape + (3,)


@pytest.mark.parametrize('roi', [None, Bounds(-3.5, 3.5, -1.5, 7.5, -0.5, 3.5)])
def test_lift_reuses_detect_work_only_for_its_own_mask_and_frame(roi):
    pytest.importorskip('fm_planner_sim.camera')
    cfg = DepthConfig(roi=roi)
    depth, o, r = _frame()
    geom = FrameGeometry(depth, MODEL, o, r, cfg)
    dets = DepthDetector(cfg).detect(geom)
    assert len(dets) >= 2
    # The same image from a camera 0.2 m to the side: the same pixels, other points.
    other = FrameGeometry(depth, MODEL, o + np.array([0.2, 0.0, 0.0]), r, cfg)
    for det in dets:
        assert not det.mask.flags.writeable  # lift() trusts the region behind it
        plain = Detection(det.bbox, det.confidence, mask=np.array(det.mask))
        est = lift(det, geom)
        assert est is not None and est == lift(plain, geom)
        assert lift(pickle.loads(pickle.dumps(det)), geom) == est  # pickled: mask only
        # Another frame: the mask is looked up there, not the region of this one.
        elsewhere = lift(det, other)
        assert elsewhere == lift(plain, other)
        assert np.allclose(np.subtract(elsewhere.box.center, est.box.center), [0.2, 0, 0],
                           atol=1e-3)
