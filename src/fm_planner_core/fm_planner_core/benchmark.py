"""Planner benchmark: every planner x paper scenario x seeds, plus seeded random scenarios.

Usage::

    python -m fm_planner_core.benchmark --scenarios s1 s2 obs4 obs5 --seeds 10 \\
        --random 200 --out out/bench

For each planner and scenario group it reports SR, median and p95 planning time, mean
path length PL of the successes, and PL relative to ``visibility`` (the exact
shortest path around the same clearance polygons, run on the same problem), next to
the paper's numbers where the scenario file has them. It prints the Markdown table,
writes ``results.md`` and one JSON line per trial (``results.jsonl``) into ``--out``,
and one PNG per paper scenario with every planner's path (first seed).

Why our A* is longer than the paper's 14.3 m on S1: a 4-connected grid path is a
staircase, its length is |dy| plus every sideways detour twice. Around S1's cubes it
has to reach |x| = 0.5 m + clearance (+ snapping to cell centres) and come back, so
the 0.7 m clearance costs ~2 x 0.7 m more than bare 1 m squares; the paper's 14.3 m is
what the same A* gives with *no* clearance. The benchmark measures this (A* on the
same scenarios with clearance 0) and prints it under the table instead of quoting it.

Planning time is wall-clock time of :func:`~fm_planner_core.planning.run_planner`
(validation, search, refinement, the final check) on this machine.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .geometry import DEFAULT_CLEARANCE
from .metrics import percentile
from .planning import (Planner, PlanningError, PlanningProblem, create_planner,
                       run_planner)
from .scenarios import PAPER_SCENARIOS, Scenario, load_scenario, random_scenario

#: label -> (registry id, constructor kwargs). Labels are what tables and plots show.
PLANNER_SPECS: dict[str, tuple[str, dict]] = {
    'visibility': ('visibility', {}),
    'astar': ('astar', {}),
    'astar8': ('astar', {'connectivity': 8}),
    'rrt': ('rrt', {}),
    'greedy': ('greedy', {}),
}
DEFAULT_PLANNERS = ('visibility', 'astar', 'astar8', 'rrt', 'greedy')
#: Planners whose result depends on a seed (given the trial's seed).
SEEDED = {'rrt', 'greedy'}
#: Which paper numbers (``paper: {<key>_sr, <key>_pl}`` in the scenario YAML) belong to
#: which planner label.
PAPER_KEYS = {'astar': 'astar', 'rrt': 'rrt', 'greedy': 'greedy'}
#: The paper's own planner (fine-tuned Llama-3.1-8B), shown as a reference row.
PAPER_LLM = ('llama', 'paper: FM-Planner (Llama-3.1-8B)')


@dataclass
class TrialRecord:
    """One planning query's outcome (one line of results.jsonl)."""

    planner: str
    scenario: str
    group: str
    seed: int
    ok: bool
    error: str
    time: float                 # [s]
    length: float               # [m], NaN on failure
    ref_length: float           # visibility length on the same problem [m], NaN if none
    waypoints: int
    message: str = ''
    path: list = field(default_factory=list)

    def json(self) -> dict:
        d = {k: v for k, v in self.__dict__.items() if k != 'path'}
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in d.items()}


def make_planner(label: str, seed: int) -> Planner:
    """Instantiate a planner by label (PLANNER_SPECS) or plain registry id."""
    pid, kw = PLANNER_SPECS.get(label, (label, {}))
    kw = dict(kw)
    if label in SEEDED or pid in SEEDED:
        kw['seed'] = seed
    return create_planner(pid, **kw)


def _fmt(v: float, nd: int = 2) -> str:
    return '–' if v is None or not math.isfinite(v) else f'{v:.{nd}f}'


def _pct(v: float) -> str:
    return '–' if v is None or not math.isfinite(v) else f'{100 * v:.0f} %'


def summarize_group(trials: Sequence[TrialRecord]) -> dict[str, Any]:
    ok = [t for t in trials if t.ok]
    ratios = [t.length / t.ref_length for t in ok
              if math.isfinite(t.ref_length) and t.ref_length > 0]
    times = [t.time for t in trials]
    return {
        'n': len(trials),
        'sr': len(ok) / len(trials) if trials else math.nan,
        't50': percentile(times, 50) * 1e3,
        't95': percentile(times, 95) * 1e3,
        'pl': float(np.mean([t.length for t in ok])) if ok else math.nan,
        'ratio': float(np.mean(ratios)) if ratios else math.nan,
        'ratio_max': float(np.max(ratios)) if ratios else math.nan,
        'errors': sorted({t.error for t in trials if not t.ok}),
    }


