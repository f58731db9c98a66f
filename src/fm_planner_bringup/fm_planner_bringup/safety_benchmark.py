"""Safety whatever the timing: full missions with slow planners and a saturated CPU.

Every trial is one complete mission (`mission.run_mission`) with obstacles from the
camera, the shipped LLM planner and no fallback, under one *condition*: the planner
answers 0, 3 or 10 s late (latency injection: ``llm_local.delay``, the deadline
raised by the same amount), or 0 s while every core runs a CPU hog. Scenarios: the
paper's S1, S2, obs4, obs5, T1-T3 and seeded random ones (2-8 boxes, edges 0.5-1.2 m).
Results are appended to ``results.jsonl`` as each trial ends (resumable, with commit,
model and command); ``results.md`` has one row per condition:

    collisions (must be 0), SR, ACT, holds, minimum body clearance, longest stop
    distance after a safety brake.

    python -m fm_planner_bringup.safety_benchmark --random 50 --out docs/benchmarks/safety
    python -m fm_planner_bringup.safety_benchmark --report-only --out docs/benchmarks/safety
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import os
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path

from fm_planner_core.scenarios import random_scenario, save_scenario

from .mission import MissionOptions, run_mission
from .paper_benchmark import PLAN_COLUMNS, _fmt, _plan_cells, flown_by, fly_all, start_run

PAPER_SCENARIOS = ('s1', 's2', 'obs4', 'obs5', 't1', 't2', 't3')
#: condition name -> (planner delay [s], CPU hog on every core)
CONDITIONS = {'0s': (0.0, False), '3s': (3.0, False), '10s': (10.0, False),
              '0s+hog': (0.0, True)}
RANDOM_SEED0 = 30_000
PLANNER = 'llm_local'


@dataclass(frozen=True)
class Trial:
    scenario: str
    condition: str

    @property
    def key(self) -> str:
        return f'{self.condition}|{self.scenario}'


def plan_trials(scenarios, n_random: int, conditions, out: Path) -> list[Trial]:
    names = list(scenarios)
    rnd = out / 'scenarios'
    for k in range(n_random):
        path = rnd / f'random_{RANDOM_SEED0 + k}.yaml'
        if not path.exists():
            rnd.mkdir(parents=True, exist_ok=True)
            save_scenario(random_scenario(RANDOM_SEED0 + k, (2, 8), obstacle_size=(0.5, 1.2)),
                          path)
        names.append(str(path))
    return [Trial(s, c) for c in conditions for s in names]


def _hog() -> None:  # pragma: no cover - runs in a child process until killed
    while True:
        pass


class CpuHog:
    """One busy process per core for the duration of a ``with`` block."""

    def __init__(self, enabled: bool):
        self.procs = []
        self.enabled = enabled

    def __enter__(self):
        if self.enabled:
            ctx = multiprocessing.get_context('spawn')
            self.procs = [ctx.Process(target=_hog, daemon=True)
                          for _ in range(os.cpu_count() or 1)]
            for p in self.procs:
                p.start()
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            p.kill()
        for p in self.procs:
            p.join(5)


def mission_options(trial: Trial, args, out: Path) -> MissionOptions:
    delay, _ = CONDITIONS[trial.condition]
    return MissionOptions(
        scenario=trial.scenario, planner=PLANNER, fallback='', timeout=args.timeout,
        out_dir=str(out / 'runs'), record=args.record, quiet=True,
        extra_params={'planner': {f'{PLANNER}.delay': delay, 'timeout': 10.0 + delay}})


def fly(trial: Trial, args, out: Path, prov: dict) -> dict:
    with CpuHog(CONDITIONS[trial.condition][1]):
        r = run_mission(mission_options(trial, args, out))
    # workers: how many missions shared the machine (hog trials: --hog-workers).
    hog = CONDITIONS[trial.condition][1]
    r.update(key=trial.key, condition=trial.condition,
             workers=getattr(args, 'hog_workers', 1) if hog else args.workers, **prov)
    r.pop('flown', None)
    return r


def summarize(rows: list[dict]) -> dict:
    """One condition's row of the table."""
    ok = [r for r in rows if r['outcome'] == 'SUCCESS']
    clear = [r['min_clearance'] for r in rows if r.get('min_clearance') is not None
             and math.isfinite(r['min_clearance'])]
    stops = [d for r in rows for d in r.get('stop_distances', [])]
    return {'n': len(rows), 'collisions': sum(r['outcome'] == 'COLLISION' for r in rows),
            'SR': len(ok) / len(rows) if rows else math.nan,
            'ACT': statistics.mean(r['ACT'] for r in ok) if ok else math.nan,
            'holds': sum(int(r.get('holds', 0)) for r in rows),
            'no_safe_path': sum(r['outcome'] == 'NO_SAFE_PATH' for r in rows),
            # ended otherwise: FAILED (e.g. a failsafe took over), TIMEOUT, ERROR
            'other': sum(r['outcome'] not in ('SUCCESS', 'NO_SAFE_PATH', 'COLLISION')
                         for r in rows),
            'min_clearance': min(clear) if clear else math.nan,
            'max_stop': max(stops) if stops else math.nan,
            # how many missions shared the machine (rows before --workers: 1)
            'at_once': '/'.join(str(w) for w in sorted({int(r.get('workers', 1))
                                                         for r in rows}))}


