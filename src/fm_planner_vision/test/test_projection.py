import math

import numpy as np
import pytest

from fm_planner_core.frames import quat_from_yaw
from fm_planner_vision.projection import (CameraModel, FrameError, Mount, PoseBuffer,
                                          PoseLookupError, box_from_points, camera_in_map,
                                          depth_to_meters)

CAM = CameraModel(640, 480, 600.0, 500.0, 320.0, 240.0)


def test_backproject_hand_computed_pixels():
    # (u, v, z) -> x = (u - cx) z / fx, y = (v - cy) z / fy
    p = CAM.backproject([320, 380, 20], [240, 140, 490], [2.0, 3.0, 1.5])
    assert np.allclose(p[0], [0.0, 0.0, 2.0])
    assert np.allclose(p[1], [60 * 3.0 / 600, -100 * 3.0 / 500, 3.0])
    assert np.allclose(p[2], [-300 * 1.5 / 600, 250 * 1.5 / 500, 1.5])
    u, v, z = CAM.project(p)
    assert np.allclose(u, [320, 380, 20]) and np.allclose(v, [240, 140, 490])


def test_optical_to_map_level_mount_facing_north():
    # Vehicle at (1, 2, 0.5) yawed +90 deg (facing +y, north); camera 0.1 m ahead.
    origin, r = camera_in_map((1.0, 2.0, 0.5), quat_from_yaw(math.pi / 2), Mount())
    assert np.allclose(origin, [1.0, 2.1, 0.5])
    # optical z (forward) -> +y, optical x (right) -> +x (east), optical y (down) -> -z
    assert np.allclose(r @ [0, 0, 1], [0, 1, 0], atol=1e-12)
    assert np.allclose(r @ [1, 0, 0], [1, 0, 0], atol=1e-12)
    assert np.allclose(r @ [0, 1, 0], [0, 0, -1], atol=1e-12)
    # the centre pixel at 2 m depth is 2 m ahead of the camera
    p = r @ CAM.backproject(320, 240, 2.0) + origin
    assert np.allclose(p, [1.0, 4.1, 0.5])


def test_pitched_mount_looks_down():
    _, r = camera_in_map((0, 0, 1), (1, 0, 0, 0), Mount(rpy=(0.0, math.radians(30), 0.0)))
    fwd = r @ [0, 0, 1]
    assert np.allclose(fwd, [math.cos(math.radians(30)), 0, -math.sin(math.radians(30))])


def test_pose_buffer_interpolates_and_rejects():
    b = PoseBuffer(length=1.0, tolerance=0.05)
    with pytest.raises(PoseLookupError) as e:
        b.lookup(0.0)
    assert e.value.code is PoseLookupError.Code.EMPTY
    b.add(10.0, (0, 0, 0), quat_from_yaw(0.0))
    b.add(10.2, (2, 0, 0), quat_from_yaw(1.0))
    p, q = b.lookup(10.05)
    assert np.allclose(p, [0.5, 0, 0])
    assert math.isclose(math.atan2(2 * q[0] * q[3], 1 - 2 * q[3] ** 2), 0.25, abs_tol=1e-9)
    assert np.allclose(b.lookup(10.22)[0], [2, 0, 0])  # within tolerance past the end
    with pytest.raises(PoseLookupError) as e:
        b.lookup(10.4)
    assert e.value.code is PoseLookupError.Code.TOO_NEW
    with pytest.raises(PoseLookupError) as e:
        b.lookup(9.0)
    assert e.value.code is PoseLookupError.Code.TOO_OLD
    b.add(12.0, (5, 0, 0), (1, 0, 0, 0))  # old entries fall out of the 1 s window
    assert len(b) == 1
    for bad in [((math.nan, 0, 0), (1, 0, 0, 0)), ((0, 0, 0), (0, 0, 0, 0))]:
        with pytest.raises(ValueError):
            b.add(12.1, *bad)


def test_depth_to_meters_encodings():
    raw = np.array([[0, 1000], [2500, 65535]], dtype=np.uint16)
    d = depth_to_meters(raw, '16UC1', 0.001)
    assert math.isnan(d[0, 0]) and d[0, 1] == 1.0 and d[1, 0] == 2.5
    f = np.array([[0.0, np.inf], [np.nan, 1.5]], dtype=np.float32)
    d = depth_to_meters(f, '32FC1')
    assert np.isnan(d).sum() == 3 and d[1, 1] == 1.5
    with pytest.raises(FrameError):
        depth_to_meters(raw, 'rgb8')
    with pytest.raises(FrameError):
        CameraModel(640, 480, math.nan, 1, 1, 1)


def test_box_from_front_face_assumes_square_footprint():
    # Camera at y = 0 looking +y at a 1 m cube whose near face is y = 3: only that
    # face is seen; the box is extended away from the camera.
    xs, zs = np.meshgrid(np.linspace(-0.5, 0.5, 41), np.linspace(0.1, 1.0, 37))
    pts = np.stack([xs.ravel(), np.full(xs.size, 3.0), zs.ravel()], axis=1)
    box = box_from_points(pts, np.array([0.0, 0.0, 0.5]), quantile=0.0)
    assert np.allclose(box.center, [0.0, 3.5, 0.5], atol=1e-6)
    assert np.allclose(box.size, [1.0, 1.0, 1.0], atol=1e-6)


def test_pose_buffer_is_thread_safe_under_concurrent_add_and_lookup():
    """The detector node adds poses (pose group) while frames look them up (image
    group). Unlocked, the three parallel lists are seen half-updated: IndexError, or a
    position paired with another pose's orientation. Every pose here has x = t and a
    yaw of 0.1 t, so any lookup, interpolated or clamped, must return yaw = 0.1 x."""
    import itertools
    import threading
    b = PoseBuffer(length=0.05, tolerance=10.0)
    errors = []
    stop = threading.Event()
    latest = [0.0]
    ticks = itertools.count(1)        # one clock for all writers (next() is atomic)

    def writer():
        try:
            while not stop.is_set():
                t = next(ticks) * 1e-4
                y = 0.1 * t
                b.add(t, (t, 0.0, 0.0), (math.cos(y / 2), 0.0, 0.0, math.sin(y / 2)))
                latest[0] = t
        except Exception as e:  # noqa: BLE001 - the test is that nothing raises
            errors.append(e)

    def reader():
        try:
            for i in range(20000):
                try:
                    p, q = b.lookup(latest[0] - 0.002 * (i % 5))
                except PoseLookupError:
                    continue
                yaw = 2.0 * math.atan2(q[3], q[0])
                assert abs(yaw - 0.1 * p[0]) < 1e-6, (p, yaw)
        except Exception as e:  # noqa: BLE001
            errors.append(e)

    ws = [threading.Thread(target=writer) for _ in range(4)]
    rs = [threading.Thread(target=reader) for _ in range(4)]
    for th in ws + rs:
        th.start()
    for th in rs:
        th.join()
    stop.set()
    for th in ws:
        th.join()
    assert not errors, errors[:3]
    assert len(b._t) == len(b._p) == len(b._q)     # consistent after the storm
    assert b._t == sorted(b._t)
