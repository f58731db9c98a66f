"""Benchmark of the small model beside its model-free baselines, in every decoding mode.

Usage::

    evaluate_llm [--model DIR] [--samples 4] [--random 500] [--paper-repeats 10]
                 [--decodings syntax collision guided]
                 [--planners llm_local corner_random corner_argmin]
                 [--baselines astar rrt greedy] [--baseline-random 100]
                 [--out docs/benchmarks/llm_small.md] [--rows out/evaluate_llm/rows.jsonl]
                 [--resume] [--card fm_planner_llm/models/fmp-planner-small/README.md]
    evaluate_llm --render docs/benchmarks/llm_small.json --out docs/benchmarks/llm_small.md
                 --card .../README.md      # re-render from the JSON, measuring nothing

Every decoding mode (:mod:`fm_planner_llm.constrained`: ``syntax``, ``collision``,
``guided``) is measured with the model (``llm_local``) and with the model-free
baselines under the same mask (``corner_random``: uniform choice of the allowed words;
``corner_argmin``: least segment + cost-to-go), all through the same parser, refiner
and selection, on two groups:

* ``paper``: each paper scenario (S1, S2, 4 and 5 obstacles) ``--paper-repeats`` times
  (seed k on repeat k, for the samples);
* ``heldout``: ``--random`` solvable random scenarios from seed
  :data:`fm_planner_llm.dataset.EVAL_SEED_BASE` on (disjoint from the training seeds
  and from the seeds of the validation-loss records, see there; scenarios the
  ``visibility`` planner cannot solve are skipped).

Metrics per mode, planner and group (``docs/benchmarks/llm_small.json``):

* ``raw_valid_greedy``: the first answer (greedy for the model; the first random walk
  for ``corner_random``), as decoded, before any repair, passes the shared checker;
* ``raw_valid_best_of_n``: the chosen of ``samples`` answers does (the backend picks a
  raw-valid one whenever there is one);
* ``system_sr``: a checked path after refinement, before any fallback;
* ``pl_ratio_raw``: the chosen answer's own path length (before shortcut/refinement)
  over the ``visibility`` optimum, mean over queries whose chosen answer is raw-valid;
* ``pl_ratio_final``: the returned path's length over the optimum, mean over successes;
* ``p50_ms``: median wall time of :func:`~fm_planner_core.planning.run_planner` [ms];
* ``raw_valid_greedy_by_obstacles``: ``raw_valid_greedy`` per obstacle count of the
  scenario (``{"<count>": [queries, fraction]}``): the issue's targets are per count, and
  the count is what the model's skill falls with;
* ``n``: queries.

Beside them, ``anatomy`` (per mode and planner, held-out and OOD groups,
:func:`anatomy`): how the first answers compare with the label, the shortest route
through the corners that training teaches (word for word, another valid route,
invalid), and where the invalid ones first leave it: what the next training lever must
fix.

Classical planners (``--baselines``) get system SR, final PL and latency on the paper
group and the first ``--baseline-random`` held-out scenarios. Per-query rows are
appended to ``--rows`` as they finish; ``--resume`` skips the queries already there
(same model weights and settings), so an interrupted run continues.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from fm_planner_core.planning import (PlanningError, PlanningProblem, create_planner,
                                      run_planner)
from fm_planner_core.scenarios import PAPER_SCENARIOS, load_scenario, random_scenario
from fm_planner_core.provenance import git_commit

from .constrained import DECODINGS
from .dataset import EVAL_SEED_BASE, OOD_SEED_BASE, VAL_SEED_BASE, label
from .prompt import dialect_answer

BASELINES = ('astar', 'rrt', 'greedy')
#: The model and its model-free baselines under the same mask.
PLANNERS = ('llm_local', 'corner_random', 'corner_argmin')
GROUPS = ('paper', 'heldout', 'ood')
METRICS = ('raw_valid_greedy', 'raw_valid_best_of_n', 'raw_valid_greedy_critique',
           'raw_valid_best_of_n_critique', 'raw_valid_by_round', 'system_sr', 'pl_ratio_raw',
           'pl_ratio_final', 'p50_ms', 'p50_ms_first_round', 'raw_valid_greedy_by_obstacles',
           'n')
#: The out-of-distribution group's scenarios: box edges [m] and counts.
OOD_SIZES = (0.5, 1.2)
OOD_OBSTACLES = (9, 10)


def heldout_problems(n: int, clearance: float, first_seed: int = EVAL_SEED_BASE,
                     n_obstacles: tuple[int, int] = (2, 8),
                     obstacle_size: float | tuple[float, float] = 1.0
                     ) -> list[tuple[str, PlanningProblem, float]]:
    """``n`` solvable held-out problems (name, problem, visibility path length [m])."""
    out = []
    vis = create_planner('visibility')
    seed = first_seed
    while len(out) < n:
        try:
            sc = random_scenario(seed, n_obstacles=n_obstacles, clearance=clearance,
                                 obstacle_size=obstacle_size)
        except RuntimeError:
            seed += 1
            continue
        problem = sc.problem(clearance=clearance)
        ref = run_planner(vis, problem, 30.0)
        if ref.ok:
            out.append((f'random_{seed}', problem, ref.length))
        seed += 1
    return out


def _mean(v: list[float]) -> float | None:
    return sum(v) / len(v) if v else None


def summarize(rows: list[dict]) -> dict[str, Any]:
    """The :data:`METRICS` of one mode/planner/group (None where undefined)."""
    n = len(rows)
    if not n:
        return {k: None for k in METRICS} | {'n': 0}
    ok = [r for r in rows if r['ok']]
    raw = [r for r in rows if r['raw_valid'] and r['raw_length'] > 0]
    greedy = [r.get('rounds_greedy') or [bool(r['greedy_raw_valid'])] for r in rows]
    anyv = [r.get('rounds_any') or [bool(r['raw_valid'])] for r in rows]
    depth = max(len(g) for g in greedy)
    by_count: dict[int, list[bool]] = {}
    for r in rows:
        if r.get('n_obstacles') is not None:  # rows of older runs lack the count
            by_count.setdefault(int(r['n_obstacles']), []).append(bool(r['greedy_raw_valid']))
    return {
        'raw_valid_greedy': sum(bool(r['greedy_raw_valid']) for r in rows) / n,
        # round 0 only: the critique rounds are reported separately
        'raw_valid_best_of_n': sum(bool(a[0]) for a in anyv) / n,
        'raw_valid_greedy_critique': sum(any(g) for g in greedy) / n,
        'raw_valid_best_of_n_critique': sum(any(a) or bool(r['raw_valid'])
                                            for a, r in zip(anyv, rows)) / n,
        'raw_valid_by_round': [sum(any(g[:k + 1]) for g in greedy) / n for k in range(depth)],
        'system_sr': len(ok) / n,
        'pl_ratio_raw': _mean([r['raw_length'] / r['ref_length'] for r in raw
                               if r['ref_length'] > 0]),
        'pl_ratio_final': _mean([r['length'] / r['ref_length'] for r in ok
                                 if r['ref_length'] > 0]),
        'p50_ms': statistics.median(1000 * r['latency'] for r in rows),
        'p50_ms_first_round': statistics.median(
            1000 * (r.get('first_round_s') or r['latency']) for r in rows),
        'raw_valid_greedy_by_obstacles': {str(k): [len(v), sum(v) / len(v)]
                                          for k, v in sorted(by_count.items())} or None,
        'n': n,
    }


def _pct(v) -> str:
    return '—' if v is None else f'{100 * v:.1f} %'


def _ratio(v) -> str:
    return '—' if v is None else f'{v:.3f}'


def markdown_tables(results: dict, baselines: dict) -> str:
    """The Markdown tables of ``llm_small.json``'s results."""
    head = ('| decoding | planner | scenarios | n | raw valid (greedy) | raw valid (best of n) '
            '| + critique (greedy / best of n) | system SR | PL raw / optimum '
            '| PL final / optimum | latency p50 [ms] (first round) |\n'
            '|---|---|---|---|---|---|---|---|---|---|---|\n')
    lines = []
    for mode, per_planner in results.items():
        for planner, per_group in per_planner.items():
            for group, s in per_group.items():
                if not s['n']:
                    continue
                crit = '—' if s.get('raw_valid_greedy_critique') is None else (
                    f"{_pct(s['raw_valid_greedy_critique'])} / "
                    f"{_pct(s['raw_valid_best_of_n_critique'])}")
                first = s.get('p50_ms_first_round')
                lines.append(
                    f"| {mode} | {planner} | {group} | {s['n']} "
                    f"| {_pct(s['raw_valid_greedy'])} | {_pct(s['raw_valid_best_of_n'])} "
                    f"| {crit} | {_pct(s['system_sr'])} | {_ratio(s['pl_ratio_raw'])} "
                    f"| {_ratio(s['pl_ratio_final'])} | {s['p50_ms']:.0f}"
                    + (f" ({first:.0f})" if first is not None else '') + ' |')
    out = head + '\n'.join(lines) + '\n'
    if baselines:
        out += ('\nClassical planners (no dialect, no mask):\n\n'
                '| planner | scenarios | n | system SR | PL final / optimum '
                '| latency p50 [ms] |\n|---|---|---|---|---|---|\n')
        for planner, per_group in baselines.items():
            for group, s in per_group.items():
                if s['n']:
                    out += (f"| {planner} | {group} | {s['n']} | {_pct(s['system_sr'])} "
                            f"| {_ratio(s['pl_ratio_final'])} | {s['p50_ms']:.0f} |\n")
    return out


