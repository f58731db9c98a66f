"""The paper's evaluation, flown end to end through the full stack in the simulator.

Every trial is one complete mission (`mission.run_mission`): simulator, camera, detector,
planner, executor and recorder as separate processes, obstacles from the camera (or
with ``--obstacles ground_truth`` the scenario's boxes and no camera; ``--lockstep`` for
sim time in lockstep, ``--workers N`` for parallel missions). Results
are appended to ``results.jsonl`` as each trial ends, so an interrupted run resumes where
it stopped; the Markdown tables (with the paper's numbers beside ours) and plots are
regenerated from that file.

Fair by construction: every planner flies with the same fallback setting (none by
default, as in the paper; ``--fallback astar`` gives it to every row, classical ones
too), and every trial keeps the PlanReport of each of its plans, so the tables show
which share of the plans was the backend's own valid answer, repaired, or the
fallback's. Each row carries the commit (``-dirty.<hash>`` for uncommitted changes),
the shipped model's sha256 and the command line; a resumed run refuses rows flown by
another commit, model or fallback setting unless told to reuse or re-fly them.

    python -m fm_planner_bringup.paper_benchmark --tables table1 table3 --trials 10
    python -m fm_planner_bringup.paper_benchmark --report-only      # tables from results

Tables:
  table1    every planner x S1/S2 (ACT, PL, SR, ESS)                          [paper Table 1]
  table2    2-5 obstacles (s1, s2, obs4, obs5) for the shipped LLM and A*     [paper Table 2]
  table3    setpoint rates 20-60 Hz and 100, 200 Hz on S1 (shipped LLM)       [paper Table 3]
  physical  tasks T1-T3 in the simulated room (ACT, RT)                       [paper Table 4]
  random    seeded random scenarios (2-8 obstacles), SR and ESS per planner
"""

from __future__ import annotations

import argparse
import atexit
import json
import math
import os
import shlex
import statistics
import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from fm_planner_core.metrics import Trial, summarize
from fm_planner_core.scenarios import (SOLVABLE_MARK, load_scenario, save_scenario,
                                      solvable_random_scenario)

from fm_planner_core.provenance import git_commit  # noqa: F401 (re-exported)

from fm_planner_ros.runtime import ensure_ros_domain
from .kept_planner import KeptPlanner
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
        for path in random_scenarios(rnd, n_random):
            cells += [Cell('random', p, str(path), 20, 0) for p in planners]
    return cells


#: The first random scenario's seed; the k-th file draws from the seed after the
#: (k-1)-th's, skipping seeds whose scenario has no path.
RANDOM_SEED0 = 10_000


def random_scenarios(folder: Path, n: int) -> list[Path]:
    """``random_0.yaml`` .. ``random_{n-1}.yaml`` in ``folder``: solvable random scenarios
    (``solvable_random_scenario``), drawn once and kept, so a resumed run flies the same.

    A kept file that was not drawn this way (older runs drew unsolvable ones too) or that
    does not follow its predecessor's seed is drawn again.
    """
    paths, prev = [], RANDOM_SEED0 - 1
    for k in range(n):
        path = folder / f'random_{k}.yaml'
        sc = load_scenario(path) if path.exists() else None
        if sc is None or SOLVABLE_MARK not in sc.description or (sc.seed or 0) <= prev:
            sc = solvable_random_scenario(prev + 1)
            save_scenario(sc, path)
        prev = sc.seed
        paths.append(path)
    return paths


def _jsonl(path: Path) -> list[dict]:
    """The records of a JSONL file we append to (none if it is missing); a line cut by
    a kill is skipped."""
    rows = []
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError:
                continue
    return rows


def load_results(path: Path) -> dict[str, dict]:
    # A row without its key (cut by a kill) is flown again.
    return {r['key']: r for r in _jsonl(path) if isinstance(r, dict) and 'key' in r}


#: One line per benchmark run that flew missions into this folder: what it flew, how
#: long it took (the results' header adds up the runs of the commits in the tables).
RUNS_FILE = 'runs.jsonl'


