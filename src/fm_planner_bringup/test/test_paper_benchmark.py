"""paper_benchmark bookkeeping (no flights): cells, resuming, table assembly."""

import json

from fm_planner_bringup import paper_benchmark as pb


def test_table2_reuses_table1_trials(tmp_path):
    both = pb.plan_cells(['table1', 'table2'], 2, 0, pb.PLANNERS, tmp_path)
    t2 = [c for c in both if c.table == 'table2']
    assert {c.scenario for c in t2} == {'obs4', 'obs5'}
    assert {c.planner for c in t2} == set(pb.TABLE2_PLANNERS)
    alone = pb.plan_cells(['table2'], 1, 0, pb.PLANNERS, tmp_path)
    assert {c.scenario for c in alone} == {'s1', 's2', 'obs4', 'obs5'}
    # trial-major order: stopping early leaves every cell with the same number of trials
    assert [c.trial for c in both] == sorted(c.trial for c in both)
    assert len({c.key for c in both}) == len(both)


def _row(cell, ok=True, act=15.0, pl=14.0):
    return {'key': cell.key, 'table': cell.table, 'planner': cell.planner,
            'scenario': cell.scenario, 'setpoint_rate_hz': cell.rate, 'trial': cell.trial,
            'outcome': 'SUCCESS' if ok else 'COLLISION', 'reason': 'r', 'ACT': act,
            'PL': pl, 'reasoning_time': 0.2}


def test_report_merges_table1_rows_into_table2_and_lists_failures(tmp_path):
    cells = pb.plan_cells(['table1', 'table2'], 1, 0, ('llm_local', 'astar', 'rrt'), tmp_path)
    results = {c.key: _row(c, ok=not (c.planner == 'rrt' and c.scenario == 's2'))
               for c in cells}
    md = pb.report(results, tmp_path)
    t2 = md.split('## Table 2')[1].split('##')[0]
    assert '| llm_local | s1 | 1 |' in t2 and '| astar | obs5 | 1 |' in t2
    assert 'rrt' not in t2
    assert '## Failed trials' in md and 'table1 / rrt / s2' in md
    # results.jsonl round trip, with a line cut by a kill
    path = tmp_path / 'results.jsonl'
    path.write_text('\n'.join(json.dumps(r) for r in results.values()) + '\n{"key": "x", ')
    assert set(pb.load_results(path)) == set(results)
