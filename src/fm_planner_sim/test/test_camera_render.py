"""The RGB-D renderer's geometry against closed forms, and its frames' independence (pure)."""

import math

import numpy as np
import pytest

from fm_planner_core.frames import quat_from_euler, quat_from_yaw
from fm_planner_core.geometry import Bounds, Box
from fm_planner_sim import camera

NORTH = quat_from_yaw(math.pi / 2)  # facing +y


def test_looking_straight_down_sees_the_floor_tiles_at_the_height():
    # Pitch +90 deg: the optical axis points down, so every pixel's z-depth is the height
    # of the optical centre (the mount's 0.1 m forward is now down).
    cam = camera.RGBDCamera(room=None)
    f = cam.render((0.3, -0.2, 1.7), quat_from_euler(0.0, math.pi / 2, 0.4))
    assert f.camera_position[2] == pytest.approx(1.6)
    assert np.all(f.surface == camera.FLOOR)
    np.testing.assert_allclose(f.depth, 1.6, rtol=1e-5)
    # floor point of each pixel, then its 0.5 m tile: dark (95, 95, 90) or light
    k = cam.intrinsics
    v, u = np.mgrid[0:k.height, 0:k.width]
    rays = np.stack([(u - k.cx) / k.fx, (v - k.cy) / k.fy, np.ones(u.shape)], axis=-1)
    p = f.camera_position + 1.6 * rays @ f.camera_rotation.T
    cells = np.floor(2.0 * p[..., :2])
    clear = np.all(np.abs(2.0 * p[..., :2] - np.rint(2.0 * p[..., :2])) > 0.02, axis=-1)
    light = (cells.sum(axis=-1) % 2 == 1) & clear
    dark = (cells.sum(axis=-1) % 2 == 0) & clear
    assert light.sum() > 10000 and dark.sum() > 10000  # several tiles in view
    assert np.all(f.color[light] == (130, 130, 123))
    assert np.all(f.color[dark] == (95, 95, 90))


def test_many_boxes_keep_their_index_colour_and_depth():
    # 50 boxes (colour codes beyond 8 bit); only box 45 is in front of the camera.
    boxes = [Box((10.0 + 2 * i, -20.0, 0.5), (0.5, 0.5, 0.5), id=f'b{i}') for i in range(50)]
    boxes[45] = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b45')
    f = camera.RGBDCamera(boxes, room=None).render((0.0, 0.0, 0.5), NORTH)
    assert f.surface[240, 320] == 45
    assert f.depth[240, 320] == pytest.approx(3.0, abs=1e-4)  # near face y = 3.1
    assert f.visible == {'b45': int(np.count_nonzero(f.surface == 45))}
    assert f.visible['b45'] > 200 * 200
    # its -y face: palette colour 45 % 8 with that face's shade
    rgb = (np.array([30, 190, 190], np.float32) * np.float32(0.60)).astype(np.uint8)
    assert np.all(f.color[240, 320] == rgb)


def test_origin_a_hair_inside_a_wall_still_sees_the_room():
    room = Bounds(-3.0, 3.0, -2.0, 8.0, 0.0, 3.0)
    cam = camera.RGBDCamera(room=room)
    # base_link 0.1 m outside the +x wall, facing -x: the optical centre is 0.5 mm inside
    f = cam.render((3.0995, 1.0, 1.5), quat_from_yaw(math.pi))
    assert f.camera_position[0] == pytest.approx(2.9995)
    assert np.all(np.isfinite(f.depth))
    assert f.surface[240, 320] == camera.WALL
    assert f.depth[240, 320] == pytest.approx(5.9995, abs=1e-4)
    assert f.surface[470, 320] == camera.FLOOR and f.surface[10, 320] == camera.CEILING


def test_frames_do_not_share_memory():
    box = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b')
    cam = camera.RGBDCamera([box], room=Bounds(-3, 3, -2, 8, 0, 3),
                            imperfections=camera.Imperfections.realsense(), seed=3)
    a = cam.render((0.0, 0.0, 0.5), NORTH)
    kept = (a.color.copy(), a.depth.copy(), a.surface.copy())
    b = cam.render((1.0, 2.0, 1.0), quat_from_euler(0.2, 0.3, -1.0))
    for x, y, k in zip((a.color, a.depth, a.surface), (b.color, b.depth, b.surface), kept):
        assert not np.shares_memory(x, y)
        assert np.array_equal(x, k, equal_nan=x.dtype.kind == 'f')


def test_a_render_without_colour_draws_the_same_noise():
    """``render(color=False)`` (a depth-only reader): no colour image, and depth, surfaces
    and the frames after it are those of a camera that renders colour (the same draws)."""
    box = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b')
    cams = [camera.RGBDCamera([box], room=Bounds(-3, 3, -2, 8, 0, 3),
                              imperfections=camera.Imperfections.realsense(), seed=5)
            for _ in range(2)]
    poses = [((0.0, 0.0, 0.5), NORTH), ((0.2, 0.5, 0.8), quat_from_euler(0.1, 0.0, 1.4)),
             ((0.0, 1.0, 0.5), NORTH)]
    for k, (p, q) in enumerate(poses):
        a = cams[0].render(p, q)
        b = cams[1].render(p, q, color=k != 1)
        assert (b.color is None) == (k == 1) and a.color is not None
        assert np.array_equal(a.depth, b.depth, equal_nan=True)
        assert np.array_equal(a.surface, b.surface) and a.visible == b.visible
        if b.color is not None:
            assert np.array_equal(a.color, b.color)
    assert np.isnan(a.depth).any()        # the noise is on: the test compares draws


def test_a_stamped_frame_has_the_same_noise_however_many_frames_came_before():
    """``render(stamp_ns=...)``: a frame's noise depends on the seed and its stamp only,
    so a lockstep camera's frame looks the same whether 0 or 30 frames were rendered
    before it (while the detector was still starting); another stamp, other noise."""
    box = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b')
    cams = [camera.RGBDCamera([box], room=Bounds(-3, 3, -2, 8, 0, 3),
                              imperfections=camera.Imperfections.realsense(), seed=5)
            for _ in range(2)]
    for k in range(30):
        cams[1].render((0.0, 0.0, 0.5), NORTH, stamp_ns=k * 66_666_667)
    a = cams[0].render((0.0, 0.0, 0.5), NORTH, stamp_ns=2_000_000_000)
    b = cams[1].render((0.0, 0.0, 0.5), NORTH, stamp_ns=2_000_000_000)
    assert np.array_equal(a.depth, b.depth, equal_nan=True)
    assert np.array_equal(a.color, b.color)
    c = cams[1].render((0.0, 0.0, 0.5), NORTH, stamp_ns=2_066_666_667)
    assert not np.array_equal(a.depth, c.depth, equal_nan=True)
    assert np.isnan(a.depth).any()        # the noise is on: the test compares draws
