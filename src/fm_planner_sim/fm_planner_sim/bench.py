"""Protocol timing and CPU benchmark of the simulator: prints a Markdown table.

Starts ``vehicle --no-ros`` at several speed factors, flies the good executor sequence
with :class:`fm_planner_sim.testing.MavClient` (stream, OFFBOARD, arm, climb, 5 m leg,
stream stop -> failsafe -> land -> disarm) and reports each PX4 timing in *sim* seconds
next to what PX4 SITL showed (ARCHITECTURE.md), plus the process's CPU use and the speed
it really achieved.

    sim_bench [--speed-factors 1 5 10] [--runs 1]
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import time

from tqdm import tqdm

from fm_planner_ros.runtime import executable, free_udp_port
from .testing import MavClient

SITL = {'ack_ms': '~7', 'double_ack_ms': 'a few', 'armed_bit_s': '~1',
        'takeoff_s': '~2', 'failsafe_s': '~1.2', 'disarm_s': '2', 'lpn_hz': '27.5'}


def _cpu_seconds(pid: int) -> float:
    with open(f'/proc/{pid}/stat') as f:
        parts = f.read().rsplit(')', 1)[1].split()
    return (int(parts[11]) + int(parts[12])) / os.sysconf('SC_CLK_TCK')


def _sim_time(c: MavClient, wall_t: float) -> float:
    r = c.wait('LOCAL_POSITION_NED', timeout=5.0, since=wall_t)
    if r is None:
        raise RuntimeError('no LOCAL_POSITION_NED')
    return r.msg.time_boot_ms / 1000.0


def _text_time(c: MavClient, text: str, since: float, timeout: float) -> float:
    r = c.wait('STATUSTEXT', lambda m: text in m.text, timeout, since=since)
    if r is None:
        raise RuntimeError(f'no STATUSTEXT {text!r}')
    return r.t


def one_run(k: float) -> dict:
    """One scripted flight at speed factor ``k``; returns the measured numbers."""
    send, listen = free_udp_port(), free_udp_port()
    c = MavClient(send)
    p = subprocess.Popen([str(executable('fm_planner_sim', 'vehicle')), '--no-ros',
                          '--send-port', str(send), '--listen-port', str(listen),
                          '--speed-factor', str(k), '--failsafe', 'land'],
                         stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    out: dict = {}
    try:
        if not c.wait_vehicle(15.0) or c.wait('LOCAL_POSITION_NED', timeout=10.0,
                                              since=0.0) is None:
            raise RuntimeError('vehicle did not come up')
        x, y, _ = c.position()
        target = [x, y, -1.0]
        c.start_stream(lambda: tuple(target), 20.0 * k)   # 20 Hz in sim time
        time.sleep(1.0 / k)
        t = time.monotonic()
        c.command(176, 1, 6)
        time.sleep(0.1)
        acks = c.messages('COMMAND_ACK', t)
        out['double_ack_ms'] = (acks[1].t - acks[0].t) * 1e3 if len(acks) >= 2 else float('nan')
        t_arm = time.monotonic()
        c.command(400, 1)
        out['ack_ms'] = (c.messages('COMMAND_ACK', t_arm)[0].t - t_arm) * 1e3
        hb = c.wait('HEARTBEAT', lambda m: m.base_mode & 128, 5.0, since=t_arm)
        s_arm = _sim_time(c, t_arm)
        out['armed_bit_s'] = _sim_time(c, hb.t) - s_arm
        air = c.wait('EXTENDED_SYS_STATE', lambda m: m.landed_state == 2, 10.0, since=t_arm)
        out['takeoff_s'] = _sim_time(c, air.t) - s_arm
        time.sleep(2.0 / k)
        cpu0, w0 = _cpu_seconds(p.pid), time.monotonic()
        s0 = _sim_time(c, w0)
        n0 = len(c.messages('LOCAL_POSITION_NED'))
        target[:] = [x - 5.0, y, -1.0]
        time.sleep(6.0 / k)
        w1 = time.monotonic()
        s1 = _sim_time(c, w1)
        out['cpu_pct'] = 100.0 * (_cpu_seconds(p.pid) - cpu0) / (w1 - w0)
        out['speed'] = (s1 - s0) / (w1 - w0)
        out['lpn_hz'] = (len(c.messages('LOCAL_POSITION_NED')) - n0) / (s1 - s0)
        out['leg_err_m'] = max(abs(a - b) for a, b in zip(c.position(), target))
        c.stop_stream()
        t_stop = time.monotonic()
        s_stop = _sim_time(c, t_stop)
        t_fs = _text_time(c, 'Failsafe activated', t_stop, 5.0)
        out['failsafe_s'] = _sim_time(c, t_fs) - s_stop
        t_l = _text_time(c, 'Landing detected', t_fs, 20.0)
        t_d = _text_time(c, 'Disarmed by landing', t_l, 10.0)
        out['disarm_s'] = _sim_time(c, t_d) - _sim_time(c, t_l)
    finally:
        c.close()
        os.killpg(p.pid, signal.SIGINT)
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog='sim_bench', description=__doc__.split('\n')[0])
    ap.add_argument('--speed-factors', type=float, nargs='+', default=[1.0, 5.0, 10.0])
    ap.add_argument('--runs', type=int, default=1, help='runs per speed factor')
    a = ap.parse_args(argv)
    rows = {}
    jobs = [(k, r) for k in a.speed_factors for r in range(a.runs)]
    for k, _ in tqdm(jobs, desc='flights', file=sys.stderr):
        rows.setdefault(k, []).append(one_run(k))
    cols = [('ack_ms', 'ARM ACK [ms wall]'), ('double_ack_ms', '2nd SET_MODE ACK [ms wall]'),
            ('armed_bit_s', 'armed bit [s]'), ('takeoff_s', 'takeoff detected [s]'),
            ('failsafe_s', 'offboard-loss failsafe [s]'), ('disarm_s', 'landed -> disarm [s]'),
            ('lpn_hz', 'LOCAL_POSITION_NED [Hz sim]')]
    print('| quantity | PX4 SITL | ' + ' | '.join(f'k = {k:g}' for k in rows) + ' |')
    print('|---|---|' + '---|' * len(rows))
    for key, name in cols:
        vals = [statistics.median(r[key] for r in rows[k]) for k in rows]
        print(f'| {name} | {SITL[key]} | ' + ' | '.join(f'{v:.2f}' for v in vals) + ' |')
    for key, name in (('speed', 'achieved speed factor'), ('cpu_pct', 'vehicle CPU [% of a core]'),
                      ('leg_err_m', '5 m leg: error after 6 s [m]')):
        vals = [statistics.median(r[key] for r in rows[k]) for k in rows]
        print(f'| {name} | | ' + ' | '.join(f'{v:.2f}' for v in vals) + ' |')
    print('\nTimes in sim seconds from the ARM ACK (armed bit, takeoff), from the last '
          'setpoint (failsafe), from "Landing detected" (disarm); sim times read from '
          'LOCAL_POSITION_NED.time_boot_ms (±1/30 s).')
    return 0


if __name__ == '__main__':
    sys.exit(main())
