"""Record the constrained-decoding mask on the 500 scenarios of the visibility baseline.

Run once, *before* a change to the corner graph, with the workspace sourced::

    python src/fm_planner_llm/test/data/make_mask_baseline.py [OUT]

The scenarios are those of ``fm_planner_core/test/data/make_visibility_baseline.py``
(same generator and variants; the problems are stored here again so that this
package's test reads only its own data). For each, on the dialect-framed problem
(:func:`~fm_planner_llm.prompt.dialect_frame`, as ``llm_local`` frames it), every node
(0 = start, 1 + 8 i + j = corner ``o<i> v<j>``, last = goal) gets: the allowed corners
(unbounded corner budget) as a hex bitmask over the (n_obstacles, 8) corners,
``goal_allowed``, ``cost_to_go`` [m] (null = unreachable) and ``hops``
(null = unreachable). Output: ``mask_baseline.json.gz`` next to this file (or OUT).
"""

from __future__ import annotations

import gzip
import importlib.util
import json
import math
import sys
from pathlib import Path

import numpy as np

from fm_planner_llm.constrained import (UNBOUNDED, CornerGraph, DecodeState,
                                        DialectConstraint)
from fm_planner_llm.prompt import dialect_frame

OUT = Path(__file__).with_name('mask_baseline.json.gz')
CORE_SCRIPT = (Path(__file__).resolve().parents[3] / 'fm_planner_core' / 'test' / 'data'
               / 'make_visibility_baseline.py')


def _core_script():
    spec = importlib.util.spec_from_file_location('make_visibility_baseline', CORE_SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


#: The core recording script: the scenarios, and problem_to_dict / problem_from_dict.
core = _core_script()


def _num(v: float):
    return float(v) if math.isfinite(v) else None


def mask_record(constraint: DialectConstraint) -> dict:
    """The mask of one framed problem, node by node (see the module docstring)."""
    g = constraint.graph
    state = DecodeState()
    allowed, goal_allowed = [], []
    for u in range(len(g.free)):
        state.at = u
        bits = np.asarray(constraint._allowed_corners(state, UNBOUNDED), dtype=bool).ravel()
        allowed.append(np.packbits(bits).tobytes().hex() if bits.size else '')
        goal_allowed.append(bool(constraint.goal_allowed(state)))
    return {'n_obstacles': g.n_obstacles, 'allowed': allowed, 'goal_allowed': goal_allowed,
            'cost_to_go': [_num(v) for v in constraint.cost_to_go],
            'hops': [_num(v) for v in constraint.hops]}


def main() -> int:
    rows = []
    for seed, variant, problem in core.baseline_problems():
        frame = dialect_frame(problem)
        c = DialectConstraint(CornerGraph.build(frame.problem))
        rows.append({'seed': seed, 'variant': variant,
                     'problem': core.problem_to_dict(problem), **mask_record(c)})
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else OUT
    with gzip.open(out, 'wt', encoding='utf-8') as f:
        json.dump({'scenarios': rows}, f, separators=(',', ':'))
    print(f'wrote {out} ({out.stat().st_size} bytes): {len(rows)} scenarios')
    return 0


if __name__ == '__main__':
    sys.exit(main())
