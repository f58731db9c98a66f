"""Benchmark: fly S1 and S2 at several setpoint rates against the embedded simulator.

Every run starts a fresh simulator and executor (separate processes, UDP MAVLink, DDS),
publishes the planned path, and judges by the simulator's ground truth: success =
ARRIVED, no COLLISION, and the executor LANDED. Reports SR, ACT (time from takeoff to
arrival, the sim's clock), PL (flown length to arrival), ESS (= SR% / ACT), the setpoint
interval jitter the executor measured (p50 / p99, ms), as a Markdown table beside the
paper's speed test (100 % up to 40 Hz, 20 % at 50 Hz, 0 % at 60 Hz), and a PNG of the
flown trajectories.

    bench_rates --runs 5 --out docs/benchmarks/executor_rates.md
"""

from __future__ import annotations

import argparse
import datetime
import functools
import math
import os
import platform
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Sequence

from fm_planner_ros.runtime import HARDWARE_NICE, ensure_ros_domain, set_niceness

#: The paper's speed test (Section V, Llama-3.1-8B pipeline on the Jetson), SR by rate.
PAPER_SR = {20: '100 %', 30: '100 %', 40: '100 %', 50: '20 %', 60: '0 %'}

# Hand-made collision-free fallbacks (used only when the visibility planner is missing).
FALLBACK = {
    's1': [(0.0, 6.0, 0.5), (1.4, -0.7, 0.5), (1.4, -6.7, 0.5), (0.0, -7.0, 0.5)],
    's2': [(0.0, 6.0, 0.5), (-1.3, -0.6, 0.5), (-1.3, -2.2, 0.5), (-1.25, -4.8, 0.5),
           (-2.5, -7.0, 0.5)],
}


def plan(scenario: str) -> tuple[list[tuple], str]:
    """The path to fly: the visibility planner's if available, else a hand-made one."""
    from fm_planner_core.scenarios import load_scenario
    problem = load_scenario(scenario).problem()
    try:
        from fm_planner_core.planning import create_planner, run_planner
        res = run_planner(create_planner('visibility'), problem, timeout=10.0)
        if res.ok and problem.checker().path_free(res.waypoints):
            return [tuple(float(c) for c in p) for p in res.waypoints], 'visibility planner'
    except Exception:   # planner not installed: fall back
        pass
    return FALLBACK[scenario], 'hand-made polyline'


def _stop(p: subprocess.Popen) -> None:
    if p.poll() is None:
        try:
            os.killpg(p.pid, signal.SIGINT)
            p.wait(10)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait(5)


#: The executor states a benchmark flight ends in.
END_STATES = ('LANDED', 'ERROR', 'ABORTED', 'LINK_LOST')


class FlightProcesses:
    """The processes of one benchmark flight (``bench_rates``, ``bench_px4``).

    Each runs in its own session (a stop reaches its children) with its output in
    ``<log_dir>/<tag>_<name>.log``; :meth:`stop_all` (or leaving a ``with`` block) stops
    them, last started first.
    """

    def __init__(self, log_dir: Path, tag: str):
        self.log_dir, self.tag = Path(log_dir), tag
        self.procs: list[subprocess.Popen] = []

    def log(self, name: str) -> Path:
        return self.log_dir / f'{self.tag}_{name}.log'

    def start(self, name: str, cmd: Sequence[str], nice: int | None = None,
              rt_priority: int = 0) -> subprocess.Popen:
        """Start ``cmd`` as ``name``; ``nice``, ``rt_priority``: its niceness and
        real-time priority (best effort, ``fm_planner_ros.runtime.set_niceness``; None:
        this process's)."""
        # The child keeps its own copy of the log's file descriptor.
        with open(self.log(name), 'w') as f:
            p = subprocess.Popen(list(cmd), stdout=f, stderr=subprocess.STDOUT,
                                 start_new_session=True,
                                 preexec_fn=None if nice is None and not rt_priority else
                                 functools.partial(set_niceness, nice, rt_priority))
        self.procs.append(p)
        return p

    def start_sim(self, scenario: str, speed_factor: float = 1.0,
                  extra: Sequence[str] = ()) -> int:
        """Start the embedded simulator (``fm_planner_sim/vehicle``, log ``sim``);
        returns the UDP port the executor is to send to."""
        from fm_planner_ros.testing import free_udp_port
        from .harness import sim_command
        sp, lp = free_udp_port(), free_udp_port()
        self.start('sim', sim_command(sp, lp, scenario, speed_factor, extra), nice=HARDWARE_NICE)
        return sp

    def setpoint_stats(self) -> dict:
        """What the executor (log ``executor``) last logged it sent: ``achieved`` rate
        [Hz], interval ``p50`` / ``p99`` [ms]; NaN without such a line."""
        out = {'achieved': math.nan, 'p50': math.nan, 'p99': math.nan}
        log = self.log('executor')
        if not log.exists():
            return out
        stats = re.findall(r'SETPOINT STATS[^:]*: n=(\d+) rate=([\d.]+) Hz p50=([\d.]+) ms '
                           r'p99=([\d.]+) ms', log.read_text(errors='replace'))
        if stats:
            n, r, p50, p99 = stats[-1]
            out.update(achieved=float(r), p50=float(p50), p99=float(p99))
        return out

    def stop_all(self) -> None:
        for p in reversed(self.procs):
            _stop(p)
        self.procs.clear()

    def __enter__(self) -> 'FlightProcesses':
        return self

    def __exit__(self, *exc) -> None:
        self.stop_all()