def report(results: dict[str, dict], prov: dict | None = None) -> str:
    rows = list(results.values())
    lines = ['# Safety whatever the timing', '',
             f'Command: `{prov["command"]}`' if prov else '',
             flown_by(rows) + f' Planner {PLANNER}. plans: the PlanReports '
             "of the trials; raw-valid: the model's own answer passed the collision check "
             'unrepaired; repaired: the refiner fixed it; fallback: another planner '
             'answered.', '',
             '| condition | n | collisions | SR | ACT [s] | holds | no safe path | other endings | '
             'min body clearance [m] | longest stop after a brake [m] | missions at once |'
             + PLAN_COLUMNS,
             '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|']
    for cond in CONDITIONS:
        sel = [r for r in rows if r.get('condition') == cond]
        if not sel:
            continue
        s = summarize(sel)
        lines.append(f'| {cond} | {s["n"]} | {s["collisions"]} | {100 * s["SR"]:.0f} % | '
                     f'{_fmt(s["ACT"])} | {s["holds"]} | {s["no_safe_path"]} | {s["other"]} | '
                     f'{_fmt(s["min_clearance"], 2)} | {_fmt(s["max_stop"], 2)} | '
                     f'{s["at_once"]} |{_plan_cells(sel)}')
    lines += ['', '![outcomes and minimum body clearance per condition](summary.png)',
              '', 'Per trial:', '', '| condition | scenario | outcome | ACT [s] | holds | '
              'min clearance [m] | reason |', '|---|---|---|---|---|---|---|']
    for r in sorted(rows, key=lambda r: r['key']):
        lines.append(f'| {r["condition"]} | {r["scenario"]} | {r["outcome"]} | '
                     f'{_fmt(r.get("ACT"))} | {r.get("holds", 0)} | '
                     f'{_fmt(r.get("min_clearance"), 2)} | '
                     f'{str(r.get("reason", "")).replace("|", "/")[:80]} |')
    return '\n'.join(lines) + '\n'