def rounds_table(results: dict) -> str:
    """Greedy raw validity of ``llm_local`` after at most k critique rounds."""
    lines = []
    for mode, per_planner in results.items():
        for group, summ in per_planner.get('llm_local', {}).items():
            by = summ.get('raw_valid_by_round') if summ.get('n') else None
            if by:
                lines.append(f"| {mode} | {group} | {summ['n']} | "
                             + ' → '.join(_pct(v) for v in by) + ' |')
    if not lines:
        return ''
    return ('Greedy raw validity of `llm_local` per critique round (round 0, after <= 1, '
            '<= 2 rounds, ...):\n\n| decoding | scenarios | n | by round |\n'
            '|---|---|---|---|\n' + '\n'.join(lines) + '\n')


def obstacles_table(results: dict) -> str:
    """Greedy raw validity of ``llm_local`` per obstacle count (held-out and OOD groups)."""
    lines, counts = [], set()
    for per_planner in results.values():
        for g in ('heldout', 'ood'):
            by = (per_planner.get('llm_local', {}).get(g) or {}).get(
                'raw_valid_greedy_by_obstacles') or {}
            counts |= {int(k) for k in by}
    counts = sorted(counts)
    for mode, per_planner in results.items():
        for g in ('heldout', 'ood'):
            by = (per_planner.get('llm_local', {}).get(g) or {}).get(
                'raw_valid_greedy_by_obstacles')
            if by:
                lines.append(f'| {mode} | {g} | ' + ' | '.join(
                    f"{_pct(by[str(c)][1])} ({by[str(c)][0]})" if str(c) in by else ''
                    for c in counts) + ' |')
    if not lines:
        return ''
    return ('Greedy raw validity of `llm_local` by obstacle count (queries in brackets):\n\n'
            '| decoding | scenarios | ' + ' | '.join(f'{c} obstacles' for c in counts)
            + ' |\n|---|---|' + '---|' * len(counts) + '\n' + '\n'.join(lines) + '\n')


