"""Run a Python script under cProfile timed by its main thread's CPU time.

``python -m cProfile`` times with the wall clock, so on a loaded machine a profile
counts the time a process waited for a core. This one counts ``time.thread_time``
[s] of the main thread only (other threads' work is not in the profile), which is
what "where does a lockstep mission's CPU go" needs. Used by the launcher when
``FMP_PROFILE_DIR`` is set::

    python -m fm_planner_bringup.cpu_profile OUT.prof SCRIPT [ARGS...]
"""
from __future__ import annotations

import cProfile
import runpy
import signal
import sys
import time


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    out, script, args = argv[0], argv[1], argv[2:]
    prof = cProfile.Profile(time.thread_time)
    # The supervisor stops children with SIGINT, then SIGTERM: both should still
    # leave the profile behind.
    signal.signal(signal.SIGTERM, lambda *_: (_ for _ in ()).throw(KeyboardInterrupt()))
    sys.argv = [script] + args
    try:
        prof.runcall(runpy.run_path, script, run_name='__main__')
    except (KeyboardInterrupt, SystemExit):
        pass
    finally:
        prof.dump_stats(out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
