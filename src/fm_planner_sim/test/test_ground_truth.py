"""Pure tests of the ground-truth judge."""

import math

import pytest

from fm_planner_core.geometry import Bounds, Box
from fm_planner_core.scenarios import load_scenario
from fm_planner_sim.ground_truth import GroundTruth, Outcome

BOX = Box((0.0, 0.0, 0.5), (1.0, 1.0, 1.0), id='o1')


def fly_line(gt, a, b, t0=0.0, speed=1.0, dt=0.01):
    n = max(1, int(math.dist(a, b) / (speed * dt)))
    events = []
    for k in range(n + 1):
        p = tuple(a[i] + (b[i] - a[i]) * k / n for i in range(3))
        r = gt.update(t0 + k * dt, p)
        if r is not None:
            events.append(r)
    return events


def test_collision_uses_vehicle_radius():
    gt = GroundTruth([BOX], goal=None, vehicle_radius=0.2)
    # Passing 0.25 m from the face: clear, min clearance 0.05 m.
    assert fly_line(gt, (0.75, -3, 0.5), (0.75, 0.0, 0.5)) == []
    assert gt.report.min_clearance == pytest.approx(0.05, abs=1e-6)
    # 0.15 m from the face: the 0.2 m body touches it.
    gt = GroundTruth([BOX], goal=None, vehicle_radius=0.2)
    ev = fly_line(gt, (0.65, -3, 0.5), (0.65, 3.0, 0.5))
    assert len(ev) == 1 and ev[0].result == Outcome.COLLISION and ev[0].obstacle_id == 'o1'
    assert 'COLLISION with o1' in ev[0].log_line()
    assert gt.report.result == Outcome.COLLISION          # final


def test_arrival_length_and_elapsed():
    gt = GroundTruth([BOX], goal=(3.0, 4.0, 0.5), arrival_tolerance=0.3)
    gt.update(0.0, (0.0, 4.0, 0.0))                      # on the ground: not airborne
    assert gt.report.result == Outcome.IN_PROGRESS and gt.takeoff_time is None
    ev = fly_line(gt, (0.0, 4.0, 0.5), (3.0, 4.0, 0.5), t0=1.0, speed=1.0)
    assert [e.result for e in ev] == [Outcome.ARRIVED]
    r = ev[0]
    assert r.path_length == pytest.approx(2.7, abs=0.02)
    assert r.elapsed == pytest.approx(2.7, abs=0.02)
    assert r.min_clearance == pytest.approx(4.0 - 0.5 - 0.2, abs=1e-6)   # at x = 0
    assert gt.report is r                                 # frozen at arrival
    # A collision afterwards still overrides the arrival.
    ev = fly_line(gt, (3.0, 4.0, 0.5), (0.0, 0.0, 0.5), t0=5.0)
    assert ev and ev[-1].result == Outcome.COLLISION


def test_arrival_xyz_mode_needs_altitude():
    gt = GroundTruth([], goal=(0.0, 0.0, 1.0), arrival_mode='xyz', arrival_tolerance=0.3)
    assert fly_line(gt, (-2.0, 0.0, 0.2), (0.0, 0.0, 0.2)) == []   # 0.8 m below
    ev = fly_line(gt, (0.0, 0.0, 0.2), (0.0, 0.0, 1.0))
    assert ev and ev[0].result == Outcome.ARRIVED


def test_leaving_bounds_is_a_collision():
    gt = GroundTruth([], goal=None, bounds=Bounds(), bounds_are_walls=True)
    ev = fly_line(gt, (0.0, 0.0, 1.0), (3.5, 0.0, 1.0))
    assert ev and ev[0].result == Outcome.COLLISION and 'workspace' in ev[0].detail
    gt = GroundTruth([], goal=None, bounds=Bounds(), bounds_are_walls=False)
    assert fly_line(gt, (0.0, 0.0, 1.0), (3.5, 0.0, 1.0)) == []


def test_timeout():
    gt = GroundTruth([], goal=(10.0, 0.0, 0.5), timeout=2.0)
    ev = fly_line(gt, (0.0, 0.0, 0.5), (5.0, 0.0, 0.5), speed=1.0)
    assert [e.result for e in ev] == [Outcome.TIMEOUT]
    assert ev[0].elapsed == pytest.approx(2.0, abs=0.02)


def test_scenario_start_is_clear():
    s = load_scenario('s1')
    gt = GroundTruth(s.obstacles, s.goal, s.bounds)
    assert gt.update(0.0, (s.start[0], s.start[1], 0.0)) is None


def test_bad_arguments():
    with pytest.raises(ValueError):
        GroundTruth([], vehicle_radius=-1)
    with pytest.raises(ValueError):
        GroundTruth([], arrival_tolerance=0.0)
    with pytest.raises(ValueError):
        GroundTruth([], arrival_mode='z')


