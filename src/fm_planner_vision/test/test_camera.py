"""The synthetic RGB-D camera (fm_planner_sim.camera): geometry, outputs, imperfections."""

import math

import numpy as np
import pytest

from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.geometry import Bounds, Box

camera = pytest.importorskip('fm_planner_sim.camera')

NORTH = quat_from_yaw(math.pi / 2)  # facing +y


def test_box_at_known_range_appears_at_the_right_pixels_and_depth():
    # Optical centre at (0, 0.1, 0.5); the cube's near face is at y = 3.1: 3.0 m depth.
    box = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b')
    cam = camera.RGBDCamera([box], room=None)
    f = cam.render((0.0, 0.0, 0.5), NORTH)
    assert f.color.shape == (480, 640, 3) and f.color.dtype == np.uint8
    assert f.depth.shape == (480, 640) and f.depth.dtype == np.float32
    # the face spans u = 320 +- 615 * 0.5 / 3 = 217.5 .. 422.5, v the same around 240
    assert f.depth[240, 320] == pytest.approx(3.0, abs=1e-4)
    assert f.depth[240, 219] == pytest.approx(3.0, abs=1e-4)
    assert f.depth[240, 421] == pytest.approx(3.0, abs=1e-4)
    assert f.surface[240, 216] != 0 and f.surface[240, 424] != 0
    assert f.surface[139, 320] == 0 and f.surface[136, 320] != 0  # top edge v = 137.5
    assert f.visible == {'b': int(np.count_nonzero(f.surface == 0))}
    # below the box: floor; depth there = z-depth of the floor point
    v = 470
    assert f.surface[v, 100] == camera.FLOOR
    assert f.depth[v, 100] == pytest.approx(0.5 * 615.0 / (v - 240), rel=1e-4)
    # above the horizon with no room: no data
    assert np.isnan(f.depth[10, 10])
    d16 = f.depth_16uc1()
    assert d16.dtype == np.uint16 and d16[240, 320] == 3000 and d16[10, 10] == 0
    assert cam.box_fully_in_view(box, f.camera_position, f.camera_rotation)


def test_room_walls_floor_and_occlusion():
    near = Box((0.0, 3.0, 0.5), (1.0, 1.0, 1.0), id='near')
    far = Box((0.0, 6.0, 0.5), (1.0, 1.0, 1.0), id='far')  # hidden behind 'near'
    room = Bounds(-3, 3, -2, 8, 0, 3)
    f = camera.RGBDCamera([near, far], room=room).render((0.0, 0.0, 0.5), NORTH)
    assert 'far' not in f.visible and f.visible['near'] > 0
    assert f.surface[150, 500] == camera.WALL  # the far wall at y = 8, beside the box
    assert f.depth[150, 500] == pytest.approx(7.9, abs=1e-3)
    assert f.surface[20, 320] == camera.CEILING
    assert np.all(np.isfinite(f.depth))  # inside a room every ray hits something


def test_range_limits_and_seeded_imperfections():
    box = Box((0.0, 12.0, 0.5), (1.0, 1.0, 1.0), id='b')
    f = camera.RGBDCamera([box], None, imperfections=camera.Imperfections(max_range=10.0)
                          ).render((0, 0, 0.5), NORTH)
    assert np.all(np.isnan(f.depth[f.surface == 0]))  # 11.9 m > 10 m: no data
    imp = camera.Imperfections.realsense()
    near = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b')
    a = camera.RGBDCamera([near], None, imperfections=imp, seed=7).render((0, 0, 0.5), NORTH)
    b = camera.RGBDCamera([near], None, imperfections=imp, seed=7).render((0, 0, 0.5), NORTH)
    assert np.array_equal(a.depth, b.depth, equal_nan=True)
    assert np.array_equal(a.color, b.color)
    face = a.depth[190:290, 270:370]
    err = face[np.isfinite(face)] - 3.0
    sigma = 0.002 + 0.005 * 9.0
    assert abs(err.std() - sigma) < 0.2 * sigma and abs(err.mean()) < 0.01
    # holes along the box edge, not in the middle of the face
    edge_holes = np.isnan(a.depth[190:290, 215:221]).mean()
    assert edge_holes > 0.2 and np.isnan(face).mean() < 0.05
    with pytest.raises(ValueError):
        camera.Imperfections(min_range=5.0, max_range=1.0)
