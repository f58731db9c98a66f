"""Training data: random scenarios labelled with short collision-free paths.

Two output formats, both JSONL:

* ``chat`` (default): ``{"messages": [system, user, assistant]}`` with the paper's
  prompt and a JSON waypoint answer; TRL's ``SFTTrainer`` and Unsloth consume the
  file unchanged, and so does :mod:`fm_planner_llm.train`.
* ``dialect``: ``{"prompt": "S ... >", "completion": "W o1 v3 G"}`` in the small
  model's token dialect (see :mod:`fm_planner_llm.prompt`); needs ``visibility``
  labels (they name obstacle corners).

Every record carries its scenario ``seed``; training seeds start at
:data:`TRAIN_SEED_BASE` and held-out seeds at :data:`HELDOUT_SEED_BASE`, so the two
splits never share a scenario. Scenarios without a path are skipped (the next seed
is drawn). Labels are re-checked with the shared collision checker.

Usage::

    dataset --out data/ --n 5000 --heldout 500 [--labeler visibility|rrt]
            [--clearance 1.0] [--format chat|dialect] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Sequence

from fm_planner_core.planning import (Deadline, ErrorCode, PlanningError, PlanningProblem,
                                      create_planner)
from fm_planner_core.scenarios import random_scenario

from .prompt import DialectFrame, chat_example, dialect_answer, dialect_frame, dialect_prompt

#: Seeds of training scenarios are TRAIN_SEED_BASE + k; held-out ones HELDOUT_SEED_BASE + k.
TRAIN_SEED_BASE = 1_000_000
HELDOUT_SEED_BASE = 0
#: First seed of ``evaluate_llm``'s held-out scenarios. Disjoint from every seed the
#: shipped model saw: its training pool (TRAIN_SEED_BASE + k, < 1,100,000), its streamed
#: data (``train --stream-seed`` 10,000,000 and 20,000,000 on) and its validation-loss
#: records (``dataset --heldout 512``: the first chunk of held-out seeds, 0..999). The
#: evaluation reads seeds 100,000 on (a 500-scenario run ends below 101,000).
EVAL_SEED_BASE = 100_000
#: First seed of the validation scenarios used to select checkpoints (``evaluate_llm
#: --validation``): disjoint from the evaluation seeds above (a 500-scenario run ends
#: below 101,000), from every training seed and from the validation-loss records.
VAL_SEED_BASE = 200_000
#: First seed of ``evaluate_llm``'s out-of-distribution group (``--ood``: box sizes
#: 0.5-1.2 m, 9-10 boxes), disjoint from all of the above.
OOD_SEED_BASE = 300_000
#: Paper: labels keep >= 1 m from the obstacles.
DEFAULT_LABEL_CLEARANCE = 1.0
LABELERS = ('visibility', 'rrt')


@dataclass
class Example:
    """One labelled scenario."""

    seed: int
    problem: PlanningProblem
    waypoints: list
    vertex_ids: list | None = None     # canonical (frame) indices, visibility only
    frame: DialectFrame | None = None

    def dialect(self, extents: bool = False) -> tuple[str, str]:
        """(prompt, completion) in the small model's dialect (``extents``: version 2)."""
        if self.frame is None or self.vertex_ids is None:
            raise ValueError('dialect records need visibility labels')
        return dialect_prompt(self.frame, extents), dialect_answer(self.vertex_ids)


def label(problem: PlanningProblem, labeler: str = 'visibility', seed: int = 0,
          timeout: float = 5.0) -> tuple[list, list | None, DialectFrame | None]:
    """Label ``problem``: (waypoints, canonical vertex ids or None, frame or None).

    Raises PlanningError (NO_VALID_PATH, ...) when there is no collision-free label.
    """
    if labeler == 'visibility':
        frame = dialect_frame(problem)
        # Octagons only (k = 1): the dialect names their 8 vertices.
        res = create_planner('visibility', arc_segments=1, max_arc_segments=1).plan(
            frame.problem, Deadline(timeout))
        if res.info.get('arc_segments', 1) != 1:
            raise PlanningError(ErrorCode.NO_VALID_PATH, 'label needs finer polygons')
        waypoints = [frame.to_original(p) for p in res.waypoints]
        ids = [tuple(v) for v in res.info['vertex_ids']]
    elif labeler == 'rrt':
        from fm_planner_core.planning import run_planner
        res = run_planner(create_planner('rrt', seed=seed), problem, timeout)
        if not res.ok:
            raise PlanningError(res.error, res.message)
        waypoints, ids, frame = res.waypoints or res.path, None, None
    else:
        raise ValueError(f'unknown labeler {labeler!r}; use one of {LABELERS}')
    waypoints = [tuple(float(v) for v in p) for p in waypoints]
    waypoints[0], waypoints[-1] = tuple(problem.start), tuple(problem.goal)
    violation = problem.checker().first_violation(waypoints)
    if violation is not None:  # a labeler bug must never reach the data
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'label rejected: {violation}')
    return waypoints, ids, frame


