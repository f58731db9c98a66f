"""Record the visibility planner's answers on 500 seeded random scenarios (a fixture).

Run once, *before* a change to the corner-graph search, from a shell with the
workspace sourced::

    python src/fm_planner_core/test/data/make_visibility_baseline.py [OUT]

It writes ``visibility_baseline.json.gz`` next to this file (or OUT): for every scenario the
problem itself (so the test does not depend on the generator staying the same) and
the planner's answer (waypoints [m], length [m], vertex ids, arc segments, or the
error code). ``test_corner_graph.py`` asserts that today's code gives the same
optimum. The scenarios are :func:`~fm_planner_core.scenarios.random_scenario` seeds
0..499 (2-8 boxes), with variants chosen by ``seed % 5`` so that the per-altitude
radii and centre mode are covered too (see :func:`baseline_problems`).
"""

from __future__ import annotations

import gzip
import json
import math
import sys
from pathlib import Path

import numpy as np

from fm_planner_core.geometry import Bounds, Box, boxes_from_iterable, path_length
from fm_planner_core.planning import Deadline, PlanningError, PlanningProblem
from fm_planner_core.scenarios import random_scenario

N_SCENARIOS = 500
#: The paper's literal rule: 1.2 m from obstacle centres (``mode='center'``) [m].
PAPER_CENTER_CLEARANCE = 1.2
OUT = Path(__file__).with_name('visibility_baseline.json.gz')


def baseline_problems(n: int = N_SCENARIOS):
    """(seed, variant, problem) for seeds 0..n-1.

    Variants by ``seed % 5``: 0, 1 the paper setting (1 m cubes on the floor, 0.5 m
    altitude, surface clearance 0.7 m); 2 flight at 1.3 m over 1 m cubes (every box
    is 0.3 m below: planar radius sqrt(0.7^2 - 0.3^2)); 3 centre mode at the paper's
    1.2 m; 4 flight at 0.9 m among boxes 0.3, 1.0 or 2.0 m tall (mixed radii).
    """
    for seed in range(n):
        variant = seed % 5
        if variant == 2:
            sc = random_scenario(seed, altitude=1.3)
        elif variant == 4:
            sc = random_scenario(seed, altitude=0.9)
            rng = np.random.default_rng(10_000 + seed)
            boxes = []
            for b in sc.obstacles:
                h = float(rng.choice([0.3, 1.0, 2.0]))
                boxes.append(Box((b.center[0], b.center[1], 0.5 * h),
                                 (b.size[0], b.size[1], h), id=b.id))
            sc = type(sc)(**{**sc.__dict__, 'obstacles': tuple(boxes)})
        else:
            sc = random_scenario(seed)
        if variant == 3:
            problem = sc.problem(clearance=PAPER_CENTER_CLEARANCE, mode='center')
        else:
            problem = sc.problem()
        # Recorded before the bounds had a clearance: the centre could touch the faces.
        yield seed, variant, problem.with_(bounds_clearance=0.0)


def problem_to_dict(p: PlanningProblem) -> dict:
    return {'start': list(p.start), 'goal': list(p.goal),
            'obstacles': [o.to_dict() for o in p.obstacles],
            'bounds': p.bounds.to_dict(), 'clearance': p.clearance, 'mode': p.mode,
            'step': p.step}


def problem_from_dict(d: dict, bounds_clearance: float = 0.0) -> PlanningProblem:
    """Inverse of :func:`problem_to_dict`. The recordings predate the bounds clearance
    (the centre could touch the faces), so the default rebuilds them with 0."""
    return PlanningProblem(tuple(d['start']), tuple(d['goal']),
                           tuple(boxes_from_iterable(d['obstacles'])),
                           Bounds.from_dict(d['bounds']), d['clearance'], d['mode'],
                           d['step'], bounds_clearance=bounds_clearance)


def main() -> int:
    from fm_planner_core.planners.visibility import VisibilityPlanner
    planner = VisibilityPlanner()
    rows = []
    for seed, variant, problem in baseline_problems():
        row = {'seed': seed, 'variant': variant, 'problem': problem_to_dict(problem)}
        try:
            res = planner.plan(problem, Deadline(120.0))
            row.update(ok=True, waypoints=[list(w) for w in res.waypoints],
                       length=path_length(res.waypoints),
                       vertex_ids=[list(v) for v in res.info['vertex_ids']],
                       arc_segments=res.info['arc_segments'])
        except PlanningError as exc:
            row.update(ok=False, error=exc.code.name)
        rows.append(row)
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else OUT
    with gzip.open(out, 'wt', encoding='utf-8') as f:
        json.dump({'scenarios': rows}, f, separators=(',', ':'))
    n_ok = sum(r['ok'] for r in rows)
    print(f'wrote {out} ({out.stat().st_size} bytes): {len(rows)} scenarios, {n_ok} solved')
    assert all(math.isfinite(r['length']) for r in rows if r['ok'])
    return 0


if __name__ == '__main__':
    sys.exit(main())