def _row(planner: str, decoding: str, group: str, name: str, k: int, res, ref: float,
         n_obstacles: int | None = None) -> dict:
    rep = res.report
    return {'planner': planner, 'decoding': decoding, 'group': group, 'scenario': name,
            'repeat': k, 'n_obstacles': n_obstacles, 'ok': res.ok, 'error': res.error.name, 'length': res.length,
            'ref_length': ref, 'latency': res.planning_time,
            'raw_valid': bool(res.info.get('raw_valid', False)),
            'greedy_raw_valid': bool(res.info.get('greedy_raw_valid', False)),
            'raw_length': float(rep.raw_length if rep is not None and rep.raw_valid else 0.0),
            'repaired': bool(rep is not None and rep.repaired),
            'raw_output': res.raw_output, 'greedy_output': _greedy_text(res),
            'rounds_greedy': [bool(x['greedy_raw_valid']) for x in res.info.get('rounds', ())],
            'rounds_any': [bool(x['raw_valid']) for x in res.info.get('rounds', ())],
            'first_round_s': res.info.get('first_round_s')}


def _greedy_text(res) -> str:
    """The first (greedy) answer of a query: the first of its texts, also when none was
    valid (then ``raw_output`` holds every text, the first first)."""
    texts = res.info.get('texts')
    return texts[0] if texts else (res.raw_output or '').split('\n---\n')[0]


#: Where an invalid first answer first leaves the label (:func:`anatomy`).
FIRST_WRONG = ('first_obstacle', 'first_corner', 'later')
#: How many corners an invalid first answer names, against the label.
CORNERS_VS_LABEL = ('fewer', 'same', 'more')