def record_run(out: Path, prov: dict, args, flown: int, wall_time: float) -> dict:
    """Append this run (command, commit, model, tables, missions, wall time [s]) to
    ``out/runs.jsonl`` and return the entry."""
    entry = {'command': prov['command'], 'commit': prov['commit'],
             'model_sha256': prov['model_sha256'], 'tables': list(args.tables),
             'flown': int(flown), 'wall_time': round(float(wall_time), 1),
             'workers': run_workers(args),
             'settings': run_settings(args),
             'finished': time.strftime('%Y-%m-%dT%H:%M:%S%z')}
    with open(out / RUNS_FILE, 'a', encoding='utf-8') as f:
        f.write(json.dumps(entry) + '\n')
    return entry


def load_runs(out: Path) -> list[dict]:
    return _jsonl(out / RUNS_FILE)


def runs_text(runs: list[dict], results: dict[str, dict]) -> str:
    """The runs that flew the rows of these tables (their commits' runs), with the sum
    of their wall times: how long the protocol took."""
    commits = {r.get('commit') for r in results.values()}
    mine = [r for r in runs if r.get('commit') in commits and r.get('flown', 0) > 0]
    if not mine:
        return ''
    total = sum(r['wall_time'] for r in mine)
    parts = [f"`{r['command']}` ({r['flown']} missions, {r['wall_time'] / 60:.1f} min, "
             f"{_at_once(r['workers'])}, finished {r['finished']})" for r in mine]
    return (f'Flown by {len(mine)} run(s) of {sum(r["flown"] for r in mine)} missions in '
            f'{total / 60:.1f} min of wall time in all: ' + '; '.join(parts) + '.')


# -- provenance: which code and model flew a row -------------------------------------------
def shipped_model_sha256() -> str:
    """sha256 of the shipped model's weight files ('' when they are missing)."""
    from fm_planner_llm.backends.local import DEFAULT_MODEL_DIR, weights_sha256
    if not (DEFAULT_MODEL_DIR / 'config.json').is_file():
        return ''
    return weights_sha256(DEFAULT_MODEL_DIR)


def provenance(argv: list[str], out: Path,
               tool: str = 'fm_planner_bringup.paper_benchmark') -> dict:
    """What every row of this run carries: commit, model sha256, command line."""
    return {'commit': git_commit(Path(__file__).resolve().parent, exclude=out),
            'model_sha256': shipped_model_sha256(),
            'command': shlex.join(['python', '-m', tool, *argv])}


class StaleRows(Exception):
    """Rows of results.jsonl that this run must not reuse without being told to."""


#: How a trial was flown besides the planner (row key -> value of rows that predate it).
#: Rows flown otherwise are never mixed into a table.
SETTINGS = {'obstacles': 'camera', 'lockstep': False}


def _mismatch(row: dict, prov: dict, fallback: str,
              settings: dict | None = None) -> tuple[str, ...]:
    """What differs between a flown row and this run: 'fallback', a :data:`SETTINGS`
    key, 'commit', 'model'."""
    diff = []
    if row.get('fallback', '') != fallback:
        diff.append('fallback')
    for k, v in (settings or {}).items():
        if row.get(k, SETTINGS[k]) != v:
            diff.append(k)
    commit = row.get('commit', 'unknown')
    if commit == 'unknown' or commit != prov['commit']:    # unknown: can't tell, so differs
        diff.append('commit')
    if row.get('model_sha256', '') != prov['model_sha256']:
        diff.append('model')
    return tuple(diff)


