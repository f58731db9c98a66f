import numpy as np
import pytest

from fm_planner_core.geometry import Box
from fm_planner_vision.sync import ApproximateSync
from fm_planner_vision.tracking import Tracker, TrackerConfig


def test_sync_matches_within_slop_and_uses_each_message_once():
    got = []
    s = ApproximateSync(3, slop=0.01, callback=lambda *m: got.append(m))
    s.add(0, 1.000, 'c1')
    s.add(1, 1.004, 'd1')
    assert not got
    s.add(2, 1.002, 'i1')
    assert got == [('c1', 'd1', 'i1')]
    # a set that can't match (depth 50 ms late) is not emitted
    s.add(0, 2.000, 'c2')
    s.add(2, 2.000, 'i2')
    s.add(1, 2.050, 'd2')
    assert len(got) == 1
    # the next frame matches; then a straggler older than it is dropped
    s.add(0, 2.050, 'c3')
    s.add(2, 2.051, 'i3')
    assert got[-1] == ('c3', 'd2', 'i3')
    assert s.add(1, 2.000, 'late') is None and s.dropped_late == 1
    # out-of-order arrivals inside one stream still match
    s.add(1, 3.01, 'd5'); s.add(1, 3.00, 'd4')  # noqa: E702
    s.add(0, 3.00, 'c4')
    assert s.add(2, 3.00, 'i4') == ('c4', 'd4', 'i4')


def test_sync_recovers_from_clock_jump_back():
    s = ApproximateSync(2, slop=0.0)
    assert s.add(0, 100.0, 'a') is None and s.add(1, 100.0, 'b') == ('a', 'b')
    assert s.add(0, 1.0, 'a') is None  # sim restarted: start over
    assert s.add(1, 1.0, 'b') == ('a', 'b')
    with pytest.raises(ValueError):
        s.add(0, float('nan'), 'x')
    with pytest.raises(ValueError):
        ApproximateSync(2, slop=-1)


def box(x, y, size=1.0, label='obstacle'):
    return Box((x, y, 0.5), (size, size, 1.0), label=label)


def test_tracker_confirms_after_k_frames_with_stable_id():
    t = Tracker(TrackerConfig(confirm_frames=3, max_misses=2, gate=0.5, smoothing=0.3))
    assert t.update([box(0, 3)]) == []
    assert t.update([box(0.04, 3.02)]) == []
    out = t.update([box(-0.02, 2.98)])
    assert [b.id for b in out] == ['v1']
    assert np.allclose(out[0].center[:2], [0.0067, 3.0], atol=0.01)
    assert t.update([box(0.0, 3.0)])[0].id == 'v1'


def test_tracker_follows_a_moving_obstacle_and_adds_a_new_one():
    t = Tracker(TrackerConfig(confirm_frames=2, max_misses=3, gate=0.5, smoothing=0.5))
    for i in range(10):
        out = t.update([box(0.1 * i, 3.0)] + ([box(2.0, 5.0)] if i >= 5 else []))
    ids = {b.id: b for b in out}
    assert set(ids) == {'v1', 'v2'}
    assert abs(ids['v1'].center[0] - 0.9) < 0.15  # lags a little behind 0.9 (smoothing)
    assert np.allclose(ids['v2'].center[:2], [2.0, 5.0])


def test_tracker_drops_after_m_expected_misses_only():
    t = Tracker(TrackerConfig(confirm_frames=1, max_misses=3, gate=0.5))
    t.update([box(0, 3)])
    # out of view (not expected): kept however long
    for _ in range(10):
        assert len(t.update([], expected=lambda tr: False)) == 1
    # in view but unseen: dropped on the third miss
    assert len(t.update([], expected=lambda tr: True)) == 1
    assert len(t.update([], expected=lambda tr: True)) == 1
    assert t.update([], expected=lambda tr: True) == []
    # a new obstacle never reuses an old id
    assert t.update([box(0, 3)])[0].id == 'v2'


def test_tracker_unconfirmed_noise_dies_and_labels_must_agree():
    t = Tracker(TrackerConfig(confirm_frames=3, max_misses=5, gate=0.5))
    t.update([box(0, 3)])
    t.update([])
    t.update([])
    assert t.tracks == []  # a one-frame blip does not linger
    t = Tracker(TrackerConfig(confirm_frames=1, gate=0.5))
    t.update([box(0, 3, label='chair')])
    out = t.update([box(0.1, 3, label='person')])
    assert sorted(b.label for b in out) == ['chair', 'person']
    with pytest.raises(ValueError):
        TrackerConfig(smoothing=0.0)


def test_partial_views_grow_a_track_and_never_shrink_a_whole_one():
    trk = Tracker(TrackerConfig(confirm_frames=2))
    # two partial views of a 0.5 m box at x = 0: its left half, then its right half
    left = Box((-0.125, 5.0, 0.6), (0.25, 0.5, 1.2))
    right = Box((0.125, 5.0, 0.6), (0.25, 0.5, 1.2))
    trk.update([left], partial=[True])
    (b,) = trk.update([right], partial=[True])
    assert b.center[0] == pytest.approx(0.0) and b.size[0] == pytest.approx(0.5)
    # a whole view replaces the united geometry...
    whole = Box((0.02, 5.0, 0.6), (0.48, 0.5, 1.2))
    (b,) = trk.update([whole], partial=[False])
    assert b.center[0] == pytest.approx(0.02) and b.size[0] == pytest.approx(0.48)
    # ... and later partial views only keep the track alive
    for _ in range(3):
        (b,) = trk.update([left], partial=[True])
    assert b.size[0] == pytest.approx(0.48) and b.id == 'v1'
    with pytest.raises(ValueError):
        trk.update([left, right], partial=[True])


def test_a_partial_sliver_touching_a_whole_track_is_absorbed():
    trk = Tracker(TrackerConfig(confirm_frames=1))
    whole = Box((-2.5, -3.5, 0.5), (1.0, 1.0, 1.0))
    trk.update([whole])
    sliver = Box((-1.97, -4.0, 0.5), (0.12, 0.12, 1.0))   # its edge, cut by the border
    boxes = trk.update([whole, sliver], partial=[False, True])
    assert len(boxes) == 1 and boxes[0].center == pytest.approx(whole.center)
    # a partial track far from any whole one stays (it is another obstacle)
    far = Box((1.0, 2.0, 0.5), (0.2, 0.5, 1.0))
    boxes = trk.update([whole, far], partial=[False, True])
    assert len(boxes) == 2