def anatomy(rows: list[dict], labels: dict[str, str]) -> dict[str, Any] | None:
    """Where first answers go wrong, against the label (the ``visibility`` optimum in
    the dialect, what training teaches), over the rows whose scenario has a label.

    Fractions of the rows: ``exact`` (the label word for word), ``valid_other`` (raw-valid,
    another route), ``invalid``. Of the invalid answers: ``first_wrong``, the first word
    that differs from the label (the first obstacle to pass, that obstacle's corner, or
    later), and ``corners``, fewer / as many / more corners than the label names.
    None when no row has a label.
    """
    got = [(r, labels[r['scenario']]) for r in rows
           if r.get('greedy_output') is not None and r['scenario'] in labels]
    if not got:
        return None
    n = len(got)
    kinds = dict.fromkeys(('exact', 'valid_other', 'invalid'), 0)
    wrong = dict.fromkeys(FIRST_WRONG, 0)
    corners = dict.fromkeys(CORNERS_VS_LABEL, 0)
    for r, text in got:
        out, lab = r['greedy_output'].split(), text.split()
        if r['greedy_raw_valid']:
            kinds['exact' if out == lab else 'valid_other'] += 1
            continue
        kinds['invalid'] += 1
        k = next((i for i, (a, b) in enumerate(zip(out, lab)) if a != b),
                 min(len(out), len(lab)))
        wrong[FIRST_WRONG[min(max(k, 1), 3) - 1]] += 1   # word 0 is W, 1 the first o<i>
        d = sum(w.startswith('v') for w in out) - sum(w.startswith('v') for w in lab)
        corners[CORNERS_VS_LABEL[(d > 0) - (d < 0) + 1]] += 1
    bad = kinds['invalid'] or 1
    return {'n': n, **{k: v / n for k, v in kinds.items()},
            'first_wrong': {k: v / bad for k, v in wrong.items()},
            'corners': {k: v / bad for k, v in corners.items()}}


def anatomy_table(doc: dict) -> str:
    """The first answers against the label, per mode, planner and group."""
    lines = []
    for mode, per_planner in (doc.get('anatomy') or {}).items():
        for planner, per_group in per_planner.items():
            for group, a in per_group.items():
                if a:
                    bad = a['invalid'] > 0   # else the shares of the invalid ones are moot
                    lines.append(
                        f"| {mode} | {planner} | {group} | {a['n']} | {_pct(a['exact'])} "
                        f"| {_pct(a['valid_other'])} | {_pct(a['invalid'])} | "
                        + (' / '.join(_pct(a['first_wrong'][k]) for k in FIRST_WRONG)
                           if bad else '—') + ' | '
                        + (' / '.join(_pct(a['corners'][k]) for k in CORNERS_VS_LABEL)
                           if bad else '—') + ' |')
    if not lines:
        return ''
    return ('First answers (greedy) against the label, the shortest route through the '
            'corners that training teaches: word for word, another raw-valid route, or '
            'invalid; of the invalid ones, the first word that leaves the label (the first '
            'obstacle to pass / its corner / later) and the corners named against the '
            "label's (fewer / as many / more):\n\n"
            '| decoding | planner | scenarios | n | = label | other valid | invalid '
            '| first wrong: obstacle / corner / later | corners: fewer / same / more |\n'
            '|---|---|---|---|---|---|---|---|---|\n' + '\n'.join(lines) + '\n')


def labels_of(problems) -> dict[str, str]:
    """The dialect label (``visibility`` optimum through the corners) per scenario name,
    of the (name, problem) pairs that have one."""
    out = {}
    for name, problem in problems:
        try:
            _, ids, _ = label(problem)
        except (PlanningError, ValueError):
            continue
        out[name] = dialect_answer(ids)
    return out


def _key(r: dict) -> tuple:
    return (r['planner'], r['decoding'], r['group'], r['scenario'], r['repeat'])


def _load_rows(path: Path, meta: dict) -> dict[tuple, dict]:
    """Rows of an earlier run with the same ``meta`` (model, settings), by query."""
    if not path.is_file():
        return {}
    with open(path) as f:
        lines = [json.loads(line) for line in f if line.strip()]
    if not lines or lines[0].get('meta') != meta:
        raise SystemExit(f'{path} was written with other settings or weights '
                         f'({lines[0].get("meta") if lines else "empty"}); remove it or '
                         'run without --resume')
    return {_key(r): r for r in lines[1:]}


