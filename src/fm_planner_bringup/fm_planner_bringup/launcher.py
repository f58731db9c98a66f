"""A small process supervisor: what `ros2 launch` does for the mission runner.

launch/launch_ros are not installable from PyPI, so the mission runner starts each node
executable as its own process through this module (the same executables, arguments and
params files the launch files in ``launch/`` declare). It is pure Python (no rclpy):

* every child runs in its own process group and gets SIGTERM if the supervisor dies
  (``PR_SET_PDEATHSIG``), so no orphans survive a crash or a SIGKILL of the runner;
* output lines are prefixed with the process name, like ``ros2 launch``, and also kept in
  a per-process log file;
* :meth:`Supervisor.poll_failures` reports a child that exited on its own, so the caller
  can stop everything with a clear message;
* :meth:`Supervisor.stop_all` sends SIGINT, waits, then escalates to SIGTERM and SIGKILL.
"""

from __future__ import annotations

import ctypes
import functools
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence, TextIO

from fm_planner_ros.runtime import set_niceness

_PR_SET_PDEATHSIG = 1


def _child_setup(nice: int | None = None, rt_priority: int = 0) -> None:
    """Runs in the child before exec: own process group, die with the parent, and the
    spec's niceness where this user may set it (a higher priority needs root or
    CAP_SYS_NICE; without it the child keeps the parent's)."""
    os.setpgrp()
    set_niceness(nice, rt_priority)
    try:
        libc = ctypes.CDLL('libc.so.6', use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except OSError:  # not Linux: the process group still lets stop_all reach it
        pass


@dataclass
class ProcessSpec:
    """One process to supervise.

    Attributes:
        name: short name used as output prefix and log file name.
        cmd: argv (executable first).
        env: extra environment variables.
        required: a required process exiting ends the mission (all are, by default).
        nice: the child's niceness (absolute; negative: more CPU under load; None: the
            parent's), best effort.
        rt_priority: > 0: real-time (SCHED_RR) at this priority, best effort.
    """

    name: str
    cmd: Sequence[str]
    env: dict[str, str] = field(default_factory=dict)
    required: bool = True
    nice: int | None = None
    rt_priority: int = 0


@dataclass
class _Running:
    spec: ProcessSpec
    proc: subprocess.Popen
    log: TextIO
    thread: threading.Thread
    tail: list[str] = field(default_factory=list)


class ProcessFailure(RuntimeError):
    """A supervised process exited while it should still be running."""

    def __init__(self, name: str, returncode: int, tail: Sequence[str]):
        self.name = name
        self.returncode = returncode
        self.tail = list(tail)
        super().__init__(f'process {name!r} exited with code {returncode}')


#: Set to a directory to run every Python child under cProfile, timed by its main
#: thread's CPU time (``fm_planner_bringup.cpu_profile``): ``<dir>/<name>.prof`` is
#: written when the child exits or is stopped (a development aid: where a lockstep
#: mission's CPU goes).
PROFILE_ENV = 'FMP_PROFILE_DIR'


def _profiled(name: str, cmd: list[str]) -> list[str]:
    out = os.environ.get(PROFILE_ENV)
    if not out or not cmd:
        return cmd
    try:
        with open(cmd[0], 'rb') as f:
            python = b'python' in f.readline()
    except OSError:
        return cmd
    if not python:
        return cmd
    Path(out).mkdir(parents=True, exist_ok=True)
    return [sys.executable, '-m', 'fm_planner_bringup.cpu_profile',
            str(Path(out) / f'{name}.prof')] + cmd


class Supervisor:
    """Starts, watches and stops a set of processes.

    Args:
        log_dir: directory for ``<name>.log`` files.
        echo: stream for prefixed child output (None = log files only).
        echo_filter: if set, only lines for which it returns True are echoed.
    """

    def __init__(self, log_dir: str | os.PathLike, echo: TextIO | None = sys.stdout,
                 echo_filter=None, zygote=None):
        self.log_dir = Path(log_dir)
        #: A :class:`~fm_planner_bringup.zygote.Zygote` to fork console-script children
        #: from (None: every child is exec'd).
        self.zygote = zygote
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.echo = echo
        self.echo_filter = echo_filter
        self._running: list[_Running] = []
        self._lock = threading.Lock()
        self._stopping = False

    def start(self, spec: ProcessSpec):
        """Start ``spec`` (forked from the zygote where there is one and ``spec`` is a
        console script, else exec'd); returns its ``Popen`` (or ``ZygoteProcess``)."""
        log = open(self.log_dir / f'{spec.name}.log', 'w', encoding='utf-8')
        cmd, env = [str(c) for c in spec.cmd], {**os.environ, **spec.env}
        proc = None
        if self.zygote is not None and not os.environ.get(PROFILE_ENV):
            from .zygote import ZygoteError, console_entry
            if console_entry(cmd[0]) is not None:
                try:
                    proc = self.zygote.spawn(cmd, env, nice=spec.nice,
                                             rt_priority=spec.rt_priority)
                except ZygoteError as e:
                    log.write(f'[launcher] not forked from the zygote ({e}): started anew\n')
        if proc is None:
            proc = subprocess.Popen(
                _profiled(spec.name, cmd), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL, env=env,
                preexec_fn=functools.partial(_child_setup, spec.nice, spec.rt_priority),
                text=True, bufsize=1, errors='replace')
        run = _Running(spec, proc, log, threading.Thread(target=lambda: None))
        run.thread = threading.Thread(target=self._pump, args=(run,), daemon=True,
                                      name=f'pump-{spec.name}')
        run.thread.start()
        with self._lock:
            self._running.append(run)
        return proc

    def _pump(self, run: _Running) -> None:
        assert run.proc.stdout is not None
        for line in run.proc.stdout:
            line = line.rstrip('\n')
            try:
                run.log.write(line + '\n')
                run.log.flush()
            except ValueError:      # the log is closed: stop_all gave up on this process
                return
            run.tail.append(line)
            del run.tail[:-40]
            if self.echo is not None and (self.echo_filter is None or self.echo_filter(line)):
                with self._lock:
                    self.echo.write(f'[{run.spec.name}] {line}\n')
                    self.echo.flush()

    def names(self) -> list[str]:
        return [r.spec.name for r in self._running]

    def started_how(self) -> dict[str, str]:
        """How each process was started: 'forked' (from the zygote) or 'exec'."""
        from .zygote import ZygoteProcess
        return {r.spec.name: 'forked' if isinstance(r.proc, ZygoteProcess) else 'exec'
                for r in self._running}

    def cpu_seconds(self) -> dict[str, float]:
        """CPU time [s] (user + system, all threads, and its waited-for children) each
        process still running has used so far; call it before :meth:`stop_all`. Read from
        ``/proc``: empty where there is none."""
        out: dict[str, float] = {}
        tick = os.sysconf('SC_CLK_TCK') if hasattr(os, 'sysconf') else 100
        for r in self._running:
            try:
                stat = Path(f'/proc/{r.proc.pid}/stat').read_text()
            except OSError:
                continue
            # Fields after the command name (which may hold spaces), from field 3 on.
            f = stat[stat.rindex(')') + 2:].split()
            out[r.spec.name] = round(sum(int(v) for v in f[11:15]) / tick, 3)
        return out

    def poll_failures(self) -> ProcessFailure | None:
        """The first required process that has exited, if any."""
        if self._stopping:
            return None
        for r in self._running:
            rc = r.proc.poll()
            if rc is not None and r.spec.required:
                r.thread.join(timeout=1.0)
                return ProcessFailure(r.spec.name, rc, r.tail)
        return None

    def stop_all(self, timeout: float = 10.0) -> dict[str, int]:
        """Stop every process (reverse start order): SIGINT, then SIGTERM, then SIGKILL."""
        self._stopping = True
        codes: dict[str, int] = {}
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 3.0),
                          (signal.SIGKILL, 3.0)):
            alive = [r for r in reversed(self._running) if r.proc.poll() is None]
            if not alive:
                break
            for r in alive:
                try:
                    os.killpg(r.proc.pid, sig)
                except ProcessLookupError:
                    pass
            end = time.monotonic() + wait
            for r in alive:
                try:
                    r.proc.wait(max(0.0, end - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
        for r in self._running:
            codes[r.spec.name] = r.proc.poll() if r.proc.poll() is not None else -9
            r.thread.join(timeout=1.0)
            r.log.close()
        return codes

    def __enter__(self) -> 'Supervisor':
        return self

    def __exit__(self, *exc) -> None:
        self.stop_all()
