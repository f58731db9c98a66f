"""The benchmark script end to end on a small run: table, JSONL, plots, paper columns."""

import json

from fm_planner_core import benchmark


def test_small_benchmark_run(tmp_path, capsys):
    out = tmp_path / 'bench'
    rc = benchmark.main(['--scenarios', 's1', '--seeds', '2', '--random', '2',
                         '--planners', 'astar', 'greedy', 'no_such_planner',
                         '--out', str(out), '--quiet'])
    assert rc == 0
    text = capsys.readouterr().out
    md = (out / 'results.md').read_text()
    assert '| s1 | astar | 2 | 100 % | 100 % |' in md       # ours, then the paper's SR
    assert '| s1 | visibility |' in md and '| random | greedy |' in md
    assert 'paper: FM-Planner (Llama-3.1-8B)' in md
    assert 'no_such_planner' in md and 'UNKNOWN_PLANNER' in md   # skipped, said so
    assert "Why A* is longer" in md and str(out / 's1.png') in text
    rows = [json.loads(line) for line in (out / 'results.jsonl').read_text().splitlines()]
    assert len(rows) == (2 + 2) * 3
    vis = {(r['scenario'], r['seed']): r['length'] for r in rows
           if r['planner'] == 'visibility' and r['ok']}
    for r in rows:
        if r['ok']:
            ref = vis[(r['scenario'], r['seed'])]
            assert r['ref_length'] == ref and r['length'] >= ref - 1e-9
    assert (out / 's1.png').stat().st_size > 10_000


def test_bad_arguments(tmp_path):
    assert benchmark.main(['--scenarios', 'nope', '--seeds', '1', '--random', '0',
                           '--out', str(tmp_path), '--quiet']) == 2
    for bad in (['--seeds', '-1'], ['--timeout', '0']):
        try:
            benchmark.main(bad + ['--out', str(tmp_path)])
        except SystemExit as exc:
            assert exc.code == 2
        else:
            raise AssertionError(f'{bad} accepted')
