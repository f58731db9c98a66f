"""evaluate_llm writes llm_small.json with every metric per mode, planner and group,
its provenance, and resumes from its per-query rows."""

import json

from fm_planner_llm.evaluate import GROUPS, METRICS, anatomy, anatomy_table, main, obstacles_table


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
    # per obstacle count: the queries add up, and so does the greedy raw validity
    s = doc['results']['syntax']['corner_random']['heldout']
    by = s['raw_valid_greedy_by_obstacles']
    assert sum(q for q, _ in by.values()) == 3 and all(2 <= int(c) <= 8 for c in by)
    assert abs(sum(q * f for q, f in by.values()) / 3 - s['raw_valid_greedy']) < 1e-9
    assert doc['classical']['astar']['heldout']['n'] == 1
    n_rows = len(rows.read_text().splitlines())
    assert n_rows == 1 + 3 * 2 * 7 + 3  # meta + modes x planners x queries + astar
    assert doc['ood_seeds'][0] >= 300_000 and doc['split'] == 'heldout'
    assert '| collision | corner_random | heldout | 3 |' in out.read_text()
    # where first answers go wrong: every labelled query counted once; under syntax the
    # oracle's first answer is the straight line W G, so whenever it fails it fails at
    # the first obstacle, with fewer corners than the label
    for mode in ('syntax', 'collision', 'guided'):
        for g, n in (('heldout', 3), ('ood', 2)):
            a = doc['anatomy'][mode]['corner_random'][g]
            assert a['n'] == n and abs(a['exact'] + a['valid_other'] + a['invalid'] - 1) < 1e-9
    a = doc['anatomy']['syntax']['corner_argmin']['heldout']
    if a['invalid']:
        assert a['first_wrong']['first_obstacle'] == 1.0 and a['corners']['fewer'] == 1.0
    assert 'first wrong: obstacle / corner / later' in out.read_text()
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


def test_obstacle_count_table_lists_every_count_of_the_model():
    s = {'raw_valid_greedy_by_obstacles': {'2': [4, 1.0], '8': [2, 0.5]}}
    table = obstacles_table({'syntax': {'llm_local': {'heldout': s, 'ood': None}}})
    assert '| 2 obstacles | 8 obstacles |' in table
    assert '| syntax | heldout | 100.0 % (4) | 50.0 % (2) |' in table
    assert obstacles_table({'syntax': {'corner_random': {'heldout': s}}}) == ''


def test_anatomy_says_where_first_answers_leave_the_label():
    labels = {'a': 'W o1 v2 o3 v4 G', 'b': 'W o0 v1 G'}
    rows = [
        {'scenario': 'a', 'greedy_output': 'W o1 v2 o3 v4 G', 'greedy_raw_valid': True},
        {'scenario': 'a', 'greedy_output': 'W o1 v3 G', 'greedy_raw_valid': True},
        {'scenario': 'a', 'greedy_output': 'W o1 v2 G', 'greedy_raw_valid': False},
        {'scenario': 'a', 'greedy_output': 'W o1 v5 o3 v4 G', 'greedy_raw_valid': False},
        {'scenario': 'b', 'greedy_output': 'W G', 'greedy_raw_valid': False},
        {'scenario': 'b', 'greedy_output': 'W o2 v1 o4 v4 G', 'greedy_raw_valid': False},
        {'scenario': 'c', 'greedy_output': 'W G', 'greedy_raw_valid': False},   # no label
        {'scenario': 'b', 'greedy_output': None, 'greedy_raw_valid': False},    # older row
    ]
    a = anatomy(rows, labels)
    assert a['n'] == 6 and a['exact'] == 1 / 6 and a['valid_other'] == 1 / 6
    assert a['invalid'] == 4 / 6
    assert a['first_wrong'] == {'first_obstacle': 0.5, 'first_corner': 0.25, 'later': 0.25}
    assert a['corners'] == {'fewer': 0.5, 'same': 0.25, 'more': 0.25}
    assert anatomy(rows[6:], labels) is None
    table = anatomy_table({'anatomy': {'syntax': {'llm_local': {'heldout': a, 'ood': None}}}})
    assert ('| syntax | llm_local | heldout | 6 | 16.7 % | 16.7 % | 66.7 % '
            '| 50.0 % / 25.0 % / 25.0 % | 50.0 % / 25.0 % / 25.0 % |') in table
    none_bad = anatomy(rows[:2], labels)
    assert '| 2 | 50.0 % | 50.0 % | 0.0 % | — | — |' in anatomy_table(
        {'anatomy': {'syntax': {'llm_local': {'heldout': none_bad}}}})
    assert anatomy_table({}) == ''