def example(seed: int, clearance: float = DEFAULT_LABEL_CLEARANCE,
            labeler: str = 'visibility', n_obstacles: Sequence[int] = (2, 8),
            mode: str = 'surface', margin: float = 0.0,
            obstacle_size: float | tuple[float, float] = 1.0,
            mirror: bool = False) -> Example | None:
    """The labelled scenario of ``seed``, or None when it has no path.

    ``margin`` [m] is added to the clearance for planning only, so that labels
    rounded for text (0.01 m) still keep ``clearance``. ``obstacle_size``: cube edge
    [m] or a (lo, hi) range (``random_scenario``); ``mirror``: the scenario mirrored
    in x (:func:`mirror_x`), labelled afresh.
    """
    try:
        sc = random_scenario(seed, n_obstacles=tuple(n_obstacles), clearance=clearance,
                             obstacle_size=obstacle_size)
    except RuntimeError:
        return None
    problem = sc.problem(clearance=clearance, mode=mode)
    if mirror:
        problem = mirror_x(problem)
    try:
        wps, ids, frame = label(problem.with_(clearance=clearance + margin), labeler, seed)
    except PlanningError:
        return None
    if margin:
        frame = None if frame is None else dialect_frame(problem)
    return Example(seed, problem, wps, ids, frame)


def mirror_x(problem: PlanningProblem) -> PlanningProblem:
    """``problem`` mirrored in x (x -> -x): a symmetry of the task (the shortest path
    mirrors with it), used as data augmentation (``train --stream-mirror``)."""
    from fm_planner_core.geometry import Bounds, Box

    def m(p):
        return (-float(p[0]), float(p[1]), float(p[2]))
    b = problem.bounds
    bounds = None if b is None else Bounds(-b.xmax, -b.xmin, b.ymin, b.ymax, b.zmin, b.zmax)
    boxes = tuple(Box(m(o.center), o.size, o.id, o.label, o.confidence)
                  for o in problem.obstacles)
    return problem.with_(start=m(problem.start), goal=m(problem.goal), bounds=bounds,
                         obstacles=boxes)


def wrong_answers(label_ids: Sequence[Sequence[int]], n_obstacles: int, rng) -> list[str]:
    """Plausible wrong dialect answers near the label ``label_ids`` (for revision
    records): the straight line, the label with one corner dropped, and the label with
    one corner moved to another vertex of its obstacle or to a random corner."""
    ids = [tuple(v) for v in label_ids]
    out = [dialect_answer([])]
    if ids:
        k = rng.randrange(len(ids))
        out.append(dialect_answer(ids[:k] + ids[k + 1:]))
        i, j = ids[k]
        out.append(dialect_answer(ids[:k] + [(i, (j + rng.choice((1, 2, 3, 4, 5, 6, 7))) % 8)]
                                  + ids[k + 1:]))
    if n_obstacles:
        extra = (rng.randrange(n_obstacles), rng.randrange(8))
        k = rng.randrange(len(ids) + 1)
        out.append(dialect_answer(ids[:k] + [extra] + ids[k:]))
    return out


