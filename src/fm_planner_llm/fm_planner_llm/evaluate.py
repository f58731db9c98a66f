"""Benchmark of the llm_local backend (default: the shipped small model) beside A*, RRT, greedy.

Usage::

    evaluate_llm [--model DIR] [--samples 4] [--random 500] [--paper-repeats 10]
                 [--baseline-random 500] [--out docs/benchmarks/llm_small.md]

Groups: each paper scenario (S1, S2, 4 and 5 obstacles) ``--paper-repeats`` times
(seeds 0..n-1), and ``--random`` held-out random scenarios (seeds from
:data:`fm_planner_llm.dataset.HELDOUT_SEED_BASE`, never used for training; scenarios
the ``visibility`` planner cannot solve are skipped). Metrics per planner and group:

* raw validity: the model's own waypoints, before any repair, collision-free with the
  shared checker: the chosen of n samples ("best of n") and the greedy sample alone;
* system SR: a checked path after refinement, before any fallback;
* fallback rate: queries that would go to ``fallback_planner`` (1 - SR);
* PL ratio: path length / ``visibility`` path length on the same problem (successes);
* latency: wall time of :func:`~fm_planner_core.planning.run_planner` [ms] on this
  machine (validation, generation, refinement, final check).

Prints the Markdown report, writes it to ``--out`` and one JSON line per query next
to it (``.jsonl``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

from fm_planner_core.planning import PlanningProblem, create_planner, run_planner
from fm_planner_core.scenarios import PAPER_SCENARIOS, load_scenario, random_scenario

from .dataset import HELDOUT_SEED_BASE

BASELINES = ('astar', 'rrt', 'greedy')


def _pct(v: float) -> str:
    return '—' if v != v else f'{100 * v:.1f} %'


def _q(values: list[float], q: float) -> float:
    if not values:
        return float('nan')
    s = sorted(values)
    k = min(len(s) - 1, max(0, int(round(q * (len(s) - 1)))))
    return s[k]


def heldout_problems(n: int, clearance: float, first_seed: int = HELDOUT_SEED_BASE
                     ) -> list[tuple[str, PlanningProblem, float]]:
    """``n`` solvable held-out problems with their visibility path length."""
    out = []
    vis = create_planner('visibility')
    seed = first_seed
    while len(out) < n:
        try:
            sc = random_scenario(seed, n_obstacles=(2, 8), clearance=clearance)
        except RuntimeError:
            seed += 1
            continue
        problem = sc.problem(clearance=clearance)
        ref = run_planner(vis, problem, 30.0)
        if ref.ok:
            out.append((f'random_{seed}', problem, ref.length))
        seed += 1
    return out


def summarize(rows: list[dict]) -> dict[str, Any]:
    n = len(rows)
    ok = [r for r in rows if r['ok']]
    ratios = [r['length'] / r['ref_length'] for r in ok if r['ref_length'] > 0]
    lat = [1000 * r['latency'] for r in rows]
    llm = rows and rows[0]['raw_valid'] is not None
    return {
        'n': n,
        'raw_valid': (sum(bool(r['raw_valid']) for r in rows) / n) if llm and n else float('nan'),
        'greedy_raw_valid': (sum(bool(r['greedy_raw_valid']) for r in rows) / n)
        if llm and n else float('nan'),
        'sr': len(ok) / n if n else float('nan'),
        'fallback': 1 - len(ok) / n if n else float('nan'),
        'pl_med': _q(ratios, 0.5), 'pl_mean': sum(ratios) / len(ratios) if ratios else float('nan'),
        'pl_p95': _q(ratios, 0.95), 'lat_p50': _q(lat, 0.5), 'lat_p95': _q(lat, 0.95),
    }


def markdown(rows: list[dict], planners: list[str], groups: list[str]) -> str:
    head = ('| planner | scenarios | n | raw valid (best of n) | raw valid (greedy) | system SR '
            '| fallback rate | PL / visibility (mean, median, p95) | latency p50 / p95 [ms] |\n'
            '|---|---|---|---|---|---|---|---|---|\n')
    lines = []
    for p in planners:
        for g in groups:
            sel = [r for r in rows if r['planner'] == p and r['group'] == g]
            if not sel:
                continue
            s = summarize(sel)
            lines.append(
                f"| {p} | {g} | {s['n']} | {_pct(s['raw_valid'])} | {_pct(s['greedy_raw_valid'])} "
                f"| {_pct(s['sr'])} | {_pct(s['fallback'])} "
                f"| {s['pl_mean']:.3f}, {s['pl_med']:.3f}, {s['pl_p95']:.3f} "
                f"| {s['lat_p50']:.0f} / {s['lat_p95']:.0f} |")
    return head + '\n'.join(lines) + '\n'


def run(args) -> str:
    from tqdm import tqdm
    llms = {dec: create_planner('llm_local', model_path=args.model, samples=args.samples,
                                temperature=args.temperature, threads=args.threads, seed=0,
                                decoding=dec)
            for dec in args.decodings}
    vis = create_planner('visibility')
    problems: list[tuple[str, str, PlanningProblem, float, int]] = []
    for name in args.paper:
        problem = load_scenario(name).problem(clearance=args.clearance)
        ref = run_planner(vis, problem, 30.0)
        for k in range(args.paper_repeats):
            problems.append((f'paper {name}', name, problem, ref.length if ref.ok else 0.0, k))
    held = heldout_problems(args.random, args.clearance) if args.random else []
    problems += [('held-out random', name, p, ref, 0) for name, p, ref in held]

    rows: list[dict] = []
    model_name = 'shipped' if not args.model else Path(args.model).name
    llm_labels = []
    for dec, llm in llms.items():
        label = f'llm_local ({model_name}, {dec} decoding)'
        llm_labels.append(label)
        for group, name, problem, ref, k in tqdm(problems, desc=f'llm_local {dec}',
                                                 unit='query'):
            llm.seed = k
            res = run_planner(llm, problem, args.timeout)
            rows.append({'planner': label, 'decoding': dec, 'group': group, 'scenario': name,
                         'repeat': k, 'ok': res.ok, 'error': res.error.name,
                         'length': res.length, 'ref_length': ref,
                         'latency': res.planning_time,
                         'raw_valid': bool(res.info.get('raw_valid', False)),
                         'greedy_raw_valid': bool(res.info.get('greedy_raw_valid', False)),
                         'valid_samples': res.info.get('valid_samples', 0),
                         'raw_output': res.raw_output})
    for base in args.baselines:
        n_random = 0
        for group, name, problem, ref, k in tqdm(problems, desc=base, unit='query'):
            if group == 'held-out random':
                if n_random >= args.baseline_random:
                    continue
                n_random += 1
            planner = create_planner(base, seed=k) if base in ('rrt', 'greedy') \
                else create_planner(base)
            res = run_planner(planner, problem, args.timeout)
            rows.append({'planner': base, 'group': group, 'scenario': name, 'repeat': k,
                         'ok': res.ok, 'error': res.error.name, 'length': res.length,
                         'ref_length': ref, 'latency': res.planning_time,
                         'raw_valid': None, 'greedy_raw_valid': None})
    groups = [f'paper {n}' for n in args.paper] + (['held-out random'] if held else [])
    planners = llm_labels + list(args.baselines)
    table = markdown(rows, planners, groups)
    meta = getattr(next(iter(llms.values()), None), 'model_path', '')
    report = (
        f'# Small planner model benchmark\n\n'
        f'Command: `evaluate_llm {" ".join(sys.argv[1:])}`\n\n'
        f'Model: `{os.path.relpath(meta, Path.cwd()) if meta else "?"}`, {args.samples} samples '
        f'per query (1 greedy + {args.samples - 1} at T = {args.temperature}), '
        f'clearance {args.clearance} m (surface), deadline {args.timeout} s. '
        f'Machine: {platform.machine()}, {os.cpu_count()} CPU cores (shared with other '
        f'jobs while measured), torch threads = {args.threads or "default"}, '
        f'{time.strftime("%Y-%m-%d %H:%M")}.\n\n'
        f'Paper scenarios: {args.paper_repeats} queries each (seeds 0..{args.paper_repeats - 1}); '
        f'held-out random: {len(held)} solvable scenarios from seed {HELDOUT_SEED_BASE} '
        f'(baselines: the first {min(args.baseline_random, len(held))}).\n\n'
        + table + '\n'
        'raw valid: the model\'s own waypoints (before refinement) pass the shared '
        'collision checker; best of n = the sample the backend chose. Decoding: '
        '`grammar` = the model\'s unconstrained choice among well-formed words; '
        '`visible` = the collision-aware mask of `fm_planner_llm.constrained` (only '
        'corners reachable by a free segment, from which the goal stays reachable). '
        'system SR: a checked '
        'path after refinement, before any fallback. PL / visibility: path length over the '
        'exact shortest path (visibility planner) on the same problem, successes only.\n')
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(report)
        with open(out.with_suffix('.jsonl'), 'w') as f:
            for r in rows:
                f.write(json.dumps(r) + '\n')
    return report


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--model', default='', help="model directory ('' = shipped)")
    ap.add_argument('--samples', type=int, default=4)
    ap.add_argument('--decodings', nargs='+', default=['visible', 'grammar'],
                    choices=('visible', 'grammar'),
                    help='llm_local decoding modes to measure (one table row each)')
    ap.add_argument('--temperature', type=float, default=0.7)
    ap.add_argument('--threads', type=int, default=1)
    ap.add_argument('--clearance', type=float, default=0.7)
    ap.add_argument('--timeout', type=float, default=10.0, help='deadline per query [s]')
    ap.add_argument('--paper', nargs='*', default=list(PAPER_SCENARIOS))
    ap.add_argument('--paper-repeats', type=int, default=10)
    ap.add_argument('--random', type=int, default=500, help='held-out random scenarios')
    ap.add_argument('--baselines', nargs='*', default=list(BASELINES))
    ap.add_argument('--baseline-random', type=int, default=500,
                    help='held-out scenarios the baselines run on (the first N)')
    ap.add_argument('--out', default='', help='write the Markdown report here')
    args = ap.parse_args(argv)
    print(run(args))
    return 0


if __name__ == '__main__':
    sys.exit(main())