def cells_to_fly(cells: list[Cell], results: dict[str, dict], prov: dict, fallback: str,
                 reuse_other_commits: bool = False,
                 refly_other_commits: bool = False,
                 settings: dict | None = None) -> list[Cell]:
    """The planned cells without a reusable row.

    A row flown with another fallback setting is never reused (the tables would mix
    settings); one flown by another commit or model only with ``reuse_other_commits``
    (the tables then name each row's commit). ``refly_other_commits`` flies all such
    cells again; otherwise :class:`StaleRows` says which rows are in the way.
    """
    todo, stale = [], []
    for c in cells:
        row = results.get(c.key)
        diff = _mismatch(row, prov, fallback, settings) if row is not None else ()
        setting = set(diff) & ({'fallback'} | set(SETTINGS))
        if row is None or (refly_other_commits and diff):
            todo.append(c)
        elif setting or (diff and not reuse_other_commits):
            stale.append((row, diff))
    if stale:
        by = Counter((_short(r.get('commit', 'unknown')), _short(r.get('model_sha256', '')),
                      r.get('fallback', '') or 'none') for r, _ in stale)
        what = '; '.join(f'{n} row(s) by commit {c}, model {m}, fallback {f}'
                         for (c, m, f), n in sorted(by.items()))
        hint = ('--refly-other-commits flies them again'
                if any(set(d) & ({'fallback'} | set(SETTINGS)) for _, d in stale)
                else '--reuse-other-commits keeps them (each table names its commits), '
                '--refly-other-commits flies them again')
        raise StaleRows(
            f'{len(stale)} of the {len(cells)} planned trials in results.jsonl were flown '
            f'differently from this run (commit {_short(prov["commit"])}, model '
            f'{_short(prov["model_sha256"])}, fallback {fallback or "none"}): {what}. '
            f'{hint}; or choose another --out.')
    return todo


def _short(v: str) -> str:
    """A commit or sha256 for a table: 10 hex digits (and the dirty mark)."""
    if not v:
        return 'none'
    head, sep, rest = v.partition('-dirty')
    return head[:10] + sep + rest


def mission_options(cell: Cell, args, out: Path) -> MissionOptions:
    """The mission of one cell: every planner with the same fallback (``args.fallback``)."""
    return MissionOptions(scenario=cell.scenario, planner=cell.planner,
                          fallback=args.fallback, setpoint_rate=cell.rate,
                          speed_factor=args.speed_factor, timeout=args.timeout,
                          out_dir=str(out / 'runs'), record=args.record, quiet=True,
                          autopilot=getattr(args, 'autopilot', 'sim'),
                          obstacles=getattr(args, 'obstacles', 'camera'),
                          lockstep=getattr(args, 'lockstep', False),
                          plots=not getattr(args, 'no_plots', False))


def run_workers(args):
    """How many missions flew at once (an int), or where (a Ray cluster)."""
    return f'on the Ray cluster {args.ray}' if getattr(args, 'ray', None) else args.workers


def run_settings(args) -> dict:
    """This run's :data:`SETTINGS` (every row must share them)."""
    return {'obstacles': getattr(args, 'obstacles', 'camera'),
            'lockstep': bool(getattr(args, 'lockstep', False))}


def _worker_init() -> None:
    # Each worker is its own graph: a domain of its own, never the parent's.
    os.environ.pop('ROS_DOMAIN_ID', None)
    ensure_ros_domain()


