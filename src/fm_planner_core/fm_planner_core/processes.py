"""Child-process helpers shared by the tools that start servers (llama.cpp, PX4 SITL)."""

from __future__ import annotations

import os
import signal
import subprocess


def kill_group(proc: subprocess.Popen | None, wait: float) -> None:
    """SIGKILL the process group of ``proc`` (started with ``start_new_session=True``)
    and reap it, waiting at most ``wait`` [s]; nothing when it already ended."""
    if proc is not None and proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait(wait)
