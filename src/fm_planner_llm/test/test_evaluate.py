"""evaluate_llm writes llm_small.json with every metric per mode, planner and group,
its provenance, and resumes from its per-query rows."""

import json

from fm_planner_llm.evaluate import GROUPS, METRICS, main


def test_json_document_and_resume(tmp_path):
    out, rows = tmp_path / 'llm_small.md', tmp_path / 'rows.jsonl'
    argv = ['--planners', 'corner_random', 'corner_argmin', '--paper', 's1',
            '--paper-repeats', '2', '--random', '3', '--baselines', 'astar',
            '--baseline-random', '1', '--out', str(out), '--rows', str(rows)]
    assert main(argv) == 0
    doc = json.loads(out.with_suffix('.json').read_text())
    assert len(doc['model_sha256']) == 64 and doc['commit'] and 'evaluate_llm' in doc['command']
    assert doc['settings']['heldout_first_seed'] == 100_000
    for mode in ('syntax', 'collision', 'guided'):
        for planner in ('corner_random', 'corner_argmin'):
            for g in GROUPS:
                s = doc['results'][mode][planner][g]
                assert set(s) == set(METRICS) and s['n'] == (2 if g == 'paper' else 3)
    assert doc['results']['guided']['corner_argmin']['heldout']['pl_ratio_raw'] == 1.0
    assert doc['classical']['astar']['heldout']['n'] == 1
    n_rows = len(rows.read_text().splitlines())
    assert n_rows == 1 + 3 * 2 * 5 + 3  # meta + modes x planners x queries + astar
    assert '| collision | corner_random | heldout | 3 |' in out.read_text()
    # resumed: nothing is measured again, the document is the same
    assert main(argv + ['--resume']) == 0
    assert len(rows.read_text().splitlines()) == n_rows
    again = json.loads(out.with_suffix('.json').read_text())
    assert again['results'] == doc['results']
