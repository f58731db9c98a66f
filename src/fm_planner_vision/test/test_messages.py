"""Message decoding of the node (no DDS): encodings, row padding, endianness, sizes."""

import numpy as np
import pytest

pytest.importorskip('rclpy')
from sensor_msgs.msg import Image  # noqa: E402

from fm_planner_vision.detector_node import image_to_array  # noqa: E402
from fm_planner_vision.projection import FrameError  # noqa: E402


def make(arr, enc, pad=0, big=False):
    m = Image()
    m.height, m.width = arr.shape[:2]
    a = arr.astype(arr.dtype.newbyteorder('>' if big else '<'))
    rows = a.reshape(m.height, -1).view(np.uint8)
    rows = np.hstack([rows, np.zeros((m.height, pad), np.uint8)])
    m.encoding, m.step, m.is_bigendian = enc, rows.shape[1], int(big)
    m.data = rows.tobytes()
    return m


def test_depth_16uc1_with_row_padding_and_big_endian():
    d = np.arange(12, dtype=np.uint16).reshape(3, 4) * 1000
    assert np.array_equal(image_to_array(make(d, '16UC1', pad=8)), d)
    assert np.array_equal(image_to_array(make(d, '16UC1', big=True)), d)
    f = np.linspace(0, 5, 12, dtype=np.float32).reshape(3, 4)
    assert np.array_equal(image_to_array(make(f, '32FC1', pad=4)), f)


def test_colour_rgb_and_bgr():
    rgb = np.random.default_rng(0).integers(0, 255, (2, 3, 3), dtype=np.uint8)
    assert np.array_equal(image_to_array(make(rgb, 'rgb8', pad=3)), rgb)
    assert np.array_equal(image_to_array(make(rgb[:, :, ::-1].copy(), 'bgr8')), rgb)


def test_truncated_or_unknown_images_raise():
    d = np.zeros((4, 4), np.uint16)
    m = make(d, '16UC1')
    m.data = m.data[:10]
    with pytest.raises(FrameError):
        image_to_array(m)
    with pytest.raises(FrameError):
        image_to_array(make(d, 'yuv422'))
