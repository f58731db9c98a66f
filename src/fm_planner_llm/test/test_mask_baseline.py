"""The constrained-decoding mask built on core's corner graph equals the recorded one.

``data/mask_baseline.json.gz`` was recorded by ``data/make_mask_baseline.py`` before
the mask moved onto :mod:`fm_planner_core.corner_graph`: 500 seeded random scenarios
(2-8 boxes; paper setting, flight over low boxes, centre mode, mixed heights), each
framed as ``llm_local`` frames it, with every node's allowed corners, ``goal_allowed``,
cost-to-go and hops.
"""

import gzip
import importlib.util
import json
from pathlib import Path

import numpy as np

from fm_planner_llm.constrained import CornerGraph, DialectConstraint
from fm_planner_llm.prompt import dialect_frame

DATA = Path(__file__).parent / 'data'


def _recorder():
    spec = importlib.util.spec_from_file_location('make_mask_baseline',
                                                  DATA / 'make_mask_baseline.py')
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_mask_on_the_core_corner_graph_equals_the_recorded_mask():
    with gzip.open(DATA / 'mask_baseline.json.gz', 'rt', encoding='utf-8') as f:
        rows = json.load(f)['scenarios']
    assert len(rows) == 500
    recorder = _recorder()
    record = recorder.mask_record
    n_nodes = 0
    for row in rows:
        frame = dialect_frame(recorder.core.problem_from_dict(row['problem']))
        got = record(DialectConstraint(CornerGraph.build(frame.problem)))
        seed = row['seed']
        assert got['n_obstacles'] == row['n_obstacles'], seed
        assert got['allowed'] == row['allowed'], seed
        assert got['goal_allowed'] == row['goal_allowed'], seed
        assert got['hops'] == row['hops'], seed
        want = np.array([np.inf if v is None else v for v in row['cost_to_go']])
        have = np.array([np.inf if v is None else v for v in got['cost_to_go']])
        assert np.array_equal(np.isinf(want), np.isinf(have)), seed
        assert np.allclose(have[np.isfinite(have)], want[np.isfinite(want)],
                           rtol=0.0, atol=1e-9), seed
        n_nodes += len(row['hops'])
    assert n_nodes > 500 * 10  # the fixture is not trivially empty