def examples(first_seed: int, n: int, clearance: float = DEFAULT_LABEL_CLEARANCE,
             labeler: str = 'visibility', n_obstacles: Sequence[int] = (2, 8),
             mode: str = 'surface', max_seed: int | None = None,
             margin: float = 0.0) -> Iterator[Example]:
    """``n`` labelled examples from seeds ``first_seed``, ``first_seed + 1``, ...

    Infeasible scenarios are skipped. ``max_seed`` (exclusive) bounds the seeds used.
    """
    made = 0
    seed = first_seed
    while made < n:
        if max_seed is not None and seed >= max_seed:
            return
        ex = example(seed, clearance, labeler, n_obstacles, mode, margin)
        seed += 1
        if ex is not None:
            made += 1
            yield ex


def stream_records(seed: int, clearance: float, n_obstacles: Sequence[int] = (2, 8),
                   ood_fraction: float = 0.0, ood_sizes: tuple[float, float] = (0.5, 1.2),
                   ood_max_obstacles: int = 10, mirror: bool = False,
                   revision_fraction: float = 0.0, extents: bool = False) -> list[dict]:
    """The dialect records of one streamed seed (deterministic in ``seed``; [] when the
    scenario has no path).

    With probability ``ood_fraction`` the scenario's box sizes are drawn from
    ``ood_sizes`` [m] and its box count from ``n_obstacles[0]..ood_max_obstacles``
    (the out-of-distribution set's shape), else ``n_obstacles`` 1 m cubes. ``mirror``
    adds the scenario mirrored in x; with probability ``revision_fraction`` a
    revision record follows each (a colliding :func:`wrong_answers` answer, the
    checker's critique, the label: :func:`fm_planner_llm.critique.revision_record`).
    """
    import random as _random

    from .critique import revision_record
    rng = _random.Random(seed)
    ood = rng.random() < ood_fraction
    n_obs = (n_obstacles[0], ood_max_obstacles) if ood else tuple(n_obstacles)
    size = tuple(ood_sizes) if ood else 1.0
    out = []
    for mirrored in ((False, True) if mirror else (False,)):
        ex = example(seed, clearance, 'visibility', n_obs, obstacle_size=size, mirror=mirrored)
        if ex is None:
            return out
        prompt, completion = ex.dialect(extents)
        out.append({'prompt': prompt, 'completion': completion, 'seed': seed})
        if rng.random() < revision_fraction:
            wrong = wrong_answers(ex.vertex_ids, len(ex.frame.problem.obstacles), rng)
            rng.shuffle(wrong)
            for w in wrong:
                rec = revision_record(ex.frame, ex.problem, prompt, w, completion)
                if rec is not None:
                    out.append(rec | {'seed': seed, 'revision': True})
                    break
    return out


def stream_dialect(queue, first_seed: int, clearance: float, chunk: int = 64,
                   **options) -> None:
    """Worker loop: put ``(records, next_seed)`` of fresh dialect records on ``queue``
    forever, ``chunk`` seeds at a time (``options``: :func:`stream_records`).

    Used by ``train --stream``; seeds count up from ``first_seed``, and
    ``next_seed`` is where a resumed stream continues.
    """
    seed = first_seed
    while True:
        recs = []
        for s in range(seed, seed + chunk):
            recs += stream_records(s, clearance, **options)
        seed += chunk
        queue.put((recs, seed))


def record(ex: Example, fmt: str) -> dict:
    """The JSONL record of one example."""
    if fmt == 'chat':
        rec = chat_example(ex.problem, ex.waypoints)
    elif fmt == 'dialect':
        prompt, completion = ex.dialect()
        rec = {'prompt': prompt, 'completion': completion}
    else:
        raise ValueError(f'unknown format {fmt!r}')
    rec['seed'] = ex.seed
    return rec


#: Planning margin of text (chat) labels [m]: 0.01 m rounding moves a point by 0.0071 m.
CHAT_LABEL_MARGIN = 0.01


def _chunk_worker(args) -> list[dict]:
    first, n, clearance, labeler, n_obs, mode, fmt = args
    margin = CHAT_LABEL_MARGIN if fmt == 'chat' else 0.0
    return [record(ex, fmt) for ex in examples(first, n, clearance, labeler, n_obs, mode,
                                               max_seed=first + 1000, margin=margin)]