def test_from_config_takes_every_key_of_the_simulators_section_and_the_overrides():
    from fm_planner_sim.vehicle import DEFAULTS, default_config_path, load_config
    # Every key the simulator's config has reaches the judge (none silently ignored).
    assert set(DEFAULTS['ground_truth']) == set(GroundTruth.CONFIG_KEYS)
    s = load_scenario('s2')
    section = {'vehicle_radius': 0.25, 'arrival_tolerance': 0.4, 'arrival_mode': 'xyz',
               'bounds_are_walls': False, 'bounds_tolerance': 0.2, 'timeout': 30.0}
    gt = GroundTruth.from_config(section, s)
    assert (gt.obstacles, gt.goal, gt.bounds) == (tuple(s.obstacles), tuple(s.goal), s.bounds)
    assert (gt.radius, gt.tol, gt.mode, gt.walls, gt.bounds_tol, gt.timeout) == \
        (0.25, 0.4, 'xyz', False, 0.2, 30.0)
    low = Bounds(zmin=-0.6)
    gt = GroundTruth.from_config(load_config(default_config_path())['ground_truth'], s,
                                 bounds=low, arrival_tolerance=0.5)
    assert gt.bounds == low and gt.tol == 0.5 and gt.radius == 0.2 and gt.walls


def test_trace_samples_the_truth_every_period_and_is_written_whole(tmp_path):
    import json
    from fm_planner_sim.vehicle import write_trajectory
    gt = GroundTruth([], goal=None)
    fly_line(gt, (0.0, 0.0, 0.5), (2.0, 0.0, 0.5), dt=0.004)    # 2 s at 250 Hz
    ts = [s[0] for s in gt.trace]
    assert len(ts) == pytest.approx(2.0 / GroundTruth.TRACE_PERIOD + 1, abs=2)
    assert all(GroundTruth.TRACE_PERIOD - 1e-6 <= b - a < GroundTruth.TRACE_PERIOD + 0.004 + 1e-6
               for a, b in zip(ts, ts[1:]))
    assert gt.trace[-1][1] == pytest.approx(2.0, abs=0.05)
    out = tmp_path / 'truth.json'
    write_trajectory(str(out), gt.trace)
    data = json.loads(out.read_text())
    assert len(data['t']) == len(data['xyz']) == len(gt.trace) and data['frame'] == 'map'
    assert not (tmp_path / 'truth.json.tmp').exists()


def _wander(seed, start, targets, n_each=600, step=0.004):
    """A seeded random walk [m] drifting towards each of ``targets`` in turn for
    ``n_each`` samples (250 Hz, ~3 m/s), z kept >= 0: it approaches, grazes, recedes."""
    import random
    rng = random.Random(seed)
    p = list(start)
    v = [0.0, 0.0, 0.0]
    out = []
    for target in targets:
        for _ in range(n_each):
            d = [g - c for g, c in zip(target, p)]
            nd = math.hypot(*d) or 1.0
            for i in range(3):
                v[i] = 0.9 * v[i] + (0.5 * rng.uniform(-1, 1) + d[i] / nd) * step
                p[i] += v[i]
            p[2] = max(0.0, p[2])
            out.append(tuple(p))
    return out


@pytest.mark.parametrize('seed', range(4))
def test_min_clearance_and_collision_are_those_of_an_exact_distance_every_sample(seed):
    """The judge skips exact distances it can bound (see GroundTruth.update): min_clearance
    after every sample, the collision's sample and its numbers must still be exactly what
    the distance of every sample gives, with and without walls."""
    from fm_planner_core.geometry import CollisionChecker
    boxes = [BOX, Box((2.0, 1.5, 1.0), (0.6, 0.6, 2.0), id='o2')]
    bounds = Bounds()
    radius = 0.2
    ref = CollisionChecker(boxes, bounds=None, clearance=radius)
    # On the ground first, then past o1 and o2 (about 0.1-0.25 m off their faces), away,
    # out of the bounds (x > 3 m) and back into a box.
    side = 0.5 + radius + 0.1 + 0.05 * seed
    start = (side, -5.0, 0.0)
    pts = [start] * 20 + _wander(seed, start, [(side, 0.0, 0.5), (2.2 - side, 1.5, 1.0),
                                               (-2.0, 4.0, 1.5), (3.3, 4.0, 1.0),
                                               (0.0, 0.0, 0.5)])
    for walls in (False, True):
        gt = GroundTruth(boxes, goal=None, bounds=bounds, vehicle_radius=radius,
                         bounds_are_walls=walls)
        calls = [0]
        nearest = gt.checker.nearest

        def counted(p):
            calls[0] += 1
            return nearest(p)
        gt.checker.nearest = counted
        exp_min, airborne, hit = math.inf, False, None
        for k, p in enumerate(pts):
            r = gt.update(k * 0.004, p)
            airborne = airborne or p[2] > gt.liftoff_height
            i, d = ref.nearest(p)
            if airborne or d - radius < 0.0:
                exp_min = min(exp_min, d - radius)
            assert gt.min_clearance == exp_min, k
            if hit is None:
                if d - radius < 0.0:
                    hit = k
                    assert r is not None and r.result == Outcome.COLLISION, k
                    assert r.obstacle_id == boxes[i].id and r.min_clearance == exp_min
                    assert f'penetration {radius - d:.3f} m' in r.detail
                elif walls and not bounds.contains(p, tol=gt.bounds_tol):
                    hit = k
                    assert r is not None and 'workspace' in r.detail, k
                else:
                    assert r is None, k
        assert hit is not None                      # the walk ends in a collision
        assert calls[0] < len(pts) * 0.5            # and most distances were skipped