def plot_summary(path: Path, results: dict[str, dict]) -> None:
    """``summary.png``: outcomes per condition (stacked bars) and every mission's minimum
    body clearance (0 = contact), one column of dots per condition."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = list(results.values())
    conds = [c for c in CONDITIONS if any(r.get('condition') == c for r in rows)]
    kinds = ('SUCCESS', 'NO_SAFE_PATH', 'COLLISION', 'other')
    colours = {'SUCCESS': '#4c9a2a', 'NO_SAFE_PATH': '#e0a030', 'COLLISION': '#c0302a',
               'other': '#888888'}
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    bottom = [0] * len(conds)
    for k in kinds:
        n = [sum((r['outcome'] if r['outcome'] in kinds else 'other') == k
                 for r in rows if r.get('condition') == c) for c in conds]
        ax1.bar(conds, n, bottom=bottom, color=colours[k], label=k.lower().replace('_', ' '))
        bottom = [b + v for b, v in zip(bottom, n)]
    ax1.set_ylabel('missions')
    ax1.set_title('outcome per condition')
    ax1.legend(fontsize=8)
    for i, c in enumerate(conds):
        v = [r['min_clearance'] for r in rows if r.get('condition') == c
             and r.get('min_clearance') is not None and math.isfinite(r['min_clearance'])]
        ax2.scatter([i + 0.08 * ((k % 7) - 3) for k in range(len(v))], v, s=10,
                    color='#3060a0')
    ax2.axhline(0.0, color='#c0302a', lw=1, label='contact')
    ax2.axhline(0.5, color='#888888', lw=0.8, ls='--', label='planned 0.7 m - body 0.2 m')
    ax2.set_xticks(range(len(conds)), conds)
    ax2.set_ylabel('minimum body clearance [m]')
    ax2.set_title('closest approach to a true box, per mission')
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--out', default='out/safety_benchmark')
    ap.add_argument('--scenarios', nargs='*', default=list(PAPER_SCENARIOS))
    ap.add_argument('--random', type=int, default=50, help='seeded random scenarios')
    ap.add_argument('--conditions', nargs='*', default=list(CONDITIONS),
                    choices=list(CONDITIONS))
    ap.add_argument('--timeout', type=float, default=300.0, help='per mission [s]')
    ap.add_argument('--record', action='store_true', help='keep MCAP recordings')
    ap.add_argument('--workers', type=int, default=1,
                    help='missions flown at once (each in a ROS domain of its own; more load '
                    'on top of the condition\'s). Hog trials fly after the rest, --hog-workers '
                    'at once')
    ap.add_argument('--hog-workers', type=int, default=1,
                    help='hog trials flown at once (default 1: alone). Each brings its own '
                    'hog on every core, so more than one only adds load: every core is '
                    'saturated either way')
    ap.add_argument('--report-only', action='store_true')
    ap.add_argument('--refly-other-commits', action='store_true',
                    help='fly again the trials that another commit flew')
    return ap


def main(argv=None) -> int:
    args, out, path, results, prov = start_run(argv, build_parser(),
                                               'fm_planner_bringup.safety_benchmark')
    if not args.report_only:
        # Rows of other commits are kept (the table names every commit that flew) unless
        # --refly-other-commits: a long benchmark must survive commits made meanwhile.
        trials = [t for t in plan_trials(args.scenarios, args.random, args.conditions, out)
                  if t.key not in results or (args.refly_other_commits
                                              and results[t.key].get('commit') != prov['commit'])]
        # Hog trials last (alone unless --hog-workers): their hog already takes every core.
        calm = [t for t in trials if not CONDITIONS[t.condition][1]]
        hog = [t for t in trials if CONDITIONS[t.condition][1]]

        def flights():
            yield from fly_all(calm, args, out, prov, fly_one=fly)
            yield from fly_all(hog, args, out, prov, fly_one=fly, workers=args.hog_workers)

        for done, (t, r) in enumerate(flights(), 1):
            if r['outcome'] == 'INTERRUPTED':   # Ctrl-C / SIGTERM: stop, don't record
                print('interrupted; flown trials are kept, rerun to resume', flush=True)
                break
            results[t.key] = r
            with path.open('a') as f:
                f.write(json.dumps(r) + '\n')
            print(f'[{done}/{len(trials)}] {t.condition} {Path(t.scenario).stem}: '
                  f'{r["outcome"]} ({r["reason"][:60]})', flush=True)
    (out / 'results.md').write_text(report(results, prov))
    if results:
        plot_summary(out / 'summary.png', results)
    print(report(results, prov))
    collisions = sum(r['outcome'] == 'COLLISION' for r in results.values())
    return 1 if collisions else 0


if __name__ == '__main__':
    sys.exit(main())
