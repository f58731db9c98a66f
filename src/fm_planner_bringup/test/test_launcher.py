"""The process supervisor's child set-up (pure: plain subprocesses, no ROS)."""

import os
import sys

from fm_planner_bringup.launcher import ProcessSpec, Supervisor

PRINT_NICE = 'import os; print("nice", os.nice(0), flush=True)'


def _child_nice(tmp_path, nice) -> int:
    sup = Supervisor(tmp_path / f'logs{nice}', echo=None)
    proc = sup.start(ProcessSpec('child', [sys.executable, '-c', PRINT_NICE], nice=nice))
    proc.wait(timeout=60)
    sup.stop_all()
    text = (tmp_path / f'logs{nice}' / 'child.log').read_text()
    return int(text.split('nice')[-1].split()[0])


def test_spec_niceness_reaches_the_child(tmp_path):
    base = os.nice(0)
    assert _child_nice(tmp_path, None) == base
    assert _child_nice(tmp_path, 15) == 15
    # Higher priority only where allowed (root here and in CI); never an error otherwise.
    assert _child_nice(tmp_path, -5) == (-5 if os.geteuid() == 0 else base)