def fly_all(cells: list, args, out: Path, prov: dict, fly_one=None, workers=None):
    """Fly ``cells`` with ``fly_one(cell, args, out, prov)`` (default :func:`fly`),
    ``workers`` (default ``args.workers``) missions at once, each worker in a ROS domain
    of its own; yields ``(cell, result)`` as each mission ends (in that order, not the
    cells')."""
    fly_one = fly_one or fly
    if getattr(args, 'ray', None) and fly_one is fly:
        from .ray_pool import ray_fly_all
        yield from ray_fly_all(cells, args, out, prov)
        return
    workers = args.workers if workers is None else workers
    if workers <= 1:
        try:
            for cell in cells:
                yield cell, fly_one(cell, args, out, prov)
        finally:
            _stop_per_worker()
        return
    import concurrent.futures as cf
    import multiprocessing
    pool = cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context('spawn'),
                                  initializer=_worker_init)
    futures = {pool.submit(fly_one, c, args, out, prov): c for c in cells}
    finished = False
    try:
        for fut in cf.as_completed(futures):
            yield futures[fut], fut.result()
        finished = True
    finally:
        if finished:
            pool.shutdown(wait=True)
        else:
            # Ctrl-C, or the caller stopped reading (an INTERRUPTED mission): no queued
            # mission may start. The pool queues more calls than it has workers, and
            # cancel() cannot reach those; so the workers go (their missions' processes
            # die with them: PR_SET_PDEATHSIG).
            procs = list((getattr(pool, '_processes', None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for proc in procs:
                proc.terminate()
            # A worker whose mission caught SIGTERM (run_mission stops cleanly on it) may
            # take long to stop, or start a queued call meanwhile: a grace, then SIGKILL.
            deadline = time.monotonic() + 5.0
            for proc in procs:
                proc.join(max(deadline - time.monotonic(), 0.0))
                if proc.is_alive():
                    proc.kill()
                    proc.join(5.0)


#: What this process (a worker) keeps across its missions, one of each kind: its
#: planner process (see :mod:`.kept_planner`) and its zygote (see :mod:`.zygote`).
_PER_WORKER: dict = {}


def _per_worker(kind: str, make):
    got = _PER_WORKER.get(kind)
    if got is None:
        if not _PER_WORKER:
            atexit.register(_stop_per_worker)   # a pool worker's, when the pool ends
        got = _PER_WORKER[kind] = make()
    return got


def _stop_per_worker(kind: str | None = None) -> None:
    """Stop what the worker keeps (``kind``: only that)."""
    for k in ([kind] if kind else list(_PER_WORKER)):
        got = _PER_WORKER.pop(k, None)
        if got is not None:
            got.stop()


def _kept_planner(args, out: Path) -> KeptPlanner | None:
    if getattr(args, 'fresh_planner', False):
        return None
    return _per_worker('planner', lambda: KeptPlanner(
        out / 'runs' / 'kept_planner' / f'worker_{os.getpid()}'))


def _zygote(args):
    """The worker's zygote (None with ``--fresh-processes``, or once one died or
    refused to fork: the worker execs from then on rather than start, and pay the
    imports of, a new zygote for every mission)."""
    if getattr(args, 'fresh_processes', False):
        return None
    z = _PER_WORKER.get('zygote')
    if z is not None and not z.alive:
        return None     # kept, dead: stopped with the rest when the worker ends
    from .mission import ZYGOTE_PRELOAD
    from .zygote import Zygote
    return _per_worker('zygote', lambda: Zygote(ZYGOTE_PRELOAD))


#: A mission that could not start because a port it was given was taken meanwhile
#: (another process bound it between the runner's pick and the node's bind: 1 in 48
#: missions of a two-worker run) is flown again, at most this many more times.
START_RETRIES = 2


def start_failed(r: dict) -> bool:
    """Whether a mission result is a start-up failure of the harness (a port taken),
    not an outcome of the flight: nothing flew (no ACT) and a process exited saying so."""
    act = r.get('ACT')
    flew = isinstance(act, (int, float)) and math.isfinite(act) and act > 0
    return (r.get('outcome') == 'ERROR' and 'Address already in use' in r.get('reason', '')
            and not flew)


def fly(cell: Cell, args, out: Path, prov: dict) -> dict:
    for attempt in range(START_RETRIES + 1):
        r = run_mission(mission_options(cell, args, out),
                        kept_planner=_kept_planner(args, out), zygote=_zygote(args))
        if not start_failed(r):
            break
    r['start_retries'] = attempt
    r.update(key=cell.key, table=cell.table, trial=cell.trial,
             autopilot=getattr(args, 'autopilot', 'sim'), **prov)
    return r


def _at_once(workers) -> str:
    """'2 at once', or where the missions ran (a Ray cluster)."""
    return f'{workers} at once' if isinstance(workers, int) else str(workers)


def _fmt(v, digits=1):
    return '–' if v is None or (isinstance(v, float) and not math.isfinite(v)) else f'{v:.{digits}f}'


def plan_shares(rows) -> tuple[int, float, float, float]:
    """(plans, share raw-valid, share repaired, share from the fallback) over every
    PlanReport of ``rows`` (NaN shares when no row has reports, e.g. older rows)."""
    reports = [p for r in rows for p in r.get('plan_reports') or []]
    if not reports:
        return 0, math.nan, math.nan, math.nan
    n = len(reports)
    return (n, sum(bool(p.get('raw_valid')) for p in reports) / n,
            sum(bool(p.get('repaired')) for p in reports) / n,
            sum(bool(p.get('fallback_used')) for p in reports) / n)


#: Columns every table gains: the plans of its trials and what made them.
PLAN_COLUMNS = ' plans | raw-valid | repaired | fallback |'


def _plan_cells(rows) -> str:
    n, raw, rep, fb = plan_shares(rows)
    pct = (lambda v: '–' if not math.isfinite(v) else f'{100 * v:.0f} %')
    return f' {n or "–"} | {pct(raw)} | {pct(rep)} | {pct(fb)} |'


def flown_by(rows) -> str:
    """Which commit(s), model(s) and fallback setting(s) made ``rows``."""
    def count(field, default, fmt=_short):
        c = Counter(fmt(r.get(field, default) or default) for r in rows)
        return ', '.join(f'{k} ({n})' if len(c) > 1 else k for k, n in sorted(c.items()))
    # The weights that really answered, as the plans report them (llm_local's are the
    # shipped model's unless a mission config points elsewhere).
    answered = sorted({_short(p['model_sha256']) for r in rows
                       for p in r.get('plan_reports') or [] if p.get('model_sha256')})
    # How the models' answers were decoded: the mask decides what a "raw-valid" LLM
    # answer owes to the model (see fm_planner_llm/constrained.py).
    decoded = Counter(p['decoding'] for r in rows for p in r.get('plan_reports') or []
                      if p.get('decoding') not in (None, '', 'none'))
    return (f'Flown by commit {count("commit", "unknown")}; shipped model sha256 '
            f'{count("model_sha256", "")}; fallback {count("fallback", "none", str)}'
            + (f'; plans answered by model(s) {", ".join(answered)}' if answered else '')
            + ('; model decoding ' + ', '.join(f'{d} ({n} plans)'
                                               for d, n in sorted(decoded.items()))
               if decoded else '')
            + f'; obstacles {count("obstacles", SETTINGS["obstacles"], str)}; '
            + count('lockstep', SETTINGS['lockstep'],
                    lambda v: 'lockstep' if v else 'real time') + _released(rows) + '.')


def _released(rows) -> str:
    """Lockstep rows whose simulator gave up waiting for a node (its timeout passed, so
    that node's slowness may have reached the flight), in words ('' for real time)."""
    known = [r['lockstep_waits'] for r in rows if isinstance(r.get('lockstep_waits'), dict)]
    if not known:
        return ''
    given_up = sum(1 for w in known if w.get('released'))
    return (f' ({given_up} of {len(known)} lockstep flights had a wait given up)' if given_up
            else f' (no lockstep wait given up in {len(known)} flights)')


def _summ(rows):
    s = summarize(Trial(r['outcome'] == 'SUCCESS', r['ACT'] or math.nan, r['PL'] or math.nan)
                  for r in rows)
    rts = [r['reasoning_time'] for r in rows if r.get('reasoning_time') is not None]
    return s, (statistics.median(rts) if rts else math.nan)


def _settings_text(results: dict[str, dict]) -> str:
    """How the rows were flown (obstacle source, clock), in words."""
    seen = sorted({(r.get('obstacles', SETTINGS['obstacles']),
                    bool(r.get('lockstep', SETTINGS['lockstep']))) for r in results.values()})
    words = []
    for obstacles, lockstep in seen:
        src = ('ground-truth obstacles (the scenario\'s boxes, as the paper\'s simulated '
               'tables gave the planners)' if obstacles == 'ground_truth'
               else 'obstacles from the synthetic camera and the depth detector')
        words.append(src + (', sim time in lockstep (results independent of machine load)'
                            if lockstep else ', real time'))
    return ('Flown with ' + '; '.join(words) + '.') if words else ''


def report(results: dict[str, dict], out: Path, prov: dict | None = None) -> str:
    """The Markdown tables of ``results``; ``prov``: the run that writes them (header)."""
    by = {}
    for r in results.values():
        by.setdefault(r['table'], []).append(r)
    cmd = prov['command'] if prov else 'python -m fm_planner_bringup.paper_benchmark'
    md = ['# Paper evaluation, flown through the full stack', '',
          f'Generated by `{cmd}`'
          + (f' at commit {prov["commit"]} (shipped model sha256 '
             f'{prov["model_sha256"] or "none"})' if prov else '')
          + f' from `{out / "results.jsonl"}` ({len(results)} trials). {_settings_text(results)}'
          + (f' This run flew {prov["flown"]} missions in {prov["wall_time"] / 60:.1f} min '
             f'of wall time ({_at_once(prov["workers"])}).' if prov and 'wall_time' in prov
             else '')
          + (f' {runs}' if (runs := runs_text(load_runs(out), results)) else '')
          + ' ACT is takeoff to arrival [s], PL the '
          'flown length [m], ESS = SR[%]/ACT[s], RT the time from goal to first path [s]. '
          'plans: PlanReports of the trials (first plan and replans); raw-valid: the '
          "backend's own answer passed the collision check unrepaired; repaired: the "
          'refiner had to fix it; fallback: the fallback planner answered. Under the '
          "`collision` decoding (the shipped model's default) the mask admits only "
          'collision-free segments between corners, so an LLM answer is collision-free '
          "by the mask's doing; the route (which corners, in which order) is the "
          "model's. docs/benchmarks/llm_small.md shows the model without the mask "
          '(`syntax`) beside model-free baselines. Each table names '
          'the commit(s), model(s) and fallback setting that flew its rows.', '']
    if 'table1' in by:
        md += ['## Table 1: planners on S1 and S2', '', flown_by(by['table1']), '',
               '| planner | scenario | n | SR | ACT [s] | PL [m] | ESS | RT [s] |'
               + PLAN_COLUMNS + ' paper SR / ACT / PL / ESS |',
               '|---|---|---|---|---|---|---|---|---|---|---|---|---|']
        for (p, s), rows in sorted(_group(by['table1'], 'planner', 'scenario').items()):
            sm, rt = _summ(rows)
            ref = PAPER['table1'].get(('llama' if p == 'llm_local' else p, s))
            refs = (f'{100 * ref[0]:.0f} % / {ref[1]} / {ref[2]} / {ref[3]}' if ref else '–')
            md.append(f'| {p} | {s} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | '
                      f'{_fmt(sm.pl)} | {_fmt(sm.ess, 3)} | {_fmt(rt, 2)} |'
                      f'{_plan_cells(rows)} {refs} |')
        md.append('')
    if 'table2' in by:
        # S1 and S2 come from Table 1's trials when they were flown there.
        rows2 = by['table2'] + [r for r in by.get('table1', [])
                                if r['planner'] in TABLE2_PLANNERS]
        md += ['## Table 2: number of obstacles', '',
               'S1 and S2 rows are Table 1\'s trials (same planner, fallback and rate).', '',
               flown_by(rows2), '',
               '| planner | scenario | n | SR | ACT [s] | PL [m] | ESS |' + PLAN_COLUMNS
               + ' paper (Llama) SR / ACT / PL |',
               '|---|---|---|---|---|---|---|---|---|---|---|---|']
        for (p, s), rows in sorted(_group(rows2, 'planner', 'scenario').items()):
            sm, _ = _summ(rows)
            ref = PAPER['table2'].get(s)
            md.append(f'| {p} | {s} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | '
                      f'{_fmt(sm.pl)} | {_fmt(sm.ess, 3)} |{_plan_cells(rows)} '
                      f'{f"{100 * ref[0]:.0f} % / {ref[1]} / {ref[2]}" if ref else "–"} |')
        md.append('')
    if 'table3' in by:
        md += ['## Table 3: setpoint rate (S1, shipped LLM)', '', flown_by(by['table3']), '',
               '| rate [Hz] | n | SR | ACT [s] | PL [m] |' + PLAN_COLUMNS + ' paper SR |',
               '|---|---|---|---|---|---|---|---|---|---|']
        for (rate,), rows in sorted(_group(by['table3'], 'setpoint_rate_hz').items()):
            sm, _ = _summ(rows)
            ref = PAPER['table3'].get(int(rate))
            md.append(f'| {rate:g} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | '
                      f'{_fmt(sm.pl)} |{_plan_cells(rows)} '
                      f'{f"{100 * ref:.0f} %" if ref is not None else "–"} |')
        md.append('')
    if 'physical' in by:
        md += ['## Physical tasks T1-T3 (simulated room)', '',
               flown_by(by['physical']), '',
               '| task | n | success | ACT [s] | RT [s] |' + PLAN_COLUMNS + ' paper ACT / RT |',
               '|---|---|---|---|---|---|---|---|---|---|']
        for (s,), rows in sorted(_group(by['physical'], 'scenario').items()):
            sm, rt = _summ(rows)
            ref = PAPER['physical'].get(s)
            md.append(f'| {s} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | {_fmt(rt, 2)} |'
                      f'{_plan_cells(rows)} {f"{ref[0]} s / {ref[1]} s" if ref else "–"} |')
        md.append('')
    if 'random' in by:
        md += ['## Seeded random scenarios (2-8 obstacles)', '',
               flown_by(by['random']), '', _random_seeds_text(by['random']), '',
               '| planner | n | SR | ACT [s] | PL [m] | ESS |' + PLAN_COLUMNS,
               '|---|---|---|---|---|---|---|---|---|---|']
        for (p,), rows in sorted(_group(by['random'], 'planner').items()):
            sm, _ = _summ(rows)
            md.append(f'| {p} | {sm.n} | {100 * sm.sr:.0f} % | {_fmt(sm.act)} | {_fmt(sm.pl)} | '
                      f'{_fmt(sm.ess, 3)} |{_plan_cells(rows)}')
        md.append('')
    fails = [r for r in results.values() if r['outcome'] != 'SUCCESS']
    if fails:
        md += ['## Failed trials', '', '| trial | outcome | reason |', '|---|---|---|']
        md += [f'| {r["key"].replace("|", " / ")} | {r["outcome"]} | '
               f'{r["reason"].splitlines()[0][:120].replace("|", "/")} |'
               for r in sorted(fails, key=lambda r: r['key'])]
        md.append('')
    return '\n'.join(md)


def _random_seeds_text(rows) -> str:
    """Which seeds the random rows' scenarios came from, and which were skipped."""
    seeds = set()
    for r in rows:
        name = str(r.get('scenario', ''))
        if name.startswith('random_') and name[7:].isdigit():
            seeds.add(int(name[7:]))
    if not seeds:
        return ''
    lo, hi = min(seeds), max(seeds)
    skipped = sorted(set(range(lo, hi + 1)) - seeds)
    return (f'{len(seeds)} scenarios from seeds {lo}..{hi}; every one admits a path '
            f'(`solvable_random_scenario`: the visibility-graph planner, exact in the flight '
            f'plane, finds one at the planners\' clearance). Skipped, having none: '
            + (', '.join(str(k) for k in skipped) if skipped else 'none') + '. A scenario '
            'without a path would only measure how long each planner takes to give up.')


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


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--tables', nargs='+', default=['table1', 'table2', 'table3', 'physical',
                                                    'random'])
    ap.add_argument('--trials', type=int, default=10, help='trials per cell (paper: 10)')
    ap.add_argument('--random', type=int, default=200, help='random scenarios (table random)')
    ap.add_argument('--planners', nargs='+', default=list(PLANNERS))
    ap.add_argument('--fallback', default='',
                    help="fallback planner of EVERY row, classical ones too ('' = none, as "
                    'in the paper)')
    ap.add_argument('--speed-factor', type=float, default=1.0)
    ap.add_argument('--autopilot', choices=('sim', 'px4-sitl'), default='sim',
                    help="'px4-sitl': fly every mission on a real PX4 SITL ($FMP_PX4_SITL)")
    ap.add_argument('--obstacles', choices=('camera', 'ground_truth'), default='camera',
                    help="'ground_truth': the scenario's boxes, no camera (the paper's "
                    'simulated tables gave the planners the obstacle coordinates)')
    ap.add_argument('--lockstep', action='store_true',
                    help='sim time in lockstep with the executor and the planner: results '
                    'do not depend on load; --speed-factor caps the speed')
    ap.add_argument('--workers', type=int, default=1,
                    help='missions flown at once, each in a ROS domain of its own')
    ap.add_argument('--ray', metavar='ADDRESS', default=None,
                    help="fly the missions as tasks on the Ray cluster at ADDRESS ('auto', "
                    "'host:6379', 'ray://host:10001'), each in a ROS domain of its own on "
                    'its node (see docs/benchmarks.md)')
    ap.add_argument('--ray-cpus', type=float, default=1.0,
                    help='CPUs Ray reserves per mission (--ray)')
    ap.add_argument('--timeout', type=float, default=240.0, help='per mission [s]')
    ap.add_argument('--fresh-planner', action='store_true',
                    help='start the planner anew for every mission (default: one planner '
                    'process per worker, reset between missions: an LM loads once)')
    ap.add_argument('--fresh-processes', action='store_true',
                    help="exec every mission's node processes (default: fork them from a "
                    'zygote per worker that has imported the node modules once)')
    ap.add_argument('--record', action='store_true', help='keep an MCAP of every trial')
    ap.add_argument('--no-plots', action='store_true',
                    help="no per-mission trajectory plots (about 0.8 CPU-s a mission)")
    ap.add_argument('--out', default='docs/benchmarks/paper')
    ap.add_argument('--report-only', action='store_true')
    ap.add_argument('--reuse-other-commits', action='store_true',
                    help='keep rows flown by another commit or model (the tables name them)')
    ap.add_argument('--refly-other-commits', action='store_true',
                    help='fly rows of another commit, model or fallback setting again')
    return ap


def start_run(argv, parser: argparse.ArgumentParser, tool: str):
    """What every benchmark of missions does first: parse ``argv``, take a DDS domain of
    its own (unless the user chose one: flights must not hear any other ROS graph on this
    host, e.g. a demo or a second benchmark), create ``--out`` and read its results.

    Returns ``(args, out, results path, results, provenance)``.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv)
    ensure_ros_domain()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    res_path = out / 'results.jsonl'
    return args, out, res_path, load_results(res_path), provenance(argv, out, tool)


def main(argv=None) -> int:
    args, out, res_path, results, prov = start_run(argv, build_parser(),
                                                   'fm_planner_bringup.paper_benchmark')
    if not args.report_only:
        from tqdm import tqdm
        try:
            cells = cells_to_fly(plan_cells(args.tables, args.trials, args.random,
                                            args.planners, out), results, prov,
                                 args.fallback, args.reuse_other_commits,
                                 args.refly_other_commits, run_settings(args))
        except StaleRows as exc:
            print(f'paper_benchmark: {exc}', file=sys.stderr)
            return 2
        t0 = time.monotonic()
        flown = 0       # an interrupted run records what it flew, not what it planned
        with open(res_path, 'a', encoding='utf-8') as f:
            bar = tqdm(total=len(cells), desc='missions', unit='flight', file=sys.stderr)
            for cell, r in fly_all(cells, args, out, prov):
                bar.update(1)
                if r['outcome'] == 'INTERRUPTED':  # Ctrl-C / SIGTERM: stop, don't record
                    print('interrupted; flown trials are kept, rerun to resume',
                          file=sys.stderr)
                    break
                results[cell.key] = r
                f.write(json.dumps(r) + '\n')
                f.flush()
                flown += 1
            bar.close()
        prov = {**prov, 'wall_time': time.monotonic() - t0, 'flown': flown,
                'workers': run_workers(args)}
        if flown:
            record_run(out, prov, args, flown, prov['wall_time'])
    md = report(results, out, prov)
    (out / 'results.md').write_text(md + '\n')
    plots = plot_trials(results, out)
    print(md)
    print(f'\nresults: {res_path}\ntables: {out / "results.md"}\nplots: '
          + ', '.join(str(p) for p in plots))
    return 0


if __name__ == '__main__':
    sys.exit(main())
