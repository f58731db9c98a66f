"""The benchmarks' flight plumbing (bench_rates.FlightProcesses): logs, stats, stopping."""

import math
import sys

from fm_planner_ros.testing import wait_for
from fm_planner_exec.bench_rates import FlightProcesses


def test_setpoint_stats_reads_the_executors_last_line(tmp_path):
    procs = FlightProcesses(tmp_path, 's1_20_0')
    assert all(math.isnan(v) for v in procs.setpoint_stats().values())     # no log yet
    # The executor's two formats (executor_node.log_setpoint_stats and destroy_node).
    procs.log('executor').write_text(
        '[INFO] [executor]: SETPOINT STATS: n=400 rate=19.98 Hz p50=50.01 ms p99=61.20 ms '
        'max=80.00 ms\n'
        '[executor] SETPOINT STATS (final): n=812 rate=19.95 Hz p50=50.02 ms p99=63.40 ms '
        'max=91.00 ms\n')
    assert procs.setpoint_stats() == {'achieved': 19.95, 'p50': 50.02, 'p99': 63.40}


def test_processes_log_to_their_file_and_stop_last_started_first(tmp_path):
    # Prints the monotonic time it got SIGINT (the stop), then exits cleanly.
    code = ('import signal, sys, time\n'
            'signal.signal(signal.SIGINT, lambda *a: (print("stopped", time.monotonic(), '
            'flush=True), sys.exit(0)))\n'
            'print("up", flush=True)\n'
            'time.sleep(60)\n')
    with FlightProcesses(tmp_path, 'tag') as procs:
        a = procs.start('a', [sys.executable, '-c', code])
        b = procs.start('b', [sys.executable, '-c', code])
        # Both running (with their handlers set) before the stop.
        assert wait_for(lambda: all('up' in procs.log(n).read_text() for n in 'ab'), 30.0)
    assert a.poll() == 0 and b.poll() == 0          # SIGINT, handled: a clean exit
    t = {n: float(procs.log(n).read_text().split()[-1]) for n in ('a', 'b')}
    assert t['b'] <= t['a']
    assert procs.procs == []
