"""Benchmark: fly S1 and S2 on a real PX4 SITL and on the embedded simulator, side by side.

Each flight starts a fresh autopilot (PX4 SITL booted anew, from ``$FMP_PX4_SITL``, on
emulated motion capture as the paper's QAV250 flies on OptiTrack; or the embedded
``fm_planner_sim/vehicle``) and the executor (``config/px4_sitl.yaml`` for PX4,
``config/sim.yaml`` for the simulator) in separate processes, publishes the visibility
planner's path for the scenario (0.7 m clearance, the paper's 0.5 m altitude), and
judges from the autopilot's ground truth (SIH's HIL_STATE_QUATERNION; the simulator's
``sim/pose``) against the scenario's true boxes:

* success: arrived within 0.5 m of the goal (horizontally), no body contact, LANDED;
* body contacts: the body sphere (0.2 m) touched a box;
* max deviation: largest true distance from the path while FOLLOWING [m];
* min clearance: smallest true centre-to-box-surface distance after lift-off [m], as
  the planner's clearance (0.7 m planned; the body touches a box at 0.2 m);
* landing error: true horizontal distance of the touchdown point from the goal [m];
* relaunches: after LANDED the path is published again 8 times (as a planner that keeps
  replanning would), once per PX4 heartbeat (on the simulator: per 10 executor state
  messages, about 1 s): any re-arm or new PRE_STREAM counts;
* achieved setpoint rate: what the executor measured it sent [Hz].

Results go to ``<out dir>/results.jsonl`` as flights finish (resumable: rows of this
commit are kept, missing flights are flown), the table to ``<out>.md`` and a plot of the
true tracks beside it. Every row says which commit, autopilot and command made it.

    bench_px4 --runs 10 --out docs/benchmarks/px4_sitl.md
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import re
import shlex
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Sequence

from fm_planner_ros.runtime import (HARDWARE_NICE, HARDWARE_RT, RELAY_NICE, RELAY_RT,
                                    ensure_ros_domain, set_niceness)
from .bench_rates import FlightProcesses, executor_ready, fly_path, plan, plot_tracks

AUTOPILOTS = ('px4-sitl', 'sim')
#: Arrival tolerance [m], horizontal: the executors' goal_tolerance on PX4.
ARRIVAL = 0.5
#: After LANDED the path is published again this many times, once per replan period.
RELAUNCH_REPLANS = 8
#: The simulator's replan period in executor state messages (state_rate_hz 10 Hz in
#: config/sim.yaml: about 1 s, the planner's replan period).
REPLAN_STATE_MESSAGES = 10


def polyline_distance(p: Sequence[float], path: Sequence[Sequence[float]]) -> float:
    """Smallest distance [m] from point ``p`` to the polyline ``path``."""
    from fm_planner_core.geometry import point_segment_distance
    if len(path) == 1:
        return math.dist(p, path[0])
    return min(point_segment_distance(p, a, b) for a, b in zip(path, path[1:]))


def flight_metrics(track: Sequence[tuple[float, Sequence[float]]],
                   states: Sequence[tuple[float, str]], path, scenario) -> dict:
    """Judge one flight from its true track [(time [s], map ENU [m])] and the executor's
    state changes [(time [s], name)] (same clock for both; no I/O but reading
    config/sim.yaml)."""
    from fm_planner_sim.ground_truth import Outcome
    from fm_planner_sim.px4_vehicle import px4_judge
    from fm_planner_sim.vehicle import default_config_path, load_config
    # px4_vehicle's judge with config/sim.yaml (body radius 0.2 m, floor lowered).
    judge = px4_judge(scenario, load_config(default_config_path())['ground_truth'], ARRIVAL)
    collided = arrived = False
    for t, p in track:
        rep = judge.update(t, p)
        if rep is not None:
            collided |= rep.result == Outcome.COLLISION
            arrived |= rep.result == Outcome.ARRIVED
    collided |= judge.report.result == Outcome.COLLISION
    t_follow = next((t for t, s in states if s == 'FOLLOWING'), None)
    t_land = next((t for t, s in states if s == 'LANDING' and t_follow is not None
                   and t >= t_follow), None)
    dev = [polyline_distance(p, path) for t, p in track
           if t_follow is not None and t >= t_follow and (t_land is None or t <= t_land)]
    end = track[-1][1] if track else None
    return {
        'arrived': arrived, 'contact': collided,
        # Centre to box surface, as the planner's clearance (0.7 m planned).
        'min_clearance': judge.report.min_clearance + judge.radius,
        'max_deviation': max(dev) if dev else math.nan,
        'landing_error': (math.hypot(end[0] - scenario.goal[0], end[1] - scenario.goal[1])
                          if end is not None else math.nan),
        'act': (t_land - t_follow) if t_follow is not None and t_land is not None else math.nan,
    }


def estimate_error(estimates: Sequence[tuple], truth: Sequence, min_height: float = 0.3
                   ) -> dict:
    """How far the autopilot's own position estimate (the executor's ``vehicle/pose``,
    [(monotonic time [s], map ENU [m], ...)]) was from the truth at the same moment
    (:class:`fm_planner_sim.px4_sitl.Truth` samples, nearest in time), horizontally, while
    airborne above ``min_height`` [m]: mean and max [m] (NaN without samples). Tells a
    vehicle that misjudges where it is from one that knows and does not get there."""
    import bisect
    times = [s.time for s in truth]
    errs = []
    for t, p, *_ in estimates:
        i = bisect.bisect_left(times, t)
        if not times or i >= len(times):
            continue
        if i > 0 and t - times[i - 1] < times[i] - t:
            i -= 1
        q = truth[i].position
        if q[2] > min_height:
            errs.append(math.hypot(p[0] - q[0], p[1] - q[1]))
    return {'estimate_error_mean': statistics.fmean(errs) if errs else math.nan,
            'estimate_error_max': max(errs) if errs else math.nan}


def estimate_lag(estimates: Sequence[tuple], truth: Sequence, min_height: float = 0.3,
                 max_lag: float = 0.5, step: float = 0.01) -> float:
    """How late the autopilot's position estimate (``vehicle/pose`` samples, as in
    :func:`estimate_error`) follows the truth [s]: the delay in ``0..max_lag`` that, applied
    to the truth (interpolated linearly), leaves the smallest horizontal RMS difference,
    airborne samples only. It includes the telemetry's way to ROS (tens of ms); PX4's own
    estimator lagged 0.2-0.35 s with EKF2's default output predictor on SIH (see
    ``fm_planner_sim.px4_sitl.MOCAP_PARAMS``). NaN with too few samples."""
    import bisect
    times = [s.time for s in truth]
    if len(times) < 2:
        return math.nan

    def truth_at(t):
        i = bisect.bisect_left(times, t)
        if i <= 0 or i >= len(times):
            return None
        a, b = truth[i - 1], truth[i]
        w = (t - a.time) / (b.time - a.time) if b.time > a.time else 0.0
        return tuple(pa + w * (pb - pa) for pa, pb in zip(a.position, b.position))

    best, best_lag = math.inf, math.nan
    for k in range(int(round(max_lag / step)) + 1):
        lag = k * step
        sq, n = 0.0, 0
        for t, p, *_ in estimates:
            q = truth_at(t - lag)
            if q is None or q[2] <= min_height:
                continue
            sq += (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2
            n += 1
        if n >= 10 and sq / n < best:
            best, best_lag = sq / n, lag
    return best_lag


def _replan_period(obs, sitl, timeout: float = 10.0) -> bool:
    """One replan period of the relaunch check, as events (a fixed sleep counts the wall
    clock, which a loaded machine runs ahead of the autopilot's): PX4's next heartbeat
    (1 Hz of its own time; a re-arm shows in it) or, on the simulator, the executor's
    next :data:`REPLAN_STATE_MESSAGES` state messages. False when they did not come
    within ``timeout`` [s]."""
    from fm_planner_ros.testing import wait_for
    if sitl is not None:
        return sitl.wait_beats(1, timeout)
    with obs.lock:
        n = len(obs.states)
    return wait_for(lambda: len(obs.states) >= n + REPLAN_STATE_MESSAGES, timeout)


def _config(name: str) -> str:
    from ament_index_python.packages import get_package_share_directory
    return str(Path(get_package_share_directory('fm_planner_exec')) / 'config' / name)


def fly(autopilot: str, ctx, scenario_name: str, path, rate: float, timeout: float,
        log_dir: Path, tag: str, executor_params: dict | None = None,
        px4_params: dict | None = None) -> dict:
    """One flight; returns its result row (without provenance). ``executor_params`` /
    ``px4_params``: extra executor parameters and PX4 parameters at boot (variants)."""
    from fm_planner_core.scenarios import load_scenario
    from fm_planner_ros.testing import wait_for
    from .harness import Observer, executor_command
    sc = load_scenario(scenario_name)
    b = sc.bounds
    start = (float(path[0][0]), float(path[0][1]), 0.0)
    params = {'geofence.x': f'[{b.xmin - 0.5}, {b.xmax + 0.5}]',
              'geofence.y': f'[{b.ymin - 0.5}, {b.ymax + 0.5}]'}
    obs = Observer(ctx, name='bench_' + re.sub(r'\W', '_', tag))
    procs, sitl = FlightProcesses(log_dir, tag), None
    row = {'autopilot': autopilot, 'scenario': scenario_name, 'rate': rate, 'state': '',
           'detail': ''}
    try:
        if autopilot == 'px4-sitl':
            from fm_planner_sim.px4_sitl import MOCAP_PARAMS, Px4Sitl
            from fm_planner_sim.px4_vehicle import MocapEmulator, TruthPublisher
            sitl = Px4Sitl(params={**MOCAP_PARAMS, **(px4_params or {})},
                           log_path=procs.log('px4'), origin_enu=start, truth_rate_hz=100.0)
            sitl.add_truth_listener(TruthPublisher(obs.node, mocap=MocapEmulator()).on_truth)
            sitl.start()
            params['target_system'] = sitl.system_id
            # PX4 boots at the path's start: its local origin in the map.
            params['local_origin_enu'] = f'[{start[0]}, {start[1]}, 0.0]'
            port, config = sitl.offboard_port, 'px4_sitl.yaml'
        else:
            port, config = procs.start_sim(scenario_name), 'sim.yaml'
        cmd = executor_command(port, rate, {**params, **(executor_params or {})},
                               _config(config))
        # On PX4 the executor relays its only position source (mocap): flight-critical.
        # On the simulator it does not, and flies at the default priority.
        if sitl is not None:
            procs.start('executor', cmd, nice=RELAY_NICE, rt_priority=RELAY_RT)
        else:
            procs.start('executor', cmd, nice=0)
        if sitl is not None:
            sitl.wait_ready(120.0)
        t0, why = fly_path(obs, path, timeout, ready_timeout=60.0, subscriber_timeout=15.0)
        if why:
            row['detail'] = why
            return row
        t_end = time.monotonic()
        st = obs.last_state
        row['state'], row['detail'] = (st.state_name, st.detail) if st else ('', '')
        # Relaunch check: the path comes again, as from a planner that keeps replanning.
        if row['state'] == 'LANDED':
            if sitl is not None:
                wait_for(lambda: not sitl.armed(), 15.0)
            t_after = time.monotonic()
            for k in range(RELAUNCH_REPLANS):
                obs.publish_path(path)
                if not _replan_period(obs, sitl):
                    row['detail'] += (f'; relaunch check cut short after {k + 1} of '
                                      f'{RELAUNCH_REPLANS} replans: no '
                                      + ('PX4 heartbeat' if sitl is not None
                                         else 'executor state'))
                    break
            with obs.lock:
                after = [m.state_name for t, m in obs.states if t > t_after]
            rearmed = sitl is not None and any(b.armed for b in sitl.beats(t_after))
            row['relaunched'] = bool(rearmed or 'PRE_STREAM' in after or 'ARMING' in after)
        else:
            row['relaunched'] = False
        with obs.lock:
            states = [(t, m.state_name) for t, m in obs.states]
        if sitl is not None:
            track = [(s.time, s.position) for s in sitl.truth_track(t0) if s.time <= t_end + 3.0]
        else:
            with obs.lock:
                track = [(t, p) for t, p in obs.sim_poses if t0 <= t <= t_end + 3.0]
        row.update(flight_metrics(track, states, path, sc))
        if sitl is not None:
            with obs.lock:
                est = list(obs.vehicle_poses)
            truth = sitl.truth_track(t0)
            row.update(estimate_error(est, truth), estimate_lag=estimate_lag(est, truth))
        row['success'] = bool(row['arrived'] and not row['contact'] and row['state'] == 'LANDED')
        row['track'] = [tuple(round(v, 3) for v in p) for _, p in track[::10]]
    finally:
        procs.stop_all()
        if sitl is not None:
            sitl.stop()
        obs.close()
        row['achieved_rate'] = procs.setpoint_stats()['achieved']
    return row


#: PX4 heartbeats (1 Hz) between reaching HOLDING and the hold measurement window.
HOLD_SETTLE_BEATS = 5


#: The variant of rows written before variants existed: no extra parameters.
NO_VARIANT = {'executor': {}, 'px4': {}}


def _assignments(items: Sequence[str]) -> dict:
    """``['NAME=VALUE', ...]`` as a dict of strings (ValueError on a malformed one)."""
    out = {}
    for item in items:
        name, sep, value = item.partition('=')
        if not sep or not name.strip():
            raise ValueError(f'expected NAME=VALUE, got {item!r}')
        out[name.strip()] = value.strip()
    return out


def hold_quality(ctx, log_dir: Path, tag: str, seconds: float = 30.0,
                 estimator: str = 'mocap', px4_params: dict | None = None) -> dict:
    """PX4's own position hold: take off to 0.5 m, hold a constant setpoint for
    ``seconds`` [s]; true and estimated horizontal error from it [m]."""
    from fm_planner_sim.px4_sitl import MOCAP_PARAMS, Px4Sitl
    from fm_planner_sim.px4_vehicle import MocapEmulator, TruthPublisher
    from .harness import Observer, executor_command
    obs = Observer(ctx, name='bench_' + re.sub(r'\W', '_', tag))
    procs = FlightProcesses(log_dir, tag)
    mocap = estimator == 'mocap'
    sitl = Px4Sitl(params={**(MOCAP_PARAMS if mocap else {}), **(px4_params or {})},
                   log_path=procs.log('px4'), truth_rate_hz=100.0)
    if mocap:
        sitl.add_truth_listener(TruthPublisher(obs.node, mocap=MocapEmulator()).on_truth)
    goal = (0.0, 0.5, 0.5)
    row = {'kind': 'hold', 'autopilot': 'px4-sitl', 'estimator': estimator,
           'seconds': seconds}
    try:
        sitl.start()
        procs.start('executor', executor_command(
            sitl.offboard_port, 50.0, {'target_system': sitl.system_id, 'land_at_goal': False},
            _config('px4_sitl.yaml')), nice=RELAY_NICE, rt_priority=RELAY_RT)
        sitl.wait_ready(120.0)
        why = executor_ready(obs, 60.0, 15.0)
        if why:
            row['detail'] = why
            return row
        obs.publish_path([(0.0, 0.0, 0.5), goal])
        if not obs.wait_state('HOLDING', 120.0):
            row['detail'] = f'no hold: {obs.state_names()}'
            return row
        # HOLDING begins within goal_tolerance (0.5 m) of the point: let the vehicle
        # settle on it first (HOLD_SETTLE_BEATS heartbeats), so the window is the hold's
        # wander and not the approach.
        if not sitl.wait_beats(HOLD_SETTLE_BEATS, 3.0 * HOLD_SETTLE_BEATS + 10.0):
            row['detail'] = f'PX4 heartbeat lost before the hold: {sitl.log_tail(300)}'
            return row
        t0 = time.monotonic()
        # The measurement window in PX4's own time (its 1 Hz heartbeats), not a sleep.
        if not sitl.wait_beats(round(seconds), 3.0 * seconds + 10.0):
            row['detail'] = f'PX4 heartbeat lost during the hold: {sitl.log_tail(300)}'
            return row
        truth = [s.position for s in sitl.truth_track(t0)]
        with obs.lock:
            est = [p for t, p, _ in obs.vehicle_poses if t >= t0]
        e_t = [math.hypot(p[0] - goal[0], p[1] - goal[1]) for p in truth]
        e_e = [math.hypot(p[0] - goal[0], p[1] - goal[1]) for p in est]
        row.update(true_mean=statistics.fmean(e_t), true_max=max(e_t),
                   est_mean=statistics.fmean(e_e) if e_e else math.nan,
                   z_range=[min(p[2] for p in truth) - goal[2],
                            max(p[2] for p in truth) - goal[2]])
    finally:
        procs.stop_all()
        sitl.stop()
        obs.close()
    return row


def _cell(rows, autopilot, sc, rate):
    return [r for r in rows if r.get('kind', 'flight') == 'flight'
            and r['autopilot'] == autopilot and r['scenario'] == sc and r['rate'] == rate]


def _f(v, spec='.2f'):
    return '—' if not isinstance(v, (int, float)) or not math.isfinite(v) else f'{v:{spec}}'


def markdown(rows, autopilots, scenarios, rates, header: dict, png_name: str) -> str:
    lines = ['# PX4 SITL vs the embedded simulator: S1 and S2 at 0.5 m', '',
             f"Generated by `{header['command']}` at commit `{header['commit']}` on "
             f"{header['date']} ({platform.node()}, {os.cpu_count()} CPUs shared with other "
             f"jobs); {header['wall_min']:.0f} min wall time for the flights in this run.", '',
             'PX4: the real PX4 autopilot (SITL, SIH quadrotor, `main` 02e73e3), booted anew for '
             'every flight, estimating its state from emulated motion capture (its ground '
             'truth at 100 Hz, forwarded by the executor as VISION_POSITION_ESTIMATE, as on '
             'the paper\'s OptiTrack-tracked QAV250; `fm_planner_sim.px4_sitl.MOCAP_PARAMS`); '
             'executor `config/px4_sitl.yaml`. Simulator: `fm_planner_sim/vehicle` with '
             '`config/sim.yaml`. Both fly the visibility planner\'s path (0.7 m clearance) at '
             '0.5 m; judged from the autopilot\'s ground truth against the true boxes. '
             'Success = arrived within 0.5 m of the goal, no body (0.2 m) contact, LANDED. '
             'Targets (issue 15): SR 100 %, 0 contacts, max deviation <= 0.35 m, min '
             'clearance (centre to box surface, as the planner\'s 0.7 m) >= 0.5 m, landing '
             'error <= 0.3 m, 0 relaunches. Estimate error: PX4\'s own position estimate '
             'against its ground truth, horizontal, airborne (— for rows flown before it was '
             'recorded); estimate lag: the delay of the truth that best matches that estimate, '
             'including the telemetry\'s way to ROS.', ''] + ([f"Variant: executor {header['variant']['executor']}, PX4 "
                                  f"{header['variant']['px4']}.", '']
                                 if header.get('variant', NO_VARIANT) != NO_VARIANT else []) + [
             '| autopilot | scenario | rate [Hz] | SR | contacts | max deviation [m] '
             '(median / worst) | min clearance [m] (worst) | landing error [m] (median / '
             'worst) | relaunches | achieved rate [Hz] | estimate error [m] (mean / max) | '
             'estimate lag [s] (median) |',
             '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    for ap in autopilots:
        for sc in scenarios:
            for rate in rates:
                c = _cell(rows, ap, sc, rate)
                if not c:
                    continue
                ok = sum(bool(r.get('success')) for r in c)
                dev = [r['max_deviation'] for r in c if math.isfinite(r.get('max_deviation', math.nan))]
                clr = [r['min_clearance'] for r in c if math.isfinite(r.get('min_clearance', math.nan))]
                land = [r['landing_error'] for r in c if r.get('state') == 'LANDED'
                        and math.isfinite(r.get('landing_error', math.nan))]
                ach = [r['achieved_rate'] for r in c if math.isfinite(r.get('achieved_rate', math.nan))]
                est = [r for r in c if math.isfinite(r.get('estimate_error_mean', math.nan))]
                lag = [r['estimate_lag'] for r in c
                       if math.isfinite(r.get('estimate_lag', math.nan))]
                lines.append(
                    f"| {ap} | {sc.upper()} | {rate:g} | {100 * ok / len(c):.0f} % ({ok}/{len(c)}) "
                    f"| {sum(bool(r.get('contact')) for r in c)} "
                    f"| {_f(statistics.median(dev)) if dev else '—'} / {_f(max(dev)) if dev else '—'} "
                    f"| {_f(min(clr)) if clr else '—'} "
                    f"| {_f(statistics.median(land)) if land else '—'} / {_f(max(land)) if land else '—'} "
                    f"| {sum(bool(r.get('relaunched')) for r in c)} "
                    f"| {_f(statistics.fmean(ach), '.0f') if ach else '—'} "
                    f"| {_f(statistics.fmean(r['estimate_error_mean'] for r in est)) if est else '—'}"
                    f" / {_f(max(r['estimate_error_max'] for r in est)) if est else '—'} "
                    f"| {_f(statistics.median(lag)) if lag else '—'} |")
    holds = [r for r in rows if r.get('kind') == 'hold' and 'true_mean' in r]
    if holds:
        lines += ['', "PX4's own position hold (0.5 m, constant setpoint from the executor, "
                  'no path): horizontal error from the setpoint [m], from the truth and from '
                  "PX4's estimate; this is the floor under every deviation above.", '',
                  '| estimator | seconds | true mean | true max | estimate mean | true z '
                  'error range |', '|---|---:|---:|---:|---:|---:|']
        lines += [f"| {r['estimator']} | {r['seconds']:.0f} | {_f(r['true_mean'])} | "
                  f"{_f(r['true_max'])} | {_f(r['est_mean'])} | {_f(r['z_range'][0])} .. "
                  f"{_f(r['z_range'][1])} |" for r in holds]
    fails = [r for r in rows if r.get('kind', 'flight') == 'flight' and not r.get('success')]
    if fails:
        lines += ['', 'Failed flights:', '']
        lines += [f"- {r['autopilot']} {r['scenario'].upper()} {r['rate']:g} Hz: {r['state']} "
                  f"({r['detail'][:160]}); contact {r.get('contact')}, landing error "
                  f"{_f(r.get('landing_error', math.nan))} m" for r in fails]
    lines += ['', f'![true tracks]({png_name})', '']
    return '\n'.join(lines)


def plot(rows, autopilots, scenarios, paths, png: Path) -> None:
    colours = {'px4-sitl': 'tab:blue', 'sim': 'tab:orange'}

    def series(sc):
        return [(ap, colours.get(ap, 'k'),
                 [r['track'] for r in rows if r.get('kind', 'flight') == 'flight'
                  and r['autopilot'] == ap and r['scenario'] == sc and r.get('track')])
                for ap in autopilots]
    plot_tracks(png, scenarios, paths, series, 'true tracks, all rates')


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--autopilots', nargs='+', choices=AUTOPILOTS, default=list(AUTOPILOTS))
    ap.add_argument('--scenarios', nargs='+', default=['s1', 's2'])
    ap.add_argument('--rates', nargs='+', type=float, default=[20, 50, 200])
    ap.add_argument('--runs', type=int, default=10, help='flights per cell')
    ap.add_argument('--timeout', type=float, default=150.0, help='per-flight timeout [s]')
    ap.add_argument('--holds', type=int, default=2,
                    help="measurements of PX4's own hold per estimator (mocap, gps)")
    ap.add_argument('--executor-param', action='append', default=[], metavar='NAME=VALUE',
                    help='extra executor parameter for every flight (a variant; repeatable)')
    ap.add_argument('--px4-param', action='append', default=[], metavar='NAME=VALUE',
                    help='extra PX4 parameter at boot for every PX4 flight and hold '
                    '(a variant; repeatable)')
    ap.add_argument('--out', default='docs/benchmarks/px4_sitl.md')
    a = ap.parse_args(argv)
    try:
        variant = {'executor': _assignments(a.executor_param),
                   'px4': _assignments(a.px4_param)}
    except ValueError as e:
        ap.error(str(e))
    from fm_planner_sim.px4_sitl import unavailable_reason
    if 'px4-sitl' in a.autopilots and unavailable_reason():
        print(f'bench_px4: {unavailable_reason()}', file=sys.stderr)
        return 2
    ensure_ros_domain()
    # This process is the world around the vehicle: it emulates the motion capture PX4
    # flies on and judges from PX4's ground truth (hardware stand-ins: HARDWARE_NICE).
    set_niceness(HARDWARE_NICE, HARDWARE_RT)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    import rclpy
    from tqdm import tqdm

    out = Path(a.out)
    data_dir = out.with_suffix('')
    data_dir.mkdir(parents=True, exist_ok=True)
    log_dir = Path(tempfile.mkdtemp(prefix='bench_px4_'))     # PX4 logs: not for git
    results = data_dir / 'results.jsonl'
    from fm_planner_core.provenance import git_commit
    commit = git_commit(Path(__file__).resolve().parent, exclude=out.parent)
    command = 'bench_px4 ' + ' '.join(shlex.quote(x) for x in (argv if argv is not None
                                                              else sys.argv[1:]))
    rows = []
    if results.exists():
        rows = [json.loads(x) for x in results.read_text().splitlines() if x.strip()]
        # Rows of other commits or other variants are not this table's: flown anew.
        rows = [r for r in rows if r.get('commit') == commit
                and r.get('variant', NO_VARIANT) == variant]
    paths = {sc: plan(sc)[0] for sc in a.scenarios}
    done = {}
    for r in rows:
        k = (('hold', r['estimator']) if r.get('kind') == 'hold'
             else (r['autopilot'], r['scenario'], r['rate']))
        done[k] = done.get(k, 0) + 1
    holds = [(est, k) for k in range(a.holds) for est in ('mocap', 'gps')
             if 'px4-sitl' in a.autopilots and done.get(('hold', est), 0) <= k]
    jobs = [(ap_, sc, rate, k) for k in range(a.runs) for ap_ in a.autopilots
            for sc in a.scenarios for rate in a.rates
            if done.get((ap_, sc, rate), 0) <= k]
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx)
    t0 = time.monotonic()
    png = out.with_suffix('.png')
    header = {'commit': commit, 'command': command, 'variant': variant,
              'date': f'{datetime.datetime.now():%Y-%m-%d %H:%M}'}
    try:
        for est, k in tqdm(holds, desc='PX4 hold', unit='hold'):
            row = hold_quality(ctx, log_dir, f'hold_{est}_{k}', estimator=est,
                               px4_params=variant['px4'])
            row.update(commit=commit, command=command, run=k, model='none', variant=variant)
            rows.append(row)
            with results.open('a') as f:
                f.write(json.dumps(row) + '\n')
        bar = tqdm(jobs, desc='flights', unit='flight')
        for ap_, sc, rate, k in bar:
            bar.set_postfix_str(f'{ap_} {sc} {rate:g} Hz #{k + 1}')
            tag = f'{ap_}_{sc}_{rate:g}_{k}'
            row = fly(ap_, ctx, sc, paths[sc], rate, a.timeout, log_dir, tag,
                      variant['executor'], variant['px4'])
            row.update(commit=commit, command=command, run=k, variant=variant,
                       model='none (visibility planner path)',
                       finished=f'{datetime.datetime.now():%Y-%m-%d %H:%M:%S}')
            rows.append(row)
            with results.open('a') as f:
                f.write(json.dumps(row) + '\n')
            if not row.get('success'):
                tqdm.write(f"{tag}: FAILED ({row['state']}: {row['detail'][:120]}); "
                           f"logs in {log_dir}")
            header['wall_min'] = (time.monotonic() - t0) / 60.0
            out.write_text(markdown(rows, a.autopilots, a.scenarios, a.rates, header, png.name))
    finally:
        rclpy.try_shutdown(context=ctx)
    header['wall_min'] = (time.monotonic() - t0) / 60.0
    plot(rows, a.autopilots, a.scenarios, paths, png)
    text = markdown(rows, a.autopilots, a.scenarios, a.rates, header, png.name)
    out.write_text(text)
    print(text)
    print(f'wrote {out}, {png} and {results}; per-flight logs in {log_dir}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
