"""Lockstep: the same mission gives the same flight, idle or with every core saturated.

The embedded simulator advances sim time only when the executor has made its tick and
while the planner is not planning (`vehicle --lockstep`), so machine load changes how
long a mission takes on the wall clock, not what the vehicle does. Flown twice (the
second time under a CPU hog on every core), a mission must give the same outcome, the
same flight time (ACT, sim time) and the same path.

Tolerances (docs/benchmarks.md, "Lockstep", and the sim README): the path in the
executor's hands is the same; what can differ is the moment a DDS message (a new path,
the planner's busy flag) reaches a node relative to its tick, i.e. one setpoint period
(50 ms at 20 Hz): ACT within 0.25 s, flown paths within 0.15 m of each other.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from pathlib import Path

from fm_planner_bringup.mission import MissionOptions, run_mission
from fm_planner_bringup.safety_benchmark import CpuHog

pytestmark = [pytest.mark.e2e]

ACT_TOLERANCE = 0.25     # [s, sim time]
PATH_TOLERANCE = 0.15    # [m]
#: With the camera two wall-clock dependences are left (src/fm_planner_sim/README.md,
#: "Lockstep"): which frame the detector first places (the first executor pose it has,
#: after however long the executor took to start and connect) and, at a frame time that
#: is also an executor tick, whether that tick's pose reached the detector first; so the
#: obstacle boxes differ by centimetres. The goal itself goes out on the frame that
#: settles the set and its plan and path are handed over with the clock standing
#: (2026-12-25). Measured: this test's T2 flew ACT 19.344, 19.628, 19.644 or 19.928 s in
#: 16 flights idle or loaded (a few cm of box moving the A* path by a cell; the last six
#: 19.628-19.928 s); before the hand-overs 19.3-20.2 s (CI: 0.83 s between a pair).
CAMERA_ACT_TOLERANCE = 1.0    # [s, sim time]
CAMERA_PATH_TOLERANCE = 0.3   # [m]


def polyline_distance(a, b) -> float:
    """Largest distance [m] from a point of either polyline to the other polyline."""
    def one_way(p, q):
        p, q = np.asarray(p, float), np.asarray(q, float)
        s0, s1 = q[:-1], q[1:]
        d = s1 - s0
        worst = 0.0
        for x in p:
            t = np.clip(np.einsum('ij,ij->i', x - s0, d) / np.maximum(
                np.einsum('ij,ij->i', d, d), 1e-12), 0.0, 1.0)
            worst = max(worst, float(np.min(np.linalg.norm(s0 + t[:, None] * d - x, axis=1))))
        return worst
    return max(one_way(a, b), one_way(b, a))


def test_polyline_distance():
    assert polyline_distance([(0, 0, 0), (1, 0, 0)], [(0, 0, 0), (1, 0, 0)]) == 0.0
    assert math.isclose(polyline_distance([(0, 0, 0), (1, 0, 0)],
                                          [(0, 0.1, 0), (1, 0.1, 0)]), 0.1)
    # A detour shows, however short the other path's segments are.
    assert polyline_distance([(0, 0, 0), (0.5, 0.4, 0), (1, 0, 0)],
                             [(0, 0, 0), (1, 0, 0)]) == pytest.approx(0.4)


def _options(tmp_path, name: str, plots: bool = True, scenario: str = 's1'):
    return MissionOptions(scenario=scenario, planner='astar', fallback='', lockstep=True,
                          obstacles='ground_truth', speed_factor=20.0, record=False,
                          quiet=True, timeout=120.0, out_dir=str(tmp_path / name),
                          plots=plots)


def _fly(tmp_path, name: str, hog: bool, plots: bool = True) -> dict:
    with CpuHog(hog):
        return run_mission(_options(tmp_path, name, plots))


def test_same_mission_same_flight_idle_or_loaded(tmp_path):
    idle = _fly(tmp_path, 'idle', hog=False)
    loaded = _fly(tmp_path, 'loaded', hog=True, plots=False)
    for r in (idle, loaded):
        assert r['outcome'] == 'SUCCESS', r['reason']
        assert r['lockstep'] and r['obstacles'] == 'ground_truth'
        # The path was handed over to the executor with the clock standing (its
        # executor/path_seen ack), not given up after HANDOVER_WALL_S.
        assert r['lockstep_waits']['released'] == 0, r['lockstep_waits']
        assert r['goal_sent_by'] == 'loop'      # ground truth: no frames to send it on
    # Plots are optional (benchmarks leave them out); the result is the same without.
    assert Path(idle['plot']).is_file() and loaded['plot'] is None
    assert not list((tmp_path / 'loaded').rglob('*.png'))
    assert abs(idle['ACT'] - loaded['ACT']) <= ACT_TOLERANCE, (idle['ACT'], loaded['ACT'])
    assert abs(idle['PL'] - loaded['PL']) <= 2 * PATH_TOLERANCE, (idle['PL'], loaded['PL'])
    d = polyline_distance(idle['flown'], loaded['flown'])
    assert d <= PATH_TOLERANCE, f'flown paths {d:.3f} m apart'


@pytest.mark.timeout(600)     # two camera missions, one under a CPU hog: 1-3 min each
def test_a_camera_mission_sees_and_flies_the_same_idle_or_loaded(tmp_path):
    """With the camera in lockstep (the simulator holds its clock at every frame until the
    detector has handled it) what the detector sees, and when in sim time, no longer
    depends on the CPU: T2, where the camera finds the obstacles on the way and the
    planner replans, flown twice, the second time under a CPU hog on every core."""
    def fly(name, hog):
        opt = MissionOptions(scenario='t2', planner='astar', fallback='', lockstep=True,
                             obstacles='camera', speed_factor=20.0, record=False,
                             quiet=True, timeout=180.0, out_dir=str(tmp_path / name),
                             plots=False)
        with CpuHog(hog):
            return run_mission(opt)
    idle, loaded = fly('idle', False), fly('loaded', True)
    for r in (idle, loaded):
        assert r['outcome'] == 'SUCCESS', r['reason']
        waits = r['lockstep_waits']
        # Every frame and hand-over was waited for: none given up, hundreds handled.
        assert waits['released'] == 0 and waits['camera_frames'] > 100, waits
        # The goal went out on the frame that settled the obstacle set (its ack marked
        # so), not on the runner's own clock.
        assert r['goal_sent_by'] == 'frame', r['goal_sent_by']
    assert abs(idle['ACT'] - loaded['ACT']) <= CAMERA_ACT_TOLERANCE, (idle['ACT'],
                                                                       loaded['ACT'])
    d = polyline_distance(idle['flown'], loaded['flown'])
    assert d <= CAMERA_PATH_TOLERANCE, f'flown paths {d:.3f} m apart'
    seen = [sorted((o['center'][0], o['center'][1]) for o in r['detected_obstacles'])
            for r in (idle, loaded)]
    assert len(seen[0]) == len(seen[1]) >= 3, seen
    assert all(math.dist(a, b) <= 0.15 for a, b in zip(*seen)), seen


def test_a_kept_planner_flies_the_next_mission_as_a_fresh_one_would(tmp_path):
    """A benchmark worker keeps its planner process (an LM loads once) and resets it
    between missions: the mission after another one, in another scenario, flies as with
    a planner started for it, and never sees the last mission's path."""
    from fm_planner_bringup.kept_planner import KeptPlanner
    fresh = run_mission(_options(tmp_path, 'fresh', plots=False))
    kept = KeptPlanner(tmp_path / 'kept_planner')
    try:
        before = run_mission(_options(tmp_path, 'before', False, 's2'), kept_planner=kept)
        after = run_mission(_options(tmp_path, 'after', plots=False), kept_planner=kept)
    finally:
        kept.stop()
    for r in (fresh, before, after):
        assert r['outcome'] == 'SUCCESS', r['reason']
    assert fresh['planner_process'] == 'fresh'
    assert after['planner_process'].startswith('kept: mission 2 of planner process 1'), \
        after['planner_process']
    assert kept.starts == 1
    assert abs(after['ACT'] - fresh['ACT']) <= ACT_TOLERANCE, (after['ACT'], fresh['ACT'])
    d = polyline_distance(after['flown'], fresh['flown'])
    assert d <= PATH_TOLERANCE, f'flown paths {d:.3f} m apart'
    # Its own part of the kept planner's log is in its run directory.
    log = next((tmp_path / 'after').rglob('logs/planner.log')).read_text()
    assert 'reset: goal, obstacles' in log and 'planner ready' not in log
    # The last mission's S2 path never reached this one (latched paths start afresh):
    # the runner got exactly the paths the planner published in this mission (a goal
    # resent on a loaded machine may give two).
    published = sum('code=NONE' in line and ('goal_pose:' in line or 'replan:' in line)
                    for line in log.splitlines())
    assert after['plans_received'] == published >= 1, (after['plans_received'], log)


def test_paper_benchmark_flies_cells_on_two_workers(tmp_path):
    """Two missions at once, each in its own ROS domain and run directory."""
    import json
    from fm_planner_bringup import paper_benchmark
    out = tmp_path / 'paper'
    rc = paper_benchmark.main(['--lockstep', '--obstacles', 'ground_truth', '--workers', '2',
                               '--tables', 'table1', '--trials', '1', '--random', '0',
                               '--planners', 'visibility', '--speed-factor', '20',
                               '--timeout', '120', '--out', str(out)])
    assert rc == 0
    rows = [json.loads(line) for line in (out / 'results.jsonl').read_text().splitlines()]
    assert sorted(r['scenario'] for r in rows) == ['s1', 's2']
    assert all(r['outcome'] == 'SUCCESS' and r['lockstep'] for r in rows), rows
    assert len({r['plot'] for r in rows}) == 2           # two run directories
    # Each worker keeps its planner process (default): the first mission started it.
    assert all(r['planner_process'].startswith('kept: mission 1 of planner process 1')
               for r in rows), [r['planner_process'] for r in rows]
    md = (out / 'results.md').read_text()
    assert 'ground-truth obstacles' in md and 'min of wall time (2 at once)' in md