def markdown_table(records: Sequence[TrialRecord], planners: Sequence[str],
                   groups: Sequence[str], scenarios: dict[str, Scenario]) -> str:
    """The results table: one row per (scenario group, planner), paper numbers beside."""
    head = ('| scenario | planner | n | SR | paper SR | t p50 [ms] | t p95 [ms] | PL [m] '
            '| paper PL [m] | PL / visibility (mean, max) | failures |')
    lines = [head, '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|']
    for g in groups:
        paper = scenarios[g].paper if g in scenarios else {}
        for label in planners:
            rows = [r for r in records if r.group == g and r.planner == label]
            if not rows:
                continue
            s = summarize_group(rows)
            key = PAPER_KEYS.get(label)
            p_sr = paper.get(f'{key}_sr') if key else None
            p_pl = paper.get(f'{key}_pl') if key else None
            lines.append(
                f'| {g} | {label} | {s["n"]} | {_pct(s["sr"])} | '
                f'{_pct(p_sr) if p_sr is not None else "–"} | {_fmt(s["t50"], 1)} | '
                f'{_fmt(s["t95"], 1)} | {_fmt(s["pl"])} | '
                f'{_fmt(p_pl, 1) if p_pl is not None else "–"} | '
                f'{_fmt(s["ratio"], 3)}, {_fmt(s["ratio_max"], 3)} | '
                f'{", ".join(s["errors"]) or "–"} |')
        key, name = PAPER_LLM
        if f'{key}_sr' in paper:
            lines.append(f'| {g} | {name} | – | – | {_pct(paper[f"{key}_sr"])} | – | – | – | '
                         f'{_fmt(paper.get(f"{key}_pl", math.nan), 1)} | – | – |')
    return '\n'.join(lines)


def clearance_note(names: Sequence[str], clearance: float, mode: str) -> str:
    """Measure A* (4-connected) with and without clearance: explains the paper's 14.3 m."""
    rows = ['| scenario | A* 4-conn, clearance {:.2f} m [m] | A* 4-conn, bare boxes '
            '(clearance 0) [m] | paper A* PL [m] |'.format(clearance),
            '|---|---:|---:|---:|']
    for name in names:
        sc = load_scenario(name)
        with_c = run_planner(create_planner('astar'), sc.problem(clearance, mode), 30.0)
        bare = run_planner(create_planner('astar'), sc.problem(0.0, 'surface'), 30.0)
        rows.append(f'| {name} | {_fmt(with_c.length if with_c.ok else math.nan)} | '
                    f'{_fmt(bare.length if bare.ok else math.nan)} | '
                    f'{_fmt(sc.paper.get("astar_pl", math.nan), 1)} |')
    return '\n'.join(rows)


def run_trial(label: str, planner: Planner, problem: PlanningProblem, scenario: str,
              group: str, seed: int, timeout: float, ref_length: float) -> TrialRecord:
    t0 = time.perf_counter()
    res = run_planner(planner, problem, timeout)
    elapsed = time.perf_counter() - t0
    return TrialRecord(planner=label, scenario=scenario, group=group, seed=seed, ok=res.ok,
                       error=res.error.name, time=elapsed,
                       length=res.length if res.ok else math.nan, ref_length=ref_length,
                       waypoints=len(res.waypoints), message=res.message[:200],
                       path=res.path)