def run(args) -> dict:
    """Measure; write ``--out`` (Markdown) and its ``.json``; return the JSON document."""
    from tqdm import tqdm

    from .backends.local import DEFAULT_MODEL_DIR, weights_sha256
    # The code measured: at the start (edits during a run don't count).
    commit = git_commit(Path(__file__).resolve().parent)
    model_dir = Path(args.model or DEFAULT_MODEL_DIR)
    sha = weights_sha256(model_dir)
    first_seed = VAL_SEED_BASE if args.validation else EVAL_SEED_BASE
    settings = {'samples': args.samples, 'temperature': args.temperature,
                'clearance': args.clearance, 'timeout_s': args.timeout,
                'paper': list(args.paper), 'paper_repeats': args.paper_repeats,
                'heldout': args.random, 'heldout_first_seed': first_seed,
                'baseline_heldout': args.baseline_random,
                'critique_rounds': args.critique_rounds, 'beam': args.beam,
                'ood': args.ood, 'ood_first_seed': OOD_SEED_BASE,
                'ood_sizes': list(OOD_SIZES), 'ood_obstacles': list(OOD_OBSTACLES)}
    meta = {'model_sha256': sha, **settings}
    rows_path = Path(args.rows)
    rows_path.parent.mkdir(parents=True, exist_ok=True)
    done = _load_rows(rows_path, meta) if args.resume else {}
    if not args.resume or not rows_path.is_file():
        rows_path.write_text(json.dumps({'meta': meta}) + '\n')
    vis = create_planner('visibility')
    problems: list[tuple[str, str, PlanningProblem, float, int]] = []
    for name in args.paper:
        problem = load_scenario(name).problem(clearance=args.clearance)
        ref = run_planner(vis, problem, 30.0)
        for k in range(args.paper_repeats):
            problems.append(('paper', name, problem, ref.length if ref.ok else 0.0, k))
    print(f'held-out problems: {args.random} from seed {first_seed} ...', flush=True)
    held = heldout_problems(args.random, args.clearance, first_seed) if args.random else []
    problems += [('heldout', name, p, ref, 0) for name, p, ref in held]
    ood = heldout_problems(args.ood, args.clearance, OOD_SEED_BASE, OOD_OBSTACLES,
                           OOD_SIZES) if args.ood else []
    problems += [('ood', name, p, ref, 0) for name, p, ref in ood]
    reused = reusable(args.reuse_baselines, settings) if args.reuse_baselines else {}

    rows: list[dict] = list(done.values())
    out_rows = open(rows_path, 'a')

    def measure(planner, pid: str, decoding: str, todo) -> None:
        for group, name, problem, ref, k in tqdm(todo, desc=f'{pid} {decoding}',
                                                 unit='query', mininterval=2.0):
            key = (pid, decoding, group, name, k)
            if key in done or (pid, decoding, group) in reused:
                continue
            planner.seed = k
            row = _row(pid, decoding, group, name, k, run_planner(planner, problem,
                                                                   args.timeout), ref,
                       len(problem.obstacles))
            rows.append(row)
            out_rows.write(json.dumps(row) + '\n')
            out_rows.flush()

    model_id = ''
    for dec in args.decodings:
        for pid in args.planners:
            kw = dict(samples=args.samples, seed=0, decoding=dec)
            if pid == 'llm_local':
                kw.update(model_path=args.model, temperature=args.temperature,
                          threads=args.threads, critique_rounds=args.critique_rounds,
                          beam=args.beam)
            planner = create_planner(pid, **kw)
            model_id = getattr(planner, 'model_id', model_id) if pid == 'llm_local' \
                else model_id
            measure(planner, pid, dec, problems)
    base_todo = [p for p in problems if p[0] == 'paper'] + \
        [p for p in problems if p[0] == 'heldout'][:args.baseline_random]
    for base in args.baselines:
        planner = create_planner(base, seed=0) if base in ('rrt', 'greedy') \
            else create_planner(base)
        measure(planner, base, 'none', base_todo)
    out_rows.close()

    results = {dec: {pid: {g: reused.get((pid, dec, g)) or summarize(
        [r for r in rows if r['planner'] == pid and r['decoding'] == dec and r['group'] == g])
        for g in GROUPS} for pid in args.planners} for dec in args.decodings}
    baselines = {b: {g: reused.get((b, 'none', g)) or summarize(
        [r for r in rows if r['planner'] == b and r['group'] == g])
        for g in GROUPS} for b in args.baselines}
    # Where the first answers go wrong (scenarios with a label: held-out and OOD).
    labels = labels_of([(name, p) for g, name, p, _, _ in problems if g != 'paper'])
    anat = {dec: {pid: {g: anatomy([r for r in rows if r['planner'] == pid and
                                    r['decoding'] == dec and r['group'] == g], labels)
                        for g in GROUPS if g != 'paper'}
                  for pid in args.planners} for dec in args.decodings}
    command = 'evaluate_llm ' + ' '.join(shlex.quote(a) for a in (args.argv or []))
    doc = {'commit': commit, 'model': str(os.path.relpath(model_dir, Path.cwd())),
           'model_id': model_id, 'model_sha256': sha, 'command': command.strip(),
           'date': time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime()),
           'machine': f'{platform.machine()}, {os.cpu_count()} CPU cores (shared), '
                      f'torch threads {args.threads or "default"}',
           'settings': settings,
           'heldout_seeds': [int(n.split('_')[1]) for n, _, _ in held[:1]]
           + [int(n.split('_')[1]) for n, _, _ in held[-1:]],
           'ood_seeds': [int(n.split('_')[1]) for n, _, _ in ood[:1]]
           + [int(n.split('_')[1]) for n, _, _ in ood[-1:]],
           'split': 'validation' if args.validation else 'heldout',
           'baselines_from': ({'file': args.reuse_baselines, 'commit': reused_doc_commit(
               args.reuse_baselines)} if reused else None),
           'metrics': {
               'raw_valid_greedy': 'first answer (greedy / first walk) collision-free '
                                   'as decoded, before any repair',
               'raw_valid_best_of_n': 'the chosen answer collision-free as decoded',
               'system_sr': 'a checked path after refinement, no fallback',
               'pl_ratio_raw': 'chosen answer length before shortcut/refine / visibility '
                               'optimum, mean over raw-valid chosen answers',
               'pl_ratio_final': 'returned path length / visibility optimum, mean over '
                                 'successes',
               'raw_valid_greedy_critique': 'the greedy answer, or the greedy answer of a '
                                            'critique-and-revise round, collision-free',
               'raw_valid_best_of_n_critique': 'some answer of some round collision-free',
               'raw_valid_by_round': 'greedy chain raw-valid after at most k critique '
                                     'rounds, k = 0, 1, ...',
               'p50_ms': 'median run_planner wall time [ms]',
               'p50_ms_first_round': 'median time to the first round\'s checked answers '
                                     '[ms] (no critique)',
               'n': 'queries'},
           'results': results, 'classical': baselines, 'anatomy': anat}
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.with_suffix('.json').write_text(json.dumps(doc, indent=1) + '\n')
    render(doc, args.out, args.card)
    print(markdown_tables(results, baselines))
    return doc