def write_split(path: Path, first_seed: int, n: int, fmt: str, clearance: float,
                labeler: str, n_obstacles: Sequence[int], mode: str = 'surface',
                workers: int = 1, desc: str = '') -> int:
    """Write ``n`` records to ``path``; seeds are drawn in chunks of 1000 from ``first_seed``.

    Each chunk of seeds yields up to its size in examples, so a chunk's records come
    from its own seed range only (deterministic for any ``workers``).
    """
    from tqdm import tqdm
    chunk = 1000
    # ~5 % of random scenarios are infeasible: ask each chunk for fewer examples.
    per_chunk = int(chunk * 0.9)
    n_chunks = -(-n // per_chunk)
    jobs = [(first_seed + k * chunk, min(per_chunk, n - k * per_chunk), clearance, labeler,
             tuple(n_obstacles), mode, fmt) for k in range(n_chunks)]
    written = 0
    with open(path, 'w', encoding='utf-8') as f, tqdm(total=n, desc=desc or path.name,
                                                      unit='ex') as bar:
        if workers > 1:
            ctx = mp.get_context('spawn')
            with ctx.Pool(workers) as pool:
                for recs in pool.imap(_chunk_worker, jobs):
                    for r in recs:
                        f.write(json.dumps(r) + '\n')
                    written += len(recs)
                    bar.update(len(recs))
        else:
            for job in jobs:
                for r in _chunk_worker(job):
                    f.write(json.dumps(r) + '\n')
                    written += 1
                    bar.update(1)
    return written


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description='Generate labelled random scenarios as chat-format (or dialect) JSONL.')
    ap.add_argument('--out', required=True, help='output directory')
    ap.add_argument('--n', type=int, default=5000, help='training examples (paper: 5000)')
    ap.add_argument('--heldout', type=int, default=500, help='held-out examples')
    ap.add_argument('--labeler', choices=LABELERS, default='visibility')
    ap.add_argument('--clearance', type=float, default=DEFAULT_LABEL_CLEARANCE,
                    help='surface clearance of the labels [m] (paper: 1.0)')
    ap.add_argument('--mode', choices=('surface', 'center'), default='surface')
    ap.add_argument('--format', choices=('chat', 'dialect'), default='chat')
    ap.add_argument('--min-obstacles', type=int, default=2)
    ap.add_argument('--max-obstacles', type=int, default=8)
    ap.add_argument('--train-seed', type=int, default=TRAIN_SEED_BASE,
                    help='first training seed')
    ap.add_argument('--heldout-seed', type=int, default=HELDOUT_SEED_BASE,
                    help='first held-out seed')
    ap.add_argument('--workers', type=int, default=1)
    args = ap.parse_args(argv)
    if args.format == 'dialect' and args.labeler != 'visibility':
        ap.error('--format dialect needs --labeler visibility (labels name obstacle corners)')
    if not (0 <= args.min_obstacles <= args.max_obstacles):
        ap.error('need 0 <= --min-obstacles <= --max-obstacles')
    if args.n < 0 or args.heldout < 0:
        ap.error('--n and --heldout must be >= 0')
    # Disjoint seed ranges: chunk k of a split uses seeds [first + 1000 k, first + 1000 (k + 1)).
    span = lambda first, n: (first, first + 1000 * -(-n // 900))  # noqa: E731
    a, b = span(args.train_seed, args.n), span(args.heldout_seed, args.heldout)
    if args.n and args.heldout and a[0] < b[1] and b[0] < a[1]:
        ap.error(f'training seeds {a} and held-out seeds {b} overlap')
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n_obs = (args.min_obstacles, args.max_obstacles)
    common = dict(fmt=args.format, clearance=args.clearance, labeler=args.labeler,
                  n_obstacles=n_obs, mode=args.mode, workers=args.workers)
    n_train = write_split(out / 'train.jsonl', args.train_seed, args.n, desc='train', **common)
    n_held = write_split(out / 'heldout.jsonl', args.heldout_seed, args.heldout,
                         desc='heldout', **common) if args.heldout else 0
    meta = {'train': n_train, 'heldout': n_held, 'train_seed': args.train_seed,
            'heldout_seed': args.heldout_seed, 'labeler': args.labeler,
            'clearance': args.clearance, 'mode': args.mode, 'format': args.format,
            'obstacles': list(n_obs)}
    (out / 'meta.json').write_text(json.dumps(meta, indent=2) + '\n')
    print(f'wrote {n_train} training and {n_held} held-out records to {out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
