"""The process supervisor's child set-up (pure: plain subprocesses, no ROS)."""

import os
import sys

from fm_planner_bringup.launcher import ProcessSpec, Supervisor

PRINT_NICE = ('import os; print("nice", os.nice(0), "policy", os.sched_getscheduler(0), '
              'flush=True)')


def _child(tmp_path, nice, rt=0) -> tuple[int, int]:
    """(niceness, scheduling policy) of a child started with ``nice`` / ``rt``."""
    sup = Supervisor(tmp_path / f'logs{nice}_{rt}', echo=None)
    proc = sup.start(ProcessSpec('child', [sys.executable, '-c', PRINT_NICE], nice=nice,
                                 rt_priority=rt))
    proc.wait(timeout=60)
    sup.stop_all()
    words = (tmp_path / f'logs{nice}_{rt}' / 'child.log').read_text().split()
    return int(words[words.index('nice') + 1]), int(words[words.index('policy') + 1])


def _child_nice(tmp_path, nice) -> int:
    return _child(tmp_path, nice)[0]


def test_spec_niceness_reaches_the_child(tmp_path):
    base = os.nice(0)
    assert _child_nice(tmp_path, None) == base
    assert _child_nice(tmp_path, 15) == 15
    # Higher priority only where allowed (root here and in CI); never an error otherwise.
    assert _child_nice(tmp_path, -5) == (-5 if os.geteuid() == 0 else base)


def test_real_time_priority_where_allowed_and_normal_otherwise(tmp_path):
    root = os.geteuid() == 0
    nice, policy = _child(tmp_path, -10, rt=10)
    assert policy == (os.SCHED_RR if root else os.sched_getscheduler(0))
    assert nice == (-10 if root else os.nice(0))
    # A child with a niceness but no real-time priority is a normal process.
    assert _child(tmp_path, 0)[1] == os.SCHED_OTHER


def test_cpu_seconds_per_process(tmp_path):
    """Each running child's CPU time: a busy one has used about as much as it ran, an
    idle one next to nothing (the mission rows' ``cpu_seconds``)."""
    import pytest
    if not os.path.isdir('/proc/self'):
        pytest.skip('no /proc here')
    sup = Supervisor(tmp_path / 'logs', echo=None)
    code = ('import time, sys; t = time.process_time(); print("go", flush=True)\n'
            'while time.process_time() - t < 0.5: pass\n'
            'print("done", flush=True); time.sleep(60)')
    sup.start(ProcessSpec('busy', [sys.executable, '-c', code]))
    sup.start(ProcessSpec('idle', [sys.executable, '-c', 'import time; time.sleep(60)']))
    log = tmp_path / 'logs' / 'busy.log'
    import time
    end = time.monotonic() + 60
    while time.monotonic() < end and 'done' not in (log.read_text() if log.exists() else ''):
        time.sleep(0.05)
    cpu = sup.cpu_seconds()
    sup.stop_all()
    assert 0.45 <= cpu['busy'] < 5.0, cpu
    assert cpu['idle'] < 0.4, cpu


def test_profile_dir_runs_python_children_under_cprofile(tmp_path, monkeypatch):
    script = tmp_path / 'child.py'
    script.write_text(f'#!{sys.executable}\nprint("hello", flush=True)\n')
    script.chmod(0o755)
    monkeypatch.setenv('FMP_PROFILE_DIR', str(tmp_path / 'prof'))
    sup = Supervisor(tmp_path / 'logs', echo=None)
    sup.start(ProcessSpec('child', [str(script)])).wait(timeout=60)
    sup.stop_all()
    import pstats
    assert pstats.Stats(str(tmp_path / 'prof' / 'child.prof')).total_calls > 0
    assert 'hello' in (tmp_path / 'logs' / 'child.log').read_text()