#: Settings that must agree for another run's model-free rows to be reused.
REUSE_KEYS = ('samples', 'temperature', 'clearance', 'timeout_s', 'paper', 'paper_repeats',
              'heldout', 'heldout_first_seed', 'baseline_heldout')


def reusable(path: str, settings: dict) -> dict[tuple, dict]:
    """Summaries of the model-free planners (corner baselines, classical) of an earlier
    ``llm_small.json`` with the same scenarios and settings, by (planner, decoding,
    group): they do not depend on the model, so they need not be measured again."""
    doc = json.loads(Path(path).read_text())
    old = doc['settings']
    bad = [k for k in REUSE_KEYS if old.get(k) != settings.get(k)]
    if bad:
        raise SystemExit(f'--reuse-baselines {path}: other settings ({bad})')
    out = {}
    for dec, per_planner in doc['results'].items():
        for pid, per_group in per_planner.items():
            if pid == 'llm_local':
                continue
            for g, summ in per_group.items():
                if summ.get('n'):
                    out[(pid, dec, g)] = _complete(summ)
    for pid, per_group in doc.get('classical', {}).items():
        for g, summ in per_group.items():
            if summ.get('n'):
                out[(pid, 'none', g)] = _complete(summ)
    return out


def _complete(summ: dict) -> dict:
    """An older summary with the critique metrics (model-free planners: no rounds)."""
    s = dict(summ)
    s.setdefault('raw_valid_greedy_critique', s.get('raw_valid_greedy'))
    s.setdefault('raw_valid_best_of_n_critique', s.get('raw_valid_best_of_n'))
    s.setdefault('raw_valid_by_round', [s.get('raw_valid_greedy')])
    s.setdefault('p50_ms_first_round', s.get('p50_ms'))
    s.setdefault('raw_valid_greedy_by_obstacles', None)
    return s


def reused_doc_commit(path: str) -> str:
    return json.loads(Path(path).read_text()).get('commit', 'unknown')


#: The model card's measured block lies between these lines (``--card``).
CARD_BEGIN = '<!-- evaluate_llm: begin (generated from llm_small.json) -->'
CARD_END = '<!-- evaluate_llm: end -->'