def executor_ready(obs, timeout: float = 30.0, subscriber_timeout: float = 10.0) -> str:
    """Wait up to ``timeout`` [s] for the executor's IDLE and ``subscriber_timeout`` [s]
    for its path subscription; '' when ready, else why not."""
    if not obs.wait_state('IDLE', timeout) or not obs.wait_for_subscriber(subscriber_timeout):
        return f'executor not ready: {obs.state_names()}'
    return ''


def fly_path(obs, path, timeout: float, ready_timeout: float = 30.0,
             subscriber_timeout: float = 10.0) -> tuple[float, str]:
    """Once the executor is ready (:func:`executor_ready`), publish ``path`` and wait up
    to ``timeout`` [s] for an end state (:data:`END_STATES`). Returns (the
    ``time.monotonic()`` the path was sent [s], '') or (NaN, why it was not flown)."""
    why = executor_ready(obs, ready_timeout, subscriber_timeout)
    if why:
        return math.nan, why
    t0 = time.monotonic()
    obs.publish_path(path)
    obs.wait_state(END_STATES, timeout)
    return t0, ''


def fly_once(obs_factory, scenario: str, path, rate: float, speed_factor: float,
             params: dict, timeout: float, log_dir: Path, tag: str) -> dict:
    from fm_planner_ros.testing import wait_for
    from .harness import executor_command
    extra = ['--clock'] if speed_factor != 1.0 else []
    ex_params = dict(params)
    if speed_factor != 1.0:
        ex_params['use_sim_time'] = True
    procs = FlightProcesses(log_dir, tag)
    out = {'scenario': scenario, 'rate': rate, 'success': False, 'act': math.nan,
           'pl': math.nan, 'state': '', 'detail': '', 'track': [], 'p50': math.nan,
           'p99': math.nan, 'achieved': math.nan, 'collision': False}
    obs = None
    try:
        sp = procs.start_sim(scenario, speed_factor, extra)
        procs.start('executor', executor_command(sp, rate, ex_params))
        obs = obs_factory()
        _, why = fly_path(obs, path, timeout)
        if why:
            out['detail'] = why
            return out
        wait_for(lambda: obs.report() is not None and obs.report().result != 0, 3.0)
        st = obs.last_state
        rep = obs.report()
        out['state'] = st.state_name if st else ''
        out['detail'] = st.detail if st else ''
        out['collision'] = obs.collided()
        out['track'] = obs.sim_track()
        arrived = [r for r in obs.reports if r.result == 1]
        if arrived:
            out['act'] = float(arrived[0].elapsed)
            out['pl'] = float(arrived[0].path_length)
        out['success'] = bool(arrived) and not out['collision'] and out['state'] == 'LANDED'
        if rep is not None and rep.result == 2:
            out['detail'] = f'COLLISION: {rep.detail}'
    finally:
        procs.stop_all()
        if obs is not None:
            obs.close()
        out.update(procs.setpoint_stats())
    return out


