"""Test helpers shared by every package's tests: installed executables, processes.

Not used at run time; lives here so tests in any package can import it.
``executable`` and ``free_udp_port`` come from :mod:`fm_planner_ros.runtime`.
"""

from __future__ import annotations

import functools
import os
import signal
import subprocess
import time
from pathlib import Path

from .runtime import executable, free_udp_port  # noqa: F401 (re-exported)



class Processes:
    """Starts processes in their own session and kills the whole group on teardown."""

    def __init__(self, log_dir: Path):
        self.log_dir = log_dir
        self.procs: list[tuple[subprocess.Popen, Path]] = []

    def start(self, args, name: str, env: dict | None = None, nice: int | None = None,
              rt_priority: int = 0) -> subprocess.Popen:
        """Start ``args``; ``nice`` / ``rt_priority`` as :func:`runtime.set_niceness`
        (best effort: e.g. the executor relaying PX4's mocap, as on the vehicle)."""
        log = self.log_dir / f'{name}.log'
        f = open(log, 'w')
        setup = None
        if nice is not None or rt_priority:
            from fm_planner_ros.runtime import set_niceness
            setup = functools.partial(set_niceness, nice, rt_priority)
        p = subprocess.Popen([str(a) for a in args], stdout=f, stderr=subprocess.STDOUT,
                             env={**os.environ, **(env or {})}, start_new_session=True,
                             preexec_fn=setup)
        self.procs.append((p, log))
        return p

    def log(self, p: subprocess.Popen) -> str:
        for q, log in self.procs:
            if q is p:
                return log.read_text(errors='replace')
        return ''

    def stop(self, p: subprocess.Popen, sig=signal.SIGINT, timeout: float = 10.0) -> int:
        if p.poll() is None:
            try:
                os.killpg(p.pid, sig)
            except ProcessLookupError:
                pass
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(5)
        return p.returncode

    def stop_all(self):
        for p, _ in reversed(self.procs):
            self.stop(p)


def wait_for(predicate, timeout: float, period: float = 0.05) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(period)
    return predicate()


def assert_safe(problem, res, allowed_errors=None) -> None:
    """Whatever a planner returned, no invalid path left it: a success starts at the
    start, ends at the goal and passes the shared checker; a failure has no path and a
    typed error (one of ``allowed_errors`` when given)."""
    import math
    if res.ok:
        assert math.dist(res.path[0], problem.start) < 1e-6
        assert math.dist(res.path[-1], problem.goal) < 1e-6
        assert problem.checker().first_violation(res.path) is None
    else:
        assert res.path == [] and res.error != 0, (res.error, res.message)
        if allowed_errors is not None:
            assert res.error in allowed_errors, (res.error, res.message)
