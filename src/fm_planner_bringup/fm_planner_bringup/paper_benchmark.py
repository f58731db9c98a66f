"""The paper's evaluation, flown end to end through the full stack in the simulator.

Every trial is one complete mission (`mission.run_mission`): simulator, camera, detector,
planner, executor and recorder as separate processes, obstacles from the camera. Results
are appended to ``results.jsonl`` as each trial ends, so an interrupted run resumes where
it stopped; the Markdown tables (with the paper's numbers beside ours) and plots are
regenerated from that file.

    python -m fm_planner_bringup.paper_benchmark --tables table1 table3 --trials 10
    python -m fm_planner_bringup.paper_benchmark --report-only      # tables from results

Tables:
  table1    every planner x S1/S2 (ACT, PL, SR, ESS)                          [paper Table 1]
  table2    2-5 obstacles (s1, s2, obs4, obs5) for the shipped LLM and A*     [paper Table 2]
  table3    setpoint rates 20-60 Hz and 100, 200 Hz on S1 (shipped LLM)       [paper Table 3]
  physical  tasks T1-T3 with the vision node in the loop (ACT, RT)            [paper Table 4]
  random    seeded random scenarios (2-8 obstacles), SR and ESS per planner
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path

from fm_planner_core.metrics import Trial, summarize
from fm_planner_core.scenarios import load_scenario, random_scenario, save_scenario

from .mission import MissionOptions, run_mission

PLANNERS = ('llm_local', 'astar', 'rrt', 'greedy', 'visibility')
RATES = (20, 30, 40, 50, 60, 100, 200)
TABLE2_PLANNERS = ('llm_local', 'astar')
#: The paper's numbers (Llama-3.1-8B-Instruct unless named) for the tables' side columns.
PAPER = {
    'table1': {('llama', 's1'): (1.0, 80, 14.3, 1.25), ('llama', 's2'): (1.0, 90, 16.1, 1.111),
               ('astar', 's1'): (1.0, 80, 14.3, 1.25), ('astar', 's2'): (1.0, 87, 15.6, 1.115),
               ('rrt', 's1'): (0.5, 84, 15.0, 0.595), ('rrt', 's2'): (0.9, 84, 15.0, 1.071)},
    'table2': {'s1': (1.0, 80, 14.3), 's2': (1.0, 90, 16.1), 'obs4': (0.9, 100, 17.9),
               'obs5': (0.9, 110, 19.7)},
    'table3': {20: 1.0, 30: 1.0, 40: 1.0, 50: 0.2, 60: 0.0},
    'physical': {'t1': (25, 9.6), 't2': (23, 9.8), 't3': (20, 9.4)},
}


@dataclass(frozen=True)
class Cell:
    """One trial to fly."""

    table: str
    planner: str
    scenario: str
    rate: float
    trial: int

    @property
    def key(self) -> str:
        return f'{self.table}|{self.planner}|{self.scenario}|{self.rate:g}|{self.trial}'


def plan_cells(tables, trials: int, n_random: int, planners, out: Path) -> list[Cell]:
    cells: list[Cell] = []
    for t in range(trials):
        if 'table1' in tables:
            cells += [Cell('table1', p, s, 20, t) for s in ('s1', 's2') for p in planners]
        if 'table2' in tables:
            # S1 and S2 with the same planner and rate are Table 1's trials: not flown twice.
            scen = ('obs4', 'obs5') if 'table1' in tables else ('s1', 's2', 'obs4', 'obs5')
            cells += [Cell('table2', p, s, 20, t) for s in scen
                      for p in TABLE2_PLANNERS if p in planners]
        if 'table3' in tables:
            cells += [Cell('table3', 'llm_local', 's1', r, t) for r in RATES]
        if 'physical' in tables:
            cells += [Cell('physical', 'llm_local', s, 20, t) for s in ('t1', 't2', 't3')]
    if 'random' in tables:
        rnd = out / 'scenarios'
        rnd.mkdir(parents=True, exist_ok=True)
        for seed in range(n_random):
            path = rnd / f'random_{seed}.yaml'
            if not path.exists():
                save_scenario(random_scenario(10_000 + seed), path)
            cells += [Cell('random', p, str(path), 20, 0) for p in planners]
    return cells


def load_results(path: Path) -> dict[str, dict]:
    done = {}
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                r = json.loads(line)
                done[r['key']] = r
            except (json.JSONDecodeError, KeyError):
                continue  # a line cut by a kill: the trial is flown again
    return done


def fly(cell: Cell, args, out: Path) -> dict:
    opt = MissionOptions(scenario=cell.scenario, planner=cell.planner,
                         fallback=args.fallback if cell.planner.startswith(('llm', 'vlm')) else '',
                         setpoint_rate=cell.rate, speed_factor=args.speed_factor,
                         timeout=args.timeout, out_dir=str(out / 'runs'),
                         record=args.record, quiet=True)
    r = run_mission(opt)
    r.update(key=cell.key, table=cell.table, trial=cell.trial)
    return r


def _fmt(v, digits=1):
    return '–' if v is None or (isinstance(v, float) and not math.isfinite(v)) else f'{v:.{digits}f}'


def _summ(rows):
    s = summarize(Trial(r['outcome'] == 'SUCCESS', r['ACT'] or math.nan, r['PL'] or math.nan)
                  for r in rows)
    rts = [r['reasoning_time'] for r in rows if r.get('reasoning_time') is not None]
    return s, (statistics.median(rts) if rts else math.nan)


def report(results: dict[str, dict], out: Path) -> str:
    by = {}
    for r in results.values():
        by.setdefault(r['table'], []).append(r)
    md = ['# Paper evaluation, flown through the full stack', '',
          'Generated by `python -m fm_planner_bringup.paper_benchmark` from '
          f'`{out / "results.jsonl"}` ({len(results)} trials). Obstacles come from the '
          'synthetic camera and the depth detector. ACT is takeoff to arrival [s], PL the '
          'flown length [m], ESS = SR[%]/ACT[s], RT the time from goal to first path [s].', '']
    if 'table1' in by:
        md += ['## Table 1: planners on S1 and S2', '',
               '| planner | scenario | n | SR | ACT [s] | PL [m] | ESS | RT [s] | paper SR / ACT / PL / ESS |',
               '|---|---|---|---|---|---|---|---|---|']
        for (p, s), rows in sorted(_group(by['table1'], 'planner', 'scenario').items()):
            sm, rt = _summ(rows)
            ref = PAPER['table1'].get(('llama' if p == 'llm_local' else p, s))
            refs = (f'{100 * ref[0]:.0f} % / {ref[1]} / {ref[2]} / {ref[3]}' if ref else '–')
            md.append(f'| {p} | {s} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | '
                      f'{_fmt(sm.pl)} | {_fmt(sm.ess, 3)} | {_fmt(rt, 2)} | {refs} |')
        md.append('')
    if 'table2' in by:
        # S1 and S2 come from Table 1's trials when they were flown there.
        rows2 = by['table2'] + [r for r in by.get('table1', [])
                                if r['planner'] in TABLE2_PLANNERS]
        md += ['## Table 2: number of obstacles', '',
               'S1 and S2 rows are Table 1\'s trials (same planner, fallback and rate).', '',
               '| planner | scenario | n | SR | ACT [s] | PL [m] | ESS | paper (Llama) SR / ACT / PL |',
               '|---|---|---|---|---|---|---|---|']
        for (p, s), rows in sorted(_group(rows2, 'planner', 'scenario').items()):
            sm, _ = _summ(rows)
            ref = PAPER['table2'].get(s)
            md.append(f'| {p} | {s} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | '
                      f'{_fmt(sm.pl)} | {_fmt(sm.ess, 3)} | '
                      f'{f"{100 * ref[0]:.0f} % / {ref[1]} / {ref[2]}" if ref else "–"} |')
        md.append('')
    if 'table3' in by:
        md += ['## Table 3: setpoint rate (S1, shipped LLM)', '',
               '| rate [Hz] | n | SR | ACT [s] | PL [m] | paper SR |', '|---|---|---|---|---|---|']
        for (rate,), rows in sorted(_group(by['table3'], 'setpoint_rate_hz').items()):
            sm, _ = _summ(rows)
            ref = PAPER['table3'].get(int(rate))
            md.append(f'| {rate:g} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | '
                      f'{_fmt(sm.pl)} | {f"{100 * ref:.0f} %" if ref is not None else "–"} |')
        md.append('')
    if 'physical' in by:
        md += ['## Physical tasks T1-T3 (vision in the loop, simulated room)', '',
               '| task | n | success | ACT [s] | RT [s] | paper ACT / RT |', '|---|---|---|---|---|---|']
        for (s,), rows in sorted(_group(by['physical'], 'scenario').items()):
            sm, rt = _summ(rows)
            ref = PAPER['physical'].get(s)
            md.append(f'| {s} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | {_fmt(rt, 2)} | '
                      f'{f"{ref[0]} s / {ref[1]} s" if ref else "–"} |')
        md.append('')
    if 'random' in by:
        md += ['## Seeded random scenarios (2-8 obstacles, obstacles from the camera)', '',
               '| planner | n | SR | ACT [s] | PL [m] | ESS |', '|---|---|---|---|---|---|']
        for (p,), rows in sorted(_group(by['random'], 'planner').items()):
            sm, _ = _summ(rows)
            md.append(f'| {p} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | {_fmt(sm.pl)} | '
                      f'{_fmt(sm.ess, 3)} |')
        md.append('')
    fails = [r for r in results.values() if r['outcome'] != 'SUCCESS']
    if fails:
        md += ['## Failed trials', '', '| trial | outcome | reason |', '|---|---|---|']
        md += [f'| {r["key"].replace("|", " / ")} | {r["outcome"]} | '
               f'{r["reason"].splitlines()[0][:120].replace("|", "/")} |'
               for r in sorted(fails, key=lambda r: r['key'])]
        md.append('')
    return '\n'.join(md)


def _group(rows, *fields):
    g = {}
    for r in rows:
        g.setdefault(tuple(r[f] for f in fields), []).append(r)
    return g


def plot_trials(results: dict[str, dict], out: Path) -> list[Path]:
    """One PNG per (table, scenario): every trial's flown path, coloured by planner."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle
    written = []
    groups = _group(list(results.values()), 'table', 'scenario')
    colours = dict(zip(PLANNERS, ('tab:purple', 'tab:green', 'tab:orange', 'tab:brown',
                                  'tab:blue')))
    for (table, scen), rows in sorted(groups.items()):
        if table == 'random':
            continue
        sc = load_scenario(scen)
        fig, ax = plt.subplots(figsize=(4.5, 8.5))
        for o in sc.obstacles:
            ax.add_patch(Rectangle(o.lo[:2], o.size[0], o.size[1], fc='0.5', ec='k'))
        seen = set()
        for r in rows:
            traj = r.get('flown') or []
            if len(traj) < 2:
                continue
            c = colours.get(r['planner'], 'k')
            lbl = r['planner'] if r['planner'] not in seen else None
            seen.add(r['planner'])
            ax.plot([p[0] for p in traj], [p[1] for p in traj], color=c, lw=0.9,
                    alpha=0.8 if r['outcome'] == 'SUCCESS' else 0.3, label=lbl)
        ax.plot(*sc.start[:2], 'o', color='tab:blue')
        ax.plot(*sc.goal[:2], '*', color='tab:red', ms=12)
        b = sc.bounds
        ax.set_xlim(b.xmin - 0.3, b.xmax + 0.3)
        ax.set_ylim(b.ymin - 0.3, b.ymax + 0.3)
        ax.set_aspect('equal')
        ax.grid(lw=0.3)
        ax.set_title(f'{table}: {scen}', fontsize=9)
        if seen:
            ax.legend(fontsize=7)
        p = out / f'{table}_{scen}.png'
        fig.tight_layout()
        fig.savefig(p, dpi=100)
        plt.close(fig)
        written.append(p)
    return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--tables', nargs='+', default=['table1', 'table2', 'table3', 'physical',
                                                    'random'])
    ap.add_argument('--trials', type=int, default=10, help='trials per cell (paper: 10)')
    ap.add_argument('--random', type=int, default=200, help='random scenarios (table random)')
    ap.add_argument('--planners', nargs='+', default=list(PLANNERS))
    ap.add_argument('--fallback', default='astar', help='fallback of the LLM planners')
    ap.add_argument('--speed-factor', type=float, default=1.0)
    ap.add_argument('--timeout', type=float, default=240.0, help='per mission [s]')
    ap.add_argument('--record', action='store_true', help='keep an MCAP of every trial')
    ap.add_argument('--out', default='docs/benchmarks/paper')
    ap.add_argument('--report-only', action='store_true')
    args = ap.parse_args(argv)
    # A DDS domain of its own (unless the user chose one): flights must not hear any other
    # ROS graph on this host, e.g. a demo or a second benchmark.
    os.environ.setdefault('ROS_DOMAIN_ID', str(100 + os.getpid() % 100))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    res_path = out / 'results.jsonl'
    results = load_results(res_path)
    if not args.report_only:
        from tqdm import tqdm
        cells = [c for c in plan_cells(args.tables, args.trials, args.random, args.planners, out)
                 if c.key not in results]
        with open(res_path, 'a', encoding='utf-8') as f:
            for cell in tqdm(cells, desc='missions', unit='flight', file=sys.stderr):
                r = fly(cell, args, out)
                if r['outcome'] == 'INTERRUPTED':  # Ctrl-C / SIGTERM: stop, don't record
                    print('interrupted; flown trials are kept, rerun to resume',
                          file=sys.stderr)
                    break
                results[cell.key] = r
                f.write(json.dumps(r) + '\n')
                f.flush()
    md = report(results, out)
    (out / 'results.md').write_text(md + '\n')
    plots = plot_trials(results, out)
    print(md)
    print(f'\nresults: {res_path}\ntables: {out / "results.md"}\nplots: '
          + ', '.join(str(p) for p in plots))
    return 0


if __name__ == '__main__':
    sys.exit(main())
