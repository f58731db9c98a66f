"""Path follower: rate independence on a PX4-like point mass, replacement, edge cases."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

from fm_planner_core.geometry import path_length  # noqa: E402
from fm_planner_core.scenarios import load_scenario  # noqa: E402
from fm_planner_exec.follower import FollowerConfig, PathFollower  # noqa: E402
from pointmass import PointMass, fly  # noqa: E402

# Hand-made collision-free S1 detour (0.87 m surface clearance from both 1 m cubes).
S1_PATH = [(0.0, 6.0, 0.5), (1.4, -0.7, 0.5), (1.4, -6.7, 0.5), (0.0, -7.0, 0.5)]


def _hausdorff_xy(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a[::5, :2], b[::5, :2]
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


@pytest.fixture(scope='module')
def flights():
    cfg = FollowerConfig(cruise_speed=1.0, lookahead=1.0, goal_tolerance=0.3)
    out = {}
    for rate in (2, 20, 200):
        out[rate] = fly(lambda hold: PathFollower(S1_PATH, cfg, S1_PATH[0], 0.0, hold_time=hold),
                        S1_PATH[0], rate)
    return out


def test_every_rate_reaches_the_goal(flights):
    for rate, (_, ps, arrival) in flights.items():
        assert arrival is not None, f'{rate} Hz never reached the goal'
        assert np.linalg.norm(ps[-1] - np.array(S1_PATH[-1])) <= 0.3


def test_same_trajectory_at_2_20_200_hz(flights):
    ref_t, ref_p, ref_arrival = flights[20]
    for rate in (2, 200):
        _, ps, arrival = flights[rate]
        assert _hausdorff_xy(ps, ref_p) < 0.25, rate
        assert abs(arrival - ref_arrival) < 0.05 * ref_arrival + 0.5, (rate, arrival, ref_arrival)
        assert abs(path_length(ps) - path_length(ref_p)) < 0.3


def test_flown_trajectory_stays_clear_of_s1_obstacles(flights):
    checker = load_scenario('s1').problem(clearance=0.2).checker()   # vehicle radius only
    for rate, (_, ps, _) in flights.items():
        assert checker.path_clearance(ps[::10]) > 0.5, rate


def test_speed_is_cruise_on_straights(flights):
    ts, ps, _ = flights[20]
    v = np.linalg.norm(np.diff(ps, axis=0), axis=1) / np.diff(ts)
    assert 0.9 < np.percentile(v, 90) < 1.1
    assert v.max() < 1.25


def test_carrot_does_not_outrun_a_stuck_vehicle():
    cfg = FollowerConfig(cruise_speed=2.0, lookahead=0.8)
    f = PathFollower(S1_PATH, cfg, S1_PATH[0], 0.0)
    for k in range(1, 2000):      # 2000 updates at 1 kHz, vehicle never moves
        out = f.update(S1_PATH[0], k * 1e-3)
    assert out.carrot <= 0.8 + 1e-9
    assert math.dist(out.position, S1_PATH[0]) <= 0.8 + 1e-9
    assert out.progress == pytest.approx(0.0)
    assert not out.reached


def test_many_ticks_without_time_do_not_advance():
    f = PathFollower(S1_PATH, FollowerConfig(), S1_PATH[0], 5.0)
    for _ in range(1000):
        out = f.update(S1_PATH[0], 5.0)
    assert out.carrot == pytest.approx(0.0)


def test_progress_follows_measured_position():
    f = PathFollower(S1_PATH, FollowerConfig(), S1_PATH[0], 0.0)
    seg1 = math.dist(S1_PATH[0], S1_PATH[1])
    # The vehicle is carried along the path (no time passes): progress tracks it.
    f = PathFollower(S1_PATH, FollowerConfig(), (1.4, -0.7, 0.5), 0.0)
    for y in np.arange(-0.7, -6.7, -0.5):
        out = f.update((1.45, float(y), 0.5), 0.0)
        assert out.progress == pytest.approx(seg1 + (-0.7 - y), abs=1e-6)
        assert out.distance_to_goal == pytest.approx(f.length - out.progress)
        assert out.waypoint_index == 2
    # Projection searches only near the last progress: a far jump is not taken at once.
    f2 = PathFollower(S1_PATH, FollowerConfig(), S1_PATH[0], 0.0)
    out = f2.update((1.4, -5.0, 0.5), 0.1)
    assert out.progress < PathFollower.SEARCH_AHEAD + 1e-6


def test_replace_starts_from_projection_without_jump():
    cfg = FollowerConfig()
    pm = PointMass(S1_PATH[0])
    f = PathFollower(S1_PATH, cfg, S1_PATH[0], 0.0, hold_time=0.05)
    t, out = 0.0, None
    while t < 4.0:
        out = f.update(pm.p, t)
        for _ in range(10):
            pm.step(out.position, out.velocity, 0.005)
        t += 0.05
    before = out
    # Replanned path from the current position, bending the other way.
    new_path = [tuple(pm.p), (-1.4, -0.7, 0.5), (-1.4, -6.7, 0.5), (0.0, -7.0, 0.5)]
    f.replace(new_path, pm.p, t)
    after = f.update(pm.p, t + 0.05)
    assert after.progress == pytest.approx(0.0, abs=0.05)
    assert math.dist(after.position, pm.p) <= cfg.lookahead + 1e-9
    assert np.linalg.norm(np.subtract(after.velocity, before.velocity)) < 1.5
    # It then flies the new path to its goal.
    while t < 40.0 and not out.reached:
        out = f.update(pm.p, t)
        for _ in range(10):
            pm.step(out.position, out.velocity, 0.005)
        t += 0.05
    assert out.reached
    assert pm.p[0] < 0.3


def test_single_point_path_and_goal_tolerance():
    f = PathFollower([(1.0, 1.0, 1.0)], FollowerConfig(goal_tolerance=0.3), (1.0, 1.5, 1.0), 0.0)
    out = f.update((1.0, 1.5, 1.0), 0.1)
    assert out.position == pytest.approx((1.0, 1.0, 1.0))
    assert not out.reached
    out = f.update((1.0, 1.2, 1.0), 0.2)
    assert out.reached and out.distance_to_goal == 0.0


def test_duplicate_points_keep_original_indices():
    path = [(0, 0, 1), (0, 0, 1), (1, 0, 1), (2, 0, 1)]
    f = PathFollower(path, FollowerConfig(), (0.0, 0.0, 1.0), 0.0)
    assert f.length == pytest.approx(2.0)
    out = f.update((1.5, 0.0, 1.0), 0.1)
    assert out.waypoint_index == 3


def test_bad_inputs_are_rejected():
    with pytest.raises(ValueError):
        PathFollower([], FollowerConfig(), (0, 0, 0), 0.0)
    with pytest.raises(ValueError):
        PathFollower([(0, 0, math.nan)], FollowerConfig(), (0, 0, 0), 0.0)
    f = PathFollower(S1_PATH, FollowerConfig(), S1_PATH[0], 0.0)
    with pytest.raises(ValueError):
        f.update((math.nan, 0.0, 0.0), 1.0)
    with pytest.raises(ValueError):
        FollowerConfig(cruise_speed=3.0, max_speed=2.0)
    with pytest.raises(ValueError):
        FollowerConfig(lookahead=0.0)
    with pytest.raises(ValueError):
        FollowerConfig(yaw_mode='spin')


def test_yaw_faces_along_path_or_stays_fixed():
    f = PathFollower([(0, 0, 1), (0, -5, 1)], FollowerConfig(), (0, 0, 1), 0.0)
    assert f.update((0, 0, 1), 0.1).yaw == pytest.approx(-math.pi / 2)
    f = PathFollower([(0, 0, 1), (0, -5, 1)], FollowerConfig(yaw_mode='fixed'), (0, 0, 1), 0.0,
                     yaw=0.3)
    assert f.update((0, 0, 1), 0.1).yaw == pytest.approx(0.3)


def test_velocity_feedforward_can_be_disabled():
    f = PathFollower(S1_PATH, FollowerConfig(velocity_feedforward=False), S1_PATH[0], 0.0)
    out = f.update(S1_PATH[0], 0.5)
    assert out.velocity == (0.0, 0.0, 0.0)


def test_goal_needs_low_speed_when_velocity_is_known():
    f = PathFollower([(0, 0, 1), (1, 0, 1)], FollowerConfig(settle_speed=0.25), (0, 0, 1), 0.0)
    for k in range(1, 200):
        f.update((0.9, 0.0, 1.0), 0.05 * k)       # carrot reaches the goal meanwhile
    assert not f.update((0.95, 0.0, 1.0), 11.0, velocity=(0.6, 0.0, 0.0)).reached
    assert f.update((0.95, 0.0, 1.0), 11.1, velocity=(0.1, 0.0, 0.0)).reached


def test_corner_speed_follows_turn_angle():
    cfg = FollowerConfig(cruise_speed=1.0, corner_tolerance=0.1, response_time=0.5,
                         min_corner_speed=0.2)
    # Straight through (collinear interpolation points): no slowdown.
    f = PathFollower([(0, 0, 1), (0, 1, 1), (0, 2, 1), (0, 9, 1)], cfg, (0, 0, 1), 0.0)
    assert f._vertex_speed[1] == pytest.approx(1.0) and f._vertex_speed[2] == pytest.approx(1.0)
    # 90 degrees: 0.1 / 0.5 = 0.2 m/s; 20 degrees: 0.1 / (0.5 sin 20) = 0.58 m/s.
    f = PathFollower([(0, 0, 1), (0, 3, 1), (3, 3, 1), (3 + 3 * math.cos(math.radians(20)),
                      3 + 3 * math.sin(math.radians(20)), 1)], cfg, (0, 0, 1), 0.0)
    assert f._vertex_speed[1] == pytest.approx(0.2)
    assert f._vertex_speed[2] == pytest.approx(0.1 / (0.5 * math.sin(math.radians(20))))
    assert f.speed_limit(2.9) < 0.5          # braking for the corner ahead


def test_projection_and_geometry_match_the_vectorised_definition():
    """The per-tick geometry in plain floats gives numpy's vectorised answers to the bit:
    the closest point within the search window, the point and direction at an arc
    length, the remaining path."""
    rng = np.random.default_rng(5)
    for _ in range(40):
        path = np.cumsum(rng.normal(size=(int(rng.integers(2, 8)), 3)), axis=0)
        fol = PathFollower(path, FollowerConfig(), path[0], 0.0)
        for _ in range(20):
            p = path[int(rng.integers(len(path)))] + rng.normal(size=3)
            lo, hi = float(rng.uniform(-1.0, fol.length - 0.1)), float(rng.uniform(0, 12))
            lo, hi = (-math.inf, math.inf) if hi > 10.0 else (lo, lo + hi)
            # The definition: clamp the projection onto every segment in the window.
            i0 = max(0, int(np.searchsorted(fol.s, lo, side='right')) - 1)
            i1 = max(min(len(fol._seg_len), int(np.searchsorted(fol.s, hi))), i0 + 1)
            a, d, s0, n = (fol.points[i0:i1], fol._seg_dir[i0:i1], fol.s[i0:i1],
                           fol._seg_len[i0:i1])
            t_lo = np.clip(lo - s0, 0.0, n)
            t = np.clip(np.einsum('ij,ij->i', p - a, d), t_lo, np.clip(hi - s0, t_lo, n))
            k = int(np.argmin(np.linalg.norm(a + d * t[:, None] - p, axis=1)))
            assert fol.project(p, lo, hi) == float(s0[k] + t[k])
            s = float(rng.uniform(-0.5, fol.length + 0.5))
            i = int(np.clip(np.searchsorted(fol.s, min(max(s, 0.0), fol.length), side='right')
                            - 1, 0, len(fol._seg_len) - 1))
            sc = min(max(s, 0.0), fol.length)
            assert np.array_equal(fol.point_at(s), fol.points[i] + fol._seg_dir[i] * (sc - fol.s[i]))
            assert np.array_equal(fol.tangent_at(s), fol._seg_dir[i])
        fol._progress = float(rng.uniform(0.0, fol.length))
        j = int(np.searchsorted(fol.s, fol._progress, side='right'))
        assert np.array_equal(fol.remaining(),
                              np.vstack([fol.point_at(fol._progress)[None], fol.points[j:]]))
