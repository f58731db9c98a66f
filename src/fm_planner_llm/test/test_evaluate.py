"""evaluate_llm writes llm_small.json with every metric per mode, planner and group,
its provenance, and resumes from its per-query rows."""

import json

from fm_planner_llm.evaluate import GROUPS, METRICS, main


def test_json_document_and_resume(tmp_path):
    out, rows = tmp_path / 'llm_small.md', tmp_path / 'rows.jsonl'
    argv = ['--planners', 'corner_random', 'corner_argmin', '--paper', 's1',
            '--paper-repeats', '2', '--random', '3', '--baselines', 'astar',
            '--baseline-random', '1', '--ood', '2', '--out', str(out), '--rows', str(rows)]
    assert main(argv) == 0
    doc = json.loads(out.with_suffix('.json').read_text())
    assert len(doc['model_sha256']) == 64 and doc['commit'] and 'evaluate_llm' in doc['command']
    assert doc['settings']['heldout_first_seed'] == 100_000
    for mode in ('syntax', 'collision', 'guided'):
        for planner in ('corner_random', 'corner_argmin'):
            for g in GROUPS:
                s = doc['results'][mode][planner][g]
                assert set(s) == set(METRICS) and s['n'] == {'paper': 2, 'heldout': 3,
                                                             'ood': 2}[g]
                # model-free planners have no critique rounds: the same numbers
                assert s['raw_valid_greedy_critique'] == s['raw_valid_greedy']
                assert s['raw_valid_by_round'] == [s['raw_valid_greedy']]
    assert doc['results']['guided']['corner_argmin']['heldout']['pl_ratio_raw'] == 1.0
    assert doc['classical']['astar']['heldout']['n'] == 1
    n_rows = len(rows.read_text().splitlines())
    assert n_rows == 1 + 3 * 2 * 7 + 3  # meta + modes x planners x queries + astar
    assert doc['ood_seeds'][0] >= 300_000 and doc['split'] == 'heldout'
    assert '| collision | corner_random | heldout | 3 |' in out.read_text()
    # resumed: nothing is measured again, the document is the same
    assert main(argv + ['--resume']) == 0
    assert len(rows.read_text().splitlines()) == n_rows
    again = json.loads(out.with_suffix('.json').read_text())
    assert again['results'] == doc['results']


def test_model_free_numbers_are_reused_from_an_earlier_document(tmp_path):
    out, rows = tmp_path / 'a.md', tmp_path / 'a.jsonl'
    argv = ['--planners', 'corner_random', '--decodings', 'syntax', '--paper', 's1',
            '--paper-repeats', '1', '--random', '2', '--baselines', 'astar',
            '--baseline-random', '1']
    assert main(argv + ['--out', str(out), '--rows', str(rows)]) == 0
    first = json.loads(out.with_suffix('.json').read_text())
    out2, rows2 = tmp_path / 'b.md', tmp_path / 'b.jsonl'
    assert main(argv + ['--out', str(out2), '--rows', str(rows2), '--reuse-baselines',
                        str(out.with_suffix('.json'))]) == 0
    assert len(rows2.read_text().splitlines()) == 1  # nothing measured again
    second = json.loads(out2.with_suffix('.json').read_text())
    assert second['results'] == first['results'] and second['classical'] == first['classical']
    assert second['baselines_from']['file'] == str(out.with_suffix('.json'))
    # other scenarios: refused
    import pytest
    with pytest.raises(SystemExit, match='other settings'):
        main(argv[:-2] + ['--baseline-random', '2', '--reuse-baselines',
                          str(out.with_suffix('.json')), '--rows', str(tmp_path / 'c')])
