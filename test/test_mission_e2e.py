"""End to end: the whole mission (`make demo`) as a user runs it, judged by the simulator.

Six processes (vehicle, camera, detector, planner, executor, recorder) plus the runner;
obstacles reach the planner only through the camera and the detector.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from fm_planner_core.geometry import CollisionChecker
from fm_planner_core.scenarios import load_scenario
from fm_planner_ros.testing import executable, wait_for

pytestmark = [pytest.mark.e2e]


def _run_mission(tmp_path: Path, *args: str, timeout: float = 280.0) -> tuple[dict, str]:
    out = tmp_path / 'mission'
    proc = subprocess.run([str(executable('fm_planner_bringup', 'mission')), '--out', str(out),
                           *args], capture_output=True, text=True, timeout=timeout)
    runs = sorted(out.glob('run_*'))
    assert runs, f'no run directory; output:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}'
    result = json.loads((runs[-1] / 'result.json').read_text())
    result['returncode'] = proc.returncode
    return result, proc.stdout


def test_mission_s1_with_vision_and_shipped_llm(tmp_path):
    result, stdout = _run_mission(tmp_path, '--scenario', 's1', '--timeout', '200')
    assert result['outcome'] == 'SUCCESS', stdout[-4000:]
    assert result['returncode'] == 0
    assert result['SR'] == 1.0 and result['ACT'] > 0 and result['ESS'] > 0
    assert result['reasoning_time'] is not None
    # The flown path (ground truth) kept the vehicle body off every true obstacle.
    sc = load_scenario('s1')
    assert result['min_clearance'] > 0.0
    flown = [tuple(p) for p in result['flown'] if p[2] > 0.3]
    assert CollisionChecker(sc.obstacles, None, clearance=0.2).path_free(flown)
    # Obstacles came from the camera: detected boxes near the true ones.
    assert result['detected_obstacles'], 'the detector reported nothing'
    for d in result['detected_obstacles']:
        assert min(abs(d['center'][0] - o.center[0]) + abs(d['center'][1] - o.center[1])
                   for o in sc.obstacles) < 0.5
    assert Path(result['mcap']).stat().st_size > 0 and Path(result['plot']).is_file()
    for line in ('SR', 'MCAP recording:', 'Trajectory plot:'):
        assert line in stdout


def test_mission_ctrl_c_stops_everything(tmp_path):
    out = tmp_path / 'mission'
    proc = subprocess.Popen([str(executable('fm_planner_bringup', 'mission')), '--out',
                             str(out), '--scenario', 's1', '--planner', 'astar', '--no-record'],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        def children():
            r = subprocess.run(['pgrep', '-P', str(proc.pid)], capture_output=True, text=True)
            return [int(p) for p in r.stdout.split()]
        assert wait_for(lambda: len(children()) >= 5, 60.0), 'nodes did not start'
        kids = children()
        time.sleep(3.0)
        os.kill(proc.pid, signal.SIGINT)
        stdout, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 1
    assert 'INTERRUPTED' in stdout
    alive = [k for k in kids if Path(f'/proc/{k}').exists()
             and 'zombie' not in Path(f'/proc/{k}/status').read_text().lower()]
    assert not alive, f'orphans left: {alive}'


def test_mission_reports_a_node_failure(tmp_path):
    """A node that dies ends the mission with its name and last output, nothing left over."""
    bad = tmp_path / 'bad_mission.yaml'
    bad.write_text('planner:\n  ros__parameters:\n    clearance: -1.0\n')  # out of range
    result, stdout = _run_mission(tmp_path, '--scenario', 's1', '--config', str(bad),
                                  '--no-record', timeout=120)
    assert result['outcome'] == 'ERROR'
    assert "process 'planner' exited" in result['reason']
    assert result['returncode'] == 1