def parse_args(argv=None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog='python -m fm_planner_core.benchmark',
                                 description=__doc__.split('\n\n')[0])
    ap.add_argument('--scenarios', nargs='*', default=list(PAPER_SCENARIOS),
                    help='shipped scenario names or YAML paths (default: paper scenarios)')
    ap.add_argument('--seeds', type=int, default=10, help='trials per paper scenario')
    ap.add_argument('--random', type=int, default=200,
                    help='number of seeded random scenarios (2-8 obstacles)')
    ap.add_argument('--random-seed0', type=int, default=0,
                    help='seed of the first random scenario')
    ap.add_argument('--planners', nargs='*', default=list(DEFAULT_PLANNERS),
                    help=f'planner labels ({", ".join(PLANNER_SPECS)}) or registry ids')
    ap.add_argument('--clearance', type=float, default=DEFAULT_CLEARANCE,
                    help='clearance [m] (surface mode: from box faces)')
    ap.add_argument('--mode', choices=('surface', 'center'), default='surface')
    ap.add_argument('--timeout', type=float, default=30.0, help='per query [s]')
    ap.add_argument('--out', default='out/bench', help='output directory')
    ap.add_argument('--no-plots', action='store_true')
    ap.add_argument('--quiet', action='store_true', help='no progress bar')
    args = ap.parse_args(argv)
    if args.seeds < 0 or args.random < 0:
        ap.error('--seeds and --random must be >= 0')
    if not (math.isfinite(args.timeout) and args.timeout > 0):
        ap.error('--timeout must be > 0')
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    from tqdm import tqdm

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    planners = list(dict.fromkeys(args.planners))
    if 'visibility' not in planners:
        planners.insert(0, 'visibility')   # the reference for PL ratios
    else:
        planners.remove('visibility')
        planners.insert(0, 'visibility')
    skipped: dict[str, str] = {}
    for label in planners:
        try:
            make_planner(label, 0)
        except PlanningError as exc:
            skipped[label] = f'{exc.code.name}: {exc.message}'
    planners = [p for p in planners if p not in skipped]

    scenarios: dict[str, Scenario] = {}
    for name in args.scenarios:
        try:
            sc = load_scenario(name)
        except (FileNotFoundError, ValueError) as exc:
            print(f'benchmark: {exc}', file=sys.stderr)
            return 2
        scenarios[sc.name] = sc
    jobs: list[tuple[str, str, Scenario, int]] = []   # (group, scenario name, scenario, seed)
    for name, sc in scenarios.items():
        jobs += [(name, name, sc, seed) for seed in range(args.seeds)]
    for k in range(args.random):
        seed = args.random_seed0 + k
        sc = random_scenario(seed, clearance=args.clearance if args.mode == 'surface'
                             else DEFAULT_CLEARANCE)
        jobs.append(('random', sc.name, sc, seed))

    records: list[TrialRecord] = []
    cache: dict[tuple[str, int], Planner] = {}
    first_paths: dict[str, dict[str, list]] = {}
    first_lengths: dict[str, dict[str, float]] = {}
    jsonl = open(out / 'results.jsonl', 'w', encoding='utf-8')
    bar = tqdm(total=len(jobs) * len(planners), desc='benchmark', unit='plan',
               disable=args.quiet, file=sys.stderr)
    try:
        for group, name, sc, seed in jobs:
            prob = sc.problem(clearance=args.clearance, mode=args.mode)
            ref = math.nan
            for label in planners:
                key = (label, seed if label in SEEDED or
                       PLANNER_SPECS.get(label, (label,))[0] in SEEDED else 0)
                if key not in cache:
                    cache[key] = make_planner(label, seed)
                rec = run_trial(label, cache[key], prob, name, group, seed, args.timeout, ref)
                if label == 'visibility' and rec.ok:
                    ref = rec.length
                    rec.ref_length = ref
                records.append(rec)
                jsonl.write(json.dumps(rec.json()) + '\n')
                if group != 'random' and seed == 0:
                    first_paths.setdefault(name, {})[label] = rec.path
                    if rec.ok:
                        first_lengths.setdefault(name, {})[label] = rec.length
                bar.update(1)
    finally:
        bar.close()
        jsonl.close()

    groups = list(scenarios) + (['random'] if args.random else [])
    table = markdown_table(records, planners, groups, scenarios)
    paper_names = [n for n in scenarios if n in PAPER_SCENARIOS]
    note = clearance_note(paper_names, args.clearance, args.mode) if paper_names else ''
    vis_failed = {r.scenario for r in records if r.group == 'random'
                  and r.planner == 'visibility' and not r.ok}
    others_ok = sorted({f'{r.planner}@{r.scenario}' for r in records
                        if r.scenario in vis_failed and r.ok})
    plots = []
    if not args.no_plots:
        from .plotting import plot_paths
        for name, paths in first_paths.items():
            sc = scenarios[name]
            png = out / f'{name}.png'
            plot_paths(sc.problem(args.clearance, args.mode), paths, png,
                       title=f'{name}: {args.mode} clearance {args.clearance:.2f} m (seed 0)',
                       lengths=first_lengths.get(name))
            plots.append(png)

    md = ['# Planner benchmark', '',
          f'Clearance {args.clearance:.2f} m ({args.mode} mode), '
          f'{args.seeds} trials per paper scenario, '
          + (f'{args.random} random scenarios (seeds {args.random_seed0}..'
             f'{args.random_seed0 + args.random - 1}, 2-8 obstacles), ' if args.random
             else 'no random scenarios, ')
          + f'timeout {args.timeout:g} s; '
          f'{platform.machine()} / Python {platform.python_version()}, '
          f'{os.cpu_count()} CPUs.', '',
          'SR = successful queries / trials; PL = mean length of the successes; '
          'PL / visibility = per-query ratio to the exact shortest path (visibility) '
          'on the same problem. Paper numbers: Xiao et al., Tables 1-2 (flights).', '',
          table, '']
    if args.random:
        md += [f'Random scenarios where `visibility` finds no path (the generator does not '
               f'guarantee a route): {len(vis_failed)} of {args.random}; other planners '
               f'succeeded on {len(others_ok)} of them'
               + (f' ({", ".join(others_ok)})' if others_ok else '') + '.', '']
    if note:
        md += ['## Why A* is longer than the paper\'s 14.3 m', '',
               'A 4-connected path is a staircase: its length is |dy| plus each sideways '
               'detour twice. Around the cubes it must reach |x| = 0.5 m + clearance '
               '(+ snapping to 0.12 m cell centres) and come back, so clearance adds about '
               '2 x clearance on S1. Measured here (same grid, same A*):', '', note, '',
               'The paper\'s 14.3 m (S1) and 15.6 m (S2) fit bare 1 m squares.', '']
    if skipped:
        md += ['Skipped planners: ' + '; '.join(f'`{k}` ({v})' for k, v in skipped.items()), '']
    text = '\n'.join(md)
    (out / 'results.md').write_text(text + '\n', encoding='utf-8')
    print(text)
    print(f'Table: {out / "results.md"}  (per-trial data: {out / "results.jsonl"})')
    for png in plots:
        print(f'Plot:  {png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
