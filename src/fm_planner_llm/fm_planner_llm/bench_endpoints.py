"""Benchmark: the paper's Table 1 protocol over every configured endpoint.

For each endpoint in ``config/endpoints.yaml`` (skipped, and said so, when its key
or server is missing), for the shipped small model served as GGUF by a local
llama.cpp server, and for the classical planners: scenarios S1 and S2 x 10 trials,
planned through :func:`fm_planner_core.planning.run_planner` exactly as the planner
node does. Per row:

* SR — the planner's own success rate (refined path passes the checker; no fallback),
* PL — mean length of the successful paths [m],
* latency p50/p95 — planning ("reasoning") time per query on this machine [s],
* raw valid — the model's own waypoints, before any repair, collision-free,
* fallback — share of trials that needed the fallback planner (A*),

with the paper's SR and PL beside them. Writes Markdown (default
``docs/benchmarks/endpoints.md``) and prints it.

``--record-dir D`` stores every model call in ``D/<endpoint>.jsonl``; ``--replay-dir
D`` answers from those files, so a run against paid APIs can be repeated offline.

Usage::

    python -m fm_planner_llm.bench_endpoints                   # all, 10 trials
    python -m fm_planner_llm.bench_endpoints --only local --trials 3
    python -m fm_planner_llm.bench_endpoints --list
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import httpx

from fm_planner_core.metrics import percentile
from fm_planner_core.planning import PlanningError, create_planner, run_planner
from fm_planner_core.scenarios import load_scenario

from .constrained import DEFAULT_DECODING
from .endpoints import EndpointConfig, load_endpoints

#: Paper Table 1: SR [%] and PL [m] for 2 obstacles (S1) and 3 obstacles (S2).
PAPER = {
    'meta/llama-3.1-8b-instruct': {'s1': (100, 14.3), 's2': (100, 16.1)},
    'deepseek-ai/deepseek-r1': {'s1': (0, None), 's2': (0, None)},
    'qwen/qwen2.5-coder-7b-instruct': {'s1': (90, 16.1), 's2': (100, 18.2)},
    'qwen/qwen2.5-coder-32b-instruct': {'s1': (90, 15.4), 's2': (80, 15.5)},
    'google/gemma-2-9b-it': {'s1': (70, 15.7), 's2': (60, 16.1)},
    'google/gemma-2-27b-it': {'s1': (80, 15.7), 's2': (80, 17.2)},
    'nv-mistralai/mistral-nemo-12b-instruct': {'s1': (50, 14.8), 's2': (60, 18.8)},
    'mistralai/mistral-small-24b-instruct': {'s1': (70, 14.8), 's2': (70, 17.7)},
    'astar': {'s1': (100, 14.3), 's2': (100, 15.6)},
    'rrt': {'s1': (50, 15.0), 's2': (90, 15.0)},
    'greedy': {'s1': (50, 14.3), 's2': (100, 15.6)},
}
CLASSICAL = ('astar', 'rrt', 'greedy', 'visibility')


@dataclass
class Row:
    label: str
    model: str
    scenario: str
    status: str = 'ran'
    n: int = 0
    sr: float = math.nan
    pl: float = math.nan
    p50: float = math.nan
    p95: float = math.nan
    raw_valid: float = math.nan
    fallback: float = math.nan
    tokens: float = math.nan
    notes: list = field(default_factory=list)


def _raw_valid(problem, result) -> bool:
    """The backend's own waypoints, before any repair, are collision-free (LLM
    backends report it per sample; the first sample counts)."""
    from .refine import raw_valid
    flags = result.info.get('raw_valid')
    if isinstance(flags, bool):          # llm_local: of the chosen answer
        return flags
    if flags:                            # llm_openai: per answer
        return bool(flags[0])
    pts = result.waypoints or result.info.get('primary_waypoints') or []
    return len(pts) >= 2 and raw_valid(problem, pts)


def run_trials(planner_factory, label: str, model: str, scenario: str, trials: int,
               timeout: float, progress: bool = True) -> Row:
    """Run ``trials`` queries of ``scenario``; the fallback is A* (as in the node)."""
    from tqdm import tqdm
    problem = load_scenario(scenario).problem()
    fallback = create_planner('astar')
    row = Row(label, model, scenario, n=trials)
    ok, lengths, lat, raw, fb, tokens, replayed = 0, [], [], 0, 0, [], 0
    errors: dict[str, int] = {}
    it = tqdm(range(trials), desc=f'{label} {scenario}', leave=False, disable=not progress,
              file=sys.stderr)
    for i in it:
        planner = planner_factory(i)
        res = run_planner(planner, problem, timeout)
        if res.info.get('replayed'):
            # offline re-run: report the latency the model had when recorded
            replayed += 1
            lat.append(float(res.info.get('latency_total_s', res.planning_time)))
        else:
            lat.append(res.planning_time)
        usage = res.info.get('usage') or {}
        if usage:
            tokens.append(float(usage.get('completion_tokens') or 0))
        raw += _raw_valid(problem, res)
        if res.ok:
            ok += 1
            lengths.append(res.length)
        else:
            errors[res.error.name] = errors.get(res.error.name, 0) + 1
            fb_res = run_planner(fallback, problem, timeout)
            fb += fb_res.ok
        close = getattr(planner, 'close', None)
        if close:
            close()
    row.sr = 100.0 * ok / trials
    row.pl = sum(lengths) / len(lengths) if lengths else math.nan
    row.p50, row.p95 = percentile(lat, 50), percentile(lat, 95)
    row.raw_valid = 100.0 * raw / trials
    row.fallback = 100.0 * fb / trials
    row.tokens = sum(tokens) / len(tokens) if tokens else math.nan
    if errors:
        row.notes.append(', '.join(f'{k} x{v}' for k, v in sorted(errors.items())))
    if replayed:
        row.notes.append(f'replayed {replayed}/{trials} (recorded latency)')
    return row


def probe(cfg: EndpointConfig, timeout: float = 2.0) -> tuple[bool, str]:
    """Whether an endpoint can be used now: key present and (local) server answering."""
    ok, why = cfg.availability()
    if not ok:
        return False, why
    if 'YOUR-ENDPOINT' in cfg.base_url:
        return False, 'base_url is a placeholder'
    if cfg.key_required:
        return True, ''     # hosted: do not spend a request on probing
    try:
        with httpx.Client(timeout=timeout, trust_env=False) as c:
            r = c.get(cfg.base_url + '/models')
        return (r.status_code == 200), f'GET /models -> HTTP {r.status_code}'
    except httpx.HTTPError as exc:
        return False, f'no server at {cfg.base_url} ({type(exc).__name__})'


def _fmt(v, digits=1, unit=''):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return '–'
    return f'{v:.{digits}f}{unit}'


def to_markdown(rows: list[Row], meta: dict) -> str:
    out = ['# Endpoint benchmark (paper Table 1 protocol)', '',
           f'Generated by `{meta["command"]}` on {meta["date"]} ({meta["machine"]}).', '',
           'S1 = 2 obstacles, S2 = 3 obstacles (1 m cubes, 0.7 m surface clearance, see '
           'docs/architecture.md); each row is one planner on one scenario over '
           f'{meta["trials"]} trials with a {meta["timeout"]:.0f} s deadline per query. SR: '
           'the planner alone (refined path passes the shared checker, no fallback); PL: '
           'mean length of successful paths; latency: planning time per query on this '
           'machine (the paper reports ~9.4–9.8 s for Llama-3.1-8B); raw valid: the '
           "model's own waypoints before any repair are collision-free; fallback: trials "
           'answered by the A* fallback instead. Paper columns: Table 1 of the paper '
           '(2 m cubes in Gazebo, so PL is comparable only roughly). The shipped small '
           f'model decodes with its default mask, `{DEFAULT_DECODING}` (corners reached by '
           'collision-free segments, none twice; nothing about distance to the goal: '
           'the model chooses the route; see fm_planner_llm/constrained.py and '
           'docs/benchmarks/llm_small.md for every mode beside model-free baselines).', '',
           '| planner | model | scen. | SR | PL [m] | latency p50 [s] | p95 [s] | raw valid '
           '| fallback | paper SR | paper PL [m] | notes |',
           '|---|---|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        scen = r.scenario.split('+')
        papers = [PAPER.get(r.model, {}).get(sc) for sc in scen]
        psr = ' / '.join(f'{p[0]} %' for p in papers if p) or '–'
        ppl = ' / '.join(_fmt(p[1]) for p in papers if p and p[1] is not None) or '–'
        if r.status != 'ran':
            out.append(f'| {r.label} | `{r.model}` | {", ".join(x.upper() for x in scen)} '
                       f'| skipped | | | | | | {psr} | {ppl} | {r.status} |')
            continue
        notes = '; '.join(r.notes)
        if math.isfinite(r.tokens):
            notes = (notes + '; ' if notes else '') + f'{r.tokens:.0f} completion tokens'
        out.append(f'| {r.label} | `{r.model}` | {r.scenario.upper()} | {_fmt(r.sr, 0, " %")} '
                   f'| {_fmt(r.pl, 2)} | {_fmt(r.p50, 3)} | {_fmt(r.p95, 3)} '
                   f'| {_fmt(r.raw_valid, 0, " %")} | {_fmt(r.fallback, 0, " %")} '
                   f'| {psr} | {ppl} | {notes} |')
    out.append('')
    return '\n'.join(out)


def _served_gguf(args, log) -> tuple[object | None, str, str]:
    """(running LlamaServer or None, base_url, reason if skipped)."""
    from .gguf_export import GGUFExportError, export_gguf, shipped_model_dir
    from .llama_server import LlamaServer, ServerStartError, llama_cpp_available
    if not llama_cpp_available():
        return None, '', 'llama-cpp-python[server] not installed (scripts/build_llama_cpp.sh)'
    gguf = Path(args.gguf) if args.gguf else None
    if gguf is None:
        src = shipped_model_dir()
        if not (src / 'config.json').is_file():
            return None, '', f'shipped model not found in {src}'
        cache = Path(os.environ.get('FMP_GGUF_CACHE', Path.home() / '.cache' / 'fm_planner'))
        gguf = cache / 'fmp-planner-small.gguf'
        newest = max(p.stat().st_mtime for p in src.iterdir())
        if not gguf.exists() or gguf.stat().st_mtime < newest:
            log(f'exporting {src} -> {gguf}')
            try:
                export_gguf(src, gguf)
            except GGUFExportError as exc:
                return None, '', f'GGUF export failed: {str(exc).splitlines()[0]}'
    try:
        server = LlamaServer(gguf, alias='fmp-planner-small').start(timeout=90)
    except ServerStartError as exc:
        return None, '', f'llama.cpp server failed: {str(exc).splitlines()[0]}'
    return server, server.base_url, ''


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--endpoints-file', help='YAML presets (default: the package config)')
    ap.add_argument('--endpoints', nargs='*', help='endpoint names (default: all)')
    ap.add_argument('--only', choices=('all', 'local', 'hosted'), default='all',
                    help='local = served GGUF model + classical planners only')
    ap.add_argument('--scenarios', nargs='+', default=['s1', 's2'])
    ap.add_argument('--trials', type=int, default=10)
    ap.add_argument('--timeout', type=float, default=60.0, help='deadline per query [s]')
    ap.add_argument('--gguf', help='GGUF file to serve (default: export the shipped model)')
    ap.add_argument('--record-dir', type=Path, help='record model calls as JSONL here')
    ap.add_argument('--replay-dir', type=Path, help='answer model calls from JSONL here')
    ap.add_argument('--out', type=Path, default=Path('docs/benchmarks/endpoints.md'))
    ap.add_argument('--list', action='store_true', help='list endpoints and exit')
    ap.add_argument('--no-progress', action='store_true')
    args = ap.parse_args(argv)

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    eps = load_endpoints(args.endpoints_file)
    if args.list:
        for name, cfg in eps.items():
            ok, why = cfg.availability()
            print(f'{name:28s} {cfg.model:42s} {cfg.base_url:40s} '
                  f'{"ok" if ok else "unavailable: " + why}')
        return 0
    names = args.endpoints if args.endpoints else list(eps)
    unknown = [n for n in names if n not in eps]
    if unknown:
        log(f'unknown endpoint(s): {unknown}')
        return 2
    rows: list[Row] = []
    progress = not args.no_progress

    def llm_factory(name, **extra):
        def make(i):
            kw = dict(endpoint=name, endpoints_file=args.endpoints_file, **extra)
            if args.record_dir:
                args.record_dir.mkdir(parents=True, exist_ok=True)
                kw['record_path'] = str(args.record_dir / f'{name}.jsonl')
            if args.replay_dir:
                kw['replay_path'] = str(args.replay_dir / f'{name}.jsonl')
            planner_id = 'vlm_openai' if eps[name].vision else 'llm_openai'
            return create_planner(planner_id, **kw)
        return make

    # 1. the served GGUF model (local llama.cpp server)
    local_name = 'llamacpp-fmp-small'
    if args.only in ('all', 'local') and local_name in eps:
        replay = args.replay_dir and (args.replay_dir / f'{local_name}.jsonl').exists()
        server, base_url, why = (None, eps[local_name].base_url, '') if replay else \
            _served_gguf(args, log)
        try:
            if why:
                rows.append(Row('shipped small model (GGUF, llama.cpp)', 'fmp-planner-small',
                                '+'.join(args.scenarios), status=f'skipped: {why}'))
            for sc in ([] if why else args.scenarios):
                rows.append(run_trials(llm_factory(local_name, base_url=base_url),
                                       'shipped small model (GGUF, llama.cpp)',
                                       'fmp-planner-small', sc, args.trials, args.timeout,
                                       progress))
        finally:
            if server is not None:
                server.stop()
    # 2. every other configured endpoint
    if args.only in ('all', 'hosted'):
        for name in names:
            if name == local_name:
                continue
            cfg = eps[name]
            replay = args.replay_dir and (args.replay_dir / f'{name}.jsonl').exists()
            ok, why = (True, '') if replay else probe(cfg)
            if not ok:
                rows.append(Row(name, cfg.model, '+'.join(args.scenarios),
                                status=f'skipped: {why}'))
                continue
            for sc in args.scenarios:
                try:
                    rows.append(run_trials(llm_factory(name), name, cfg.model, sc,
                                           args.trials, args.timeout, progress))
                except PlanningError as exc:
                    rows.append(Row(name, cfg.model, sc, status=f'failed: {exc.message}'))
    # 2b. the same model in-process (transformers), for the served-vs-local comparison
    from .gguf_export import shipped_model_dir
    if args.only in ('all', 'local') and (shipped_model_dir() / 'config.json').is_file():
        try:
            local = create_planner('llm_local', samples=1)
            for sc in args.scenarios:
                rows.append(run_trials(lambda i: local, 'shipped small model (transformers, '
                                       'llm_local greedy)', 'fmp-planner-small', sc,
                                       args.trials, args.timeout, progress))
        except PlanningError as exc:
            rows.append(Row('llm_local', 'fmp-planner-small', '+'.join(args.scenarios),
                            status=f'skipped: {exc.message}'))
    # 3. classical baselines
    if args.only in ('all', 'local'):
        for pid in CLASSICAL:
            for sc in args.scenarios:
                factory = (lambda i, pid=pid: create_planner(pid, seed=i)) if pid == 'rrt' \
                    else (lambda i, pid=pid: create_planner(pid))
                rows.append(run_trials(factory, pid, pid, sc, args.trials, args.timeout,
                                       progress))
    meta = {'command': 'python -m fm_planner_llm.bench_endpoints '
                       + ' '.join(argv if argv is not None else sys.argv[1:]),
            'date': _dt.datetime.now().strftime('%Y-%m-%d %H:%M'),
            'machine': f'{platform.machine()}, {os.cpu_count()} CPU cores, '
                       f'Python {platform.python_version()}',
            'trials': args.trials, 'timeout': args.timeout}
    md = to_markdown(rows, meta)
    print(md)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(md)
        log(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    t0 = time.monotonic()
    rc = main()
    print(f'(benchmark took {time.monotonic() - t0:.0f} s)', file=sys.stderr)
    sys.exit(rc)