def render(doc: dict, out: str = '', card: str = '') -> None:
    """Write the Markdown report (``out``) and the model card's block (``card``) from
    the JSON document ``doc``."""
    if out:
        Path(out).write_text(markdown_report(doc))
    if card:
        path = Path(card)
        text = path.read_text()
        if CARD_BEGIN not in text or CARD_END not in text:
            raise SystemExit(f'{card}: no {CARD_BEGIN!r} ... {CARD_END!r} block')
        head, rest = text.split(CARD_BEGIN, 1)
        _, tail = rest.split(CARD_END, 1)
        s = doc['settings']
        block = (f"\n`{doc['command']}` (commit `{doc['commit'][:12]}`, weights sha256 "
                 f"`{doc['model_sha256'][:16]}…`, {doc['date']}): {s['samples']} answers per "
                 f"query, clearance {s['clearance']} m; `paper` = {len(s['paper'])} "
                 f"scenarios x {s['paper_repeats']}, `heldout` = {s['heldout']} random "
                 f"scenarios from seed {s['heldout_first_seed']}"
                 + (f", `ood` = {s['ood']} scenarios (boxes {s['ood_sizes'][0]}–"
                    f"{s['ood_sizes'][1]} m, {s['ood_obstacles'][0]}–{s['ood_obstacles'][1]} "
                    f"of them) from seed {s['ood_first_seed']}" if s.get('ood') else '')
                 + (f"; critique rounds <= {s['critique_rounds']}"
                    if s.get('critique_rounds') is not None else '')
                 + (f"; the model's first answer by beam search over {s['beam']} "
                    'hypotheses, not greedy' if s.get('beam', 1) > 1 else '') + '.\n\n'
                 + markdown_tables(doc['results'], {}) + '\n' + rounds_table(doc['results'])
                 + _then(obstacles_table(doc['results']), before='\n')
                 + _then(anatomy_table(doc), before='\n'))
        path.write_text(head + CARD_BEGIN + block + CARD_END + tail)


def _then(block: str, before: str = '', after: str = '') -> str:
    """``before + block + after``, or nothing when ``block`` is empty."""
    return before + block + after if block else ''