def summarize(results: list[dict], scenario: str, rate: float) -> dict:
    from fm_planner_core.metrics import Trial, summarize as summ
    rs = [r for r in results if r['scenario'] == scenario and r['rate'] == rate]
    s = summ(Trial(r['success'], r['act'], r['pl']) for r in rs)
    fin = [r for r in rs if math.isfinite(r['p50'])]
    return {'n': s.n, 'sr': s.sr, 'act': s.act, 'pl': s.pl, 'ess': s.ess,
            'achieved': statistics.fmean(r['achieved'] for r in fin) if fin else math.nan,
            'p50': statistics.median(r['p50'] for r in fin) if fin else math.nan,
            'p99': max(r['p99'] for r in fin) if fin else math.nan,
            'collisions': sum(r['collision'] for r in rs),
            'failures': [f"{r['state']}: {r['detail']}" for r in rs if not r['success']]}


def _fmt(v, spec='.1f', unit=''):
    return '—' if not isinstance(v, (int, float)) or not math.isfinite(v) else \
        f'{v:{spec}}{unit}'


def markdown(results, scenarios, rates, args, paths, png_name, wall) -> str:
    clock = ('real time, rates are wall-clock' if args.speed_factor == 1.0
             else 'sim time via /clock, executor on use_sim_time')
    lines = ['# Executor setpoint-rate benchmark', '',
             f'Generated by `bench_rates` on {datetime.datetime.now():%Y-%m-%d %H:%M} '
             f'({platform.node()}, {os.cpu_count()} CPUs shared with other jobs), '
             f'{wall / 60:.1f} min wall time.', '',
             'Each run: a fresh `fm_planner_sim/vehicle` (PX4-protocol simulator, physics '
             '250 Hz) and `fm_planner_exec/executor` in separate processes, MAVLink over UDP, '
             'path over DDS; judged by the simulator\'s ground truth (ARRIVED, no COLLISION, '
             'executor LANDED). '
             f'Speed factor {args.speed_factor} ({clock}); '
             f'cruise {args.cruise} m/s, lookahead {args.lookahead} m, '
             f'{args.runs} runs per cell. ACT = takeoff to arrival (sim clock), PL = flown '
             'length to arrival, ESS = SR[%] / ACT[s] (the paper\'s units). Jitter = '
             'interval between consecutive setpoints as sent by the executor: median of '
             'the runs\' p50, worst of their p99.', '']
    for sc in scenarios:
        lines += [f'Paths flown: {sc.upper()} from the {paths[sc][1]}, '
                  f'{len(paths[sc][0])} waypoints.']
    lines.append('')
    for sc in scenarios:
        lines += [f'## {sc.upper()}', '',
                  '| rate [Hz] | paper SR | SR | ACT [s] | PL [m] | ESS | achieved [Hz] | '
                  'jitter p50 [ms] | jitter p99 [ms] | collisions |',
                  '|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
        for r in rates:
            s = summarize(results, sc, r)
            lines.append(
                f"| {r:g} | {PAPER_SR.get(int(r), 'not tested')} | {100 * s['sr']:.0f} % "
                f"({round(s['sr'] * s['n'])}/{s['n']}) | {_fmt(s['act'])} | {_fmt(s['pl'], '.2f')} "
                f"| {_fmt(s['ess'], '.2f')} | {_fmt(s['achieved'])} | {_fmt(s['p50'], '.2f')} | "
                f"{_fmt(s['p99'], '.2f')} | {s['collisions']} |")
        fails = [(r, f) for r in rates for f in summarize(results, sc, r)['failures']]
        if fails:
            lines += ['', 'Failed runs:', '']
            lines += [f'- {r:g} Hz: {f}' for r, f in fails]
        lines.append('')
    lines += ['"paper SR" is the paper\'s speed test (it does not say which scenario; it is '
              'repeated in both tables); the paper did not test 100 or 200 Hz.', '',
              'The paper\'s follower advanced one waypoint per setpoint tick, so its '
              'setpoint ran away from the vehicle at high rates (20 % SR at 50 Hz, 0 % at '
              '60 Hz). This executor advances by the measured position (projection onto the '
              'path, carrot moving in time, capped at the look-ahead), so the flight does not '
              'depend on the rate.', '', f'![flown trajectories]({png_name})', '']
    return '\n'.join(lines)


def plot_tracks(png: Path, scenarios, paths: dict, series, title: str) -> None:
    """One panel per scenario: true boxes, the planned path (``paths[sc]``), the goal and
    the flown tracks; ``series(sc)`` gives [(label, colour, [track, ...]), ...] (tracks
    as lists of map ENU points [m])."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle
    from fm_planner_core.scenarios import load_scenario
    fig, axes = plt.subplots(1, len(scenarios), figsize=(5 * len(scenarios), 9), squeeze=False)
    for ax, sc in zip(axes[0], scenarios):
        scen = load_scenario(sc)
        for b in scen.obstacles:
            ax.add_patch(Rectangle((b.center[0] - b.size[0] / 2, b.center[1] - b.size[1] / 2),
                                   b.size[0], b.size[1], color='tab:red', alpha=0.6))
        ax.plot([p[0] for p in paths[sc]], [p[1] for p in paths[sc]], 'k--', lw=1.5,
                label='planned', zorder=5)
        for label, colour, tracks in series(sc):
            for k, tr in enumerate(tracks):
                ax.plot([p[0] for p in tr], [p[1] for p in tr], color=colour, lw=0.8,
                        alpha=0.7, label=label if k == 0 else None)
        ax.plot(*scen.start[:2], 'go', ms=8)
        ax.plot(*scen.goal[:2], 'r*', ms=12)
        ax.set_xlim(scen.bounds.xmin - 0.5, scen.bounds.xmax + 0.5)
        ax.set_ylim(scen.bounds.ymin - 0.5, scen.bounds.ymax + 0.5)
        ax.set_aspect('equal')
        ax.grid(alpha=0.3)
        ax.set_title(f'{sc.upper()}: {title}')
        ax.set_xlabel('x (east) [m]')
        ax.set_ylabel('y (north) [m]')
        ax.legend(loc='upper right', fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def plot(results, scenarios, rates, paths, png: Path) -> None:
    import matplotlib
    cmap = matplotlib.colormaps['viridis']

    def series(sc):
        return [(f'{r:g} Hz', cmap(i / max(1, len(rates) - 1)),
                 [res['track'] for res in results
                  if res['scenario'] == sc and res['rate'] == r and res['track']])
                for i, r in enumerate(rates)]
    plot_tracks(png, scenarios, {sc: paths[sc][0] for sc in scenarios}, series,
                'flown trajectories (sim ground truth)')


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--scenarios', nargs='+', default=['s1', 's2'])
    ap.add_argument('--rates', nargs='+', type=float, default=[20, 30, 40, 50, 60, 100, 200])
    ap.add_argument('--runs', type=int, default=5)
    ap.add_argument('--speed-factor', type=float, default=1.0)
    ap.add_argument('--cruise', type=float, default=1.0, help='cruise speed [m/s]')
    ap.add_argument('--lookahead', type=float, default=1.0, help='look-ahead [m]')
    ap.add_argument('--timeout', type=float, default=90.0, help='per-flight timeout [s]')
    ap.add_argument('--out', default='docs/benchmarks/executor_rates.md')
    a = ap.parse_args(argv)
    ensure_ros_domain()
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    import rclpy
    from tqdm import tqdm
    from .harness import Observer

    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    png = out.with_suffix('.png')
    log_dir = Path(tempfile.mkdtemp(prefix='bench_rates_'))
    paths = {sc: plan(sc) for sc in a.scenarios}
    params = {'cruise_speed': a.cruise, 'lookahead': a.lookahead}
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx)
    results = []
    t0 = time.monotonic()
    jobs = [(sc, r, k) for k in range(a.runs) for sc in a.scenarios for r in a.rates]
    try:
        bar = tqdm(jobs, desc='flights', unit='flight')
        for sc, r, k in bar:
            bar.set_postfix_str(f'{sc} {r:g} Hz run {k + 1}')
            res = fly_once(lambda: Observer(ctx, name=f'bench_{len(results)}'), sc,
                           paths[sc][0], r, a.speed_factor, params, a.timeout, log_dir,
                           f'{sc}_{r:g}_{k}')
            results.append(res)
            if not res['success']:
                tqdm.write(f"{sc} {r:g} Hz run {k + 1}: FAILED ({res['state']}: "
                           f"{res['detail']}); logs in {log_dir}")
            # Write as we go: a long benchmark that dies still leaves a table.
            out.write_text(markdown(results, a.scenarios, a.rates, a, paths, png.name,
                                    time.monotonic() - t0))
    finally:
        rclpy.try_shutdown(context=ctx)
    plot(results, a.scenarios, a.rates, paths, png)
    text = markdown(results, a.scenarios, a.rates, a, paths, png.name, time.monotonic() - t0)
    out.write_text(text)
    print(text)
    print(f'wrote {out} and {png}; per-run logs in {log_dir}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