def markdown_report(doc: dict) -> str:
    """``llm_small.md`` from the JSON document (tables and how they were made)."""
    s = doc['settings']
    seeds = doc['heldout_seeds']
    return (
        '# Small planner model benchmark\n\n'
        'Generated by `evaluate_llm` from the numbers in the JSON document beside this file '
        '(same name, `.json`; same run). '
        f"Command: `{doc['command']}`; commit `{doc['commit']}`; model `{doc['model']}` "
        f"(weights sha256 `{doc['model_sha256'][:16]}…`); {doc['machine']}; {doc['date']}.\n\n"
        f"{s['samples']} answers per query (1 greedy + {s['samples'] - 1} at T = "
        f"{s['temperature']} for the model; {s['samples']} seeded walks for corner_random), "
        f"clearance {s['clearance']} m (surface), deadline {s['timeout_s']} s. "
        f"`paper`: {', '.join(s['paper'])}, {s['paper_repeats']} queries each; `heldout`: "
        f"{s['heldout']} solvable random scenarios, seeds {seeds[0] if seeds else '-'} to "
        f"{seeds[-1] if seeds else '-'} (from seed {s['heldout_first_seed']}"
        + (' = `VAL_SEED_BASE`, the validation split' if doc.get('split') == 'validation'
           else ' = `EVAL_SEED_BASE`') + ': '
        'disjoint from the training seeds, the validation-loss seeds and the checkpoint-'
        'selection seeds, see `fm_planner_llm/dataset.py`)'
        + (f"; `ood`: {s['ood']} solvable scenarios with box edges "
           f"{s['ood_sizes'][0]}–{s['ood_sizes'][1]} m and {s['ood_obstacles'][0]}–"
           f"{s['ood_obstacles'][1]} boxes, seeds {doc['ood_seeds'][0]} to "
           f"{doc['ood_seeds'][-1]} (`OOD_SEED_BASE`)" if s.get('ood') else '') + '.\n\n'
        + (f"**The model's first answer is beam search over {s['beam']} hypotheses** "
           '(`llm_local.beam`, its own likelihood), not greedy: the "greedy" columns of '
           '`llm_local` are that answer.\n\n' if s.get('beam', 1) > 1 else '')
        + (f"Critique and revise: at most {s['critique_rounds']} rounds "
           '(`llm_local.critique_rounds`); the `+ critique` column is the greedy answer '
           'or the greedy answer of a revision round / any answer of any round; the '
           'other raw-validity columns are the first round only. Latency: the whole '
           'query, in brackets the first round (to its checked answers, no critique).\n\n'
           if s.get('critique_rounds') is not None else '')
        + (f"The model-free planners' numbers (corner baselines, classical planners) "
           f"are reused from an earlier run with the same scenarios and settings "
           f"(`{doc['baselines_from']['file']}` of commit "
           f"`{doc['baselines_from']['commit'][:12]}`); they do not depend on the model.\n\n"
           if doc.get('baselines_from') else '')
        + markdown_tables(doc['results'], doc['classical']) + '\n'
        + rounds_table(doc['results']) + '\n'
        + _then(obstacles_table(doc['results']), after='\n')
        + _then(anatomy_table(doc), after='\n') +
        'What the mask knows in each mode (`fm_planner_llm/constrained.py`):\n\n'
        '* `syntax`: the grammar only (existing obstacle indices, at most 16 corners): the '
        'model alone.\n'
        '* `collision`: a corner may follow only if the segment to it is collision-free '
        'and the answer has not named it; `G` only when the goal is in sight. Nothing '
        'about distance to the goal: the model chooses the route, and can walk into a '
        'dead end.\n'
        '* `guided`: collision + every corner strictly closer to the goal in exact '
        'shortest-path length (Dijkstra cost-to-go) + the goal reachable within the '
        'corners left: every allowed word leads to the goal, the model only breaks '
        'ties.\n\n'
        'Planners: `llm_local` = the shipped model; `corner_random` = uniform choice among '
        'the allowed words; `corner_argmin` = the allowed word of least segment + exact '
        'cost-to-go, an oracle the `syntax` and `collision` masks do not have (under '
        '`collision` and `guided` it is the exact optimum, under `syntax` the straight '
        'line `W G`). All three go through the same parser, refiner and selection '
        '(`fm_planner_llm.sampling.select`).\n\n'
        'raw valid: the answer as decoded (before any repair) passes the shared '
        'collision checker; greedy = the first answer, best of n = the chosen one. system '
        'SR: a checked path after refinement, no fallback. PL raw: the chosen answer\'s '
        'own length (before shortcut/refinement) over the exact optimum (`visibility`), '
        'over raw-valid chosen answers; PL final: the returned path over the optimum, '
        'over successes.\n')


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--model', default='', help="model directory ('' = shipped)")
    ap.add_argument('--samples', type=int, default=4)
    ap.add_argument('--decodings', nargs='+', default=list(DECODINGS), choices=DECODINGS,
                    help='decoding modes to measure')
    ap.add_argument('--planners', nargs='+', default=list(PLANNERS), choices=PLANNERS,
                    help='the model and its model-free baselines')
    ap.add_argument('--temperature', type=float, default=0.7)
    ap.add_argument('--threads', type=int, default=1)
    ap.add_argument('--clearance', type=float, default=0.7)
    ap.add_argument('--timeout', type=float, default=10.0, help='deadline per query [s]')
    ap.add_argument('--paper', nargs='*', default=list(PAPER_SCENARIOS))
    ap.add_argument('--paper-repeats', type=int, default=10)
    ap.add_argument('--random', type=int, default=500, help='held-out random scenarios')
    ap.add_argument('--ood', type=int, default=0,
                    help='out-of-distribution scenarios (box edges 0.5-1.2 m, 9-10 boxes, '
                         'seeds from OOD_SEED_BASE)')
    ap.add_argument('--validation', action='store_true',
                    help='the random scenarios from VAL_SEED_BASE (checkpoint selection) '
                         'instead of the held-out EVAL_SEED_BASE')
    ap.add_argument('--critique-rounds', type=int, default=2,
                    help="llm_local's critique_rounds (reported per round)")
    ap.add_argument('--beam', type=int, default=1,
                    help="llm_local's beam: its first answer by beam search over this many "
                    'hypotheses (1 = greedy; the "greedy" columns are then that answer)')
    ap.add_argument('--reuse-baselines', default='', metavar='JSON',
                    help='take the model-free planners\' numbers from this earlier '
                         'llm_small.json (same scenarios and settings) instead of '
                         'measuring them again')
    ap.add_argument('--baselines', nargs='*', default=list(BASELINES),
                    help='classical planners measured beside (system SR, PL, latency)')
    ap.add_argument('--baseline-random', type=int, default=100,
                    help='held-out scenarios the classical planners run on (the first N)')
    ap.add_argument('--out', default='', help='write the Markdown report here and the '
                    'JSON document next to it (.json)')
    ap.add_argument('--rows', default='out/evaluate_llm/rows.jsonl',
                    help='per-query rows, appended as they finish')
    ap.add_argument('--resume', action='store_true',
                    help='skip the queries already in --rows (same weights and settings)')
    ap.add_argument('--card', default='',
                    help="also rewrite this model card's measured block (README.md)")
    ap.add_argument('--render', default='', metavar='JSON',
                    help='measure nothing: write --out and --card from this llm_small.json')
    args = ap.parse_args(argv)
    args.argv = sys.argv[1:] if argv is None else list(argv)
    if args.render:
        render(json.loads(Path(args.render).read_text()), args.out, args.card)
        return 0
    run(args)
    return 0


if __name__ == '__main__':
    sys.exit(main())
