"""paper_benchmark bookkeeping (no flights): cells, resuming, table assembly."""

import json
import subprocess
from pathlib import Path

import pytest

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



def test_random_cells_fly_solvable_scenarios_drawn_once(tmp_path):
    from fm_planner_core.scenarios import admits_path, load_scenario, random_scenario
    from fm_planner_core.scenarios import save_scenario
    rnd = tmp_path / 'scenarios'
    rnd.mkdir()
    # An older run's file: seed 10_002 (no path) saved without the mark is drawn again.
    save_scenario(random_scenario(10_002), rnd / 'random_2.yaml')
    cells = pb.plan_cells(['random'], 1, 4, ('astar', 'rrt'), tmp_path)
    assert len(cells) == 8 and {c.table for c in cells} == {'random'}
    scens = [load_scenario(rnd / f'random_{k}.yaml') for k in range(4)]
    seeds = [sc.seed for sc in scens]
    assert seeds == sorted(set(seeds)) and seeds[0] == pb.RANDOM_SEED0
    assert 10_002 not in seeds and all(admits_path(sc) for sc in scens)
    # Kept: a second plan reads the files instead of drawing again (same content).
    stamp = [(rnd / f'random_{k}.yaml').stat().st_mtime_ns for k in range(4)]
    pb.plan_cells(['random'], 1, 4, ('astar',), tmp_path)
    assert stamp == [(rnd / f'random_{k}.yaml').stat().st_mtime_ns for k in range(4)]
    # The report says which seeds were flown and which were skipped for having no path.
    rows = {c.key: {**_row(c), 'scenario': load_scenario(c.scenario).name} for c in cells}
    md = pb.report(rows, tmp_path)
    assert f'4 scenarios from seeds 10000..{seeds[-1]}' in md
    assert 'Skipped, having none: 10002.' in md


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


# -- fairness: the same fallback for every row; plan reports in the tables --------------------
def test_every_planner_flies_with_the_same_fallback(tmp_path):
    cells = pb.plan_cells(['table1'], 1, 0, pb.PLANNERS, tmp_path)
    for fallback in ('', 'astar'):
        args = pb.build_parser().parse_args(['--fallback', fallback] if fallback else [])
        opts = [pb.mission_options(c, args, tmp_path) for c in cells]
        assert {o.planner for o in opts} == set(pb.PLANNERS)
        assert {o.fallback for o in opts} == {fallback}


def _report(raw=True, repaired=False, fallback=False):
    return {'trigger': 'goal_pose', 'raw_valid': raw, 'repaired': repaired,
            'fallback_used': fallback, 'planner_used': 'astar' if fallback else 'llm_local',
            'model_sha256': 'ab' * 32}


PROV = {'commit': 'c' * 40, 'model_sha256': 'ab' * 32, 'command': 'python -m x --trials 1'}


def _flown(cell, prov=PROV, fallback='', reports=()):
    return {**_row(cell), 'fallback': fallback, 'plan_reports': list(reports), **prov}


def test_tables_show_plan_shares_and_who_flew_them(tmp_path):
    cells = pb.plan_cells(['table1', 'table2', 'table3', 'physical'], 1, 0,
                          ('llm_local', 'astar'), tmp_path)
    other = {**PROV, 'commit': 'd' * 40 + '-dirty.0123abcd'}
    results = {}
    for c in cells:
        if c.planner == 'llm_local' and c.scenario == 's1' and c.table == 'table1':
            # 4 plans: 2 raw-valid, 1 repaired, 1 from the fallback
            reports = [_report(), _report(), _report(False, True), _report(False, False, True)]
            results[c.key] = _flown(c, other, reports=reports)
        else:
            results[c.key] = _flown(c, reports=[_report()])
    results['legacy'] = {**_row(pb.Cell('table1', 'rrt', 's1', 20, 0)), 'key': 'legacy'}
    md = pb.report(results, tmp_path, PROV)
    assert 'Generated by `python -m x --trials 1` at commit ' + 'c' * 40 in md
    t1 = md.split('## Table 1')[1].split('##')[0]
    assert '| llm_local | s1 | 1 |' in t1 and '| 4 | 50 % | 25 % | 25 % |' in t1
    assert '| rrt | s1 | 1 |' in t1 and '| – | – | – | – |' in t1   # no reports: unknown
    assert f'commit {"c" * 10} (' in t1 and f'{"d" * 10}-dirty.0123abcd (1)' in t1
    assert 'unknown (1)' in t1 and 'fallback none; plans answered by model(s) ababababab; obstacles camera; real time.' in t1
    t3 = md.split('## Table 3')[1].split('##')[0]
    assert f'Flown by commit {"c" * 10};' in t3 and '| 1 | 100 % | 0 % | 0 % |' in t3
    for section in md.split('\n## ')[1:]:     # every table row has the header's columns
        table = [line for line in section.splitlines() if line.startswith('|')]
        assert len({len(line.split('|')) for line in table}) == 1, section


def test_resume_refuses_rows_of_another_commit_model_or_fallback(tmp_path):
    cells = pb.plan_cells(['table1'], 1, 0, ('llm_local', 'astar'), tmp_path)
    new = {**PROV, 'commit': 'e' * 40}
    results = {cells[0].key: _flown(cells[0]),                      # other commit
               cells[1].key: _flown(cells[1], new),                 # this run's: reused
               cells[2].key: _flown(cells[2], {**new, 'model_sha256': 'ff' * 32})}
    assert pb.cells_to_fly(cells, {}, new, '') == cells
    with pytest.raises(pb.StaleRows) as err:
        pb.cells_to_fly(cells, results, new, '')
    msg = str(err.value)
    assert '2 of the 4 planned trials' in msg and f'commit {"c" * 10}' in msg
    assert 'ffffffffff' in msg and '--reuse-other-commits' in msg
    assert pb.cells_to_fly(cells, results, new, '', reuse_other_commits=True) == cells[3:]
    assert pb.cells_to_fly(cells, results, new, '', refly_other_commits=True) == \
        [cells[0], cells[2], cells[3]]
    # A row of another fallback setting is never reused, even with --reuse-other-commits.
    results[cells[1].key] = _flown(cells[1], new, fallback='astar')
    with pytest.raises(pb.StaleRows, match='fallback astar'):
        pb.cells_to_fly(cells, results, new, '', reuse_other_commits=True)
    # Rows without provenance (flown before it was recorded) are another commit's.
    legacy = {c.key: {**_row(c), 'fallback': ''} for c in cells}
    with pytest.raises(pb.StaleRows, match='commit unknown'):
        pb.cells_to_fly(cells, legacy, new, '')


def test_main_refuses_before_flying_and_reports_with_provenance(tmp_path, capsys):
    out = tmp_path / 'bench'
    out.mkdir()
    cell = pb.plan_cells(['table1'], 1, 0, ('astar',), out)[0]
    row = _flown(cell, reports=[_report()])
    (out / 'results.jsonl').write_text(json.dumps(row) + '\n')
    argv = ['--tables', 'table1', '--planners', 'astar', '--trials', '1', '--out', str(out)]
    assert pb.main(argv) == 2                    # commit c*40 is not this checkout's
    assert 'were flown differently from this run' in capsys.readouterr().err
    assert not (out / 'runs').exists() and not (out / 'results.md').exists()
    assert pb.main(argv + ['--report-only']) == 0
    md = (out / 'results.md').read_text()
    assert '--report-only' in md.splitlines()[2]
    assert pb.git_commit(Path(pb.__file__).resolve().parent) in md


def _git(repo, *a):
    subprocess.run(['git', '-C', str(repo), '-c', 'user.name=t', '-c', 'user.email=t@t',
                    *a], check=True, capture_output=True)


def test_commit_is_marked_dirty_by_code_changes_not_by_the_output_folder(tmp_path):
    repo = tmp_path / 'repo'
    (repo / 'out').mkdir(parents=True)
    (repo / 'code.py').write_text('a = 1\n')
    (repo / 'out' / 'results.jsonl').write_text('{}\n')
    _git(repo, 'init', '-q')
    _git(repo, 'add', '.')
    _git(repo, 'commit', '-qm', 'x')
    head = subprocess.run(['git', '-C', str(repo), 'rev-parse', 'HEAD'], check=True,
                          capture_output=True, text=True).stdout.strip()
    assert pb.git_commit(repo, exclude=repo / 'out') == head
    (repo / 'out' / 'results.jsonl').write_text('{"more": 1}\n')
    (repo / 'scratch.txt').write_text('untracked\n')
    assert pb.git_commit(repo, exclude=repo / 'out') == head
    (repo / 'code.py').write_text('a = 2\n')
    one = pb.git_commit(repo, exclude=repo / 'out')
    assert one.startswith(head + '-dirty.') and len(one) == len(head) + 15
    (repo / 'code.py').write_text('a = 3\n')
    assert pb.git_commit(repo, exclude=repo / 'out') not in (one, head)   # another diff
    assert pb.git_commit(tmp_path / 'elsewhere') == 'unknown'


def test_rows_flown_with_other_obstacles_or_clock_are_never_mixed(tmp_path):
    cells = pb.plan_cells(['table1'], 1, 0, ('astar',), tmp_path)
    camera = {c.key: {**_flown(c), 'fallback': ''} for c in cells}      # pre-setting rows
    lockstep = {'obstacles': 'ground_truth', 'lockstep': True}
    # Old rows count as camera / real time: same settings, reused.
    assert pb.cells_to_fly(cells, camera, PROV, '', settings=dict(pb.SETTINGS)) == []
    with pytest.raises(pb.StaleRows, match='--refly-other-commits'):
        pb.cells_to_fly(cells, camera, PROV, '', reuse_other_commits=True, settings=lockstep)
    assert pb.cells_to_fly(cells, camera, PROV, '', refly_other_commits=True,
                           settings=lockstep) == cells


def test_tables_name_the_decoding_of_the_models_answers():
    rows = [{'plan_reports': [{'decoding': 'collision'}, {'decoding': 'none'}]},
            {'plan_reports': [{'decoding': 'collision'}, {'decoding': 'syntax'}]}]
    text = pb.flown_by(rows)
    assert 'model decoding collision (2 plans), syntax (1 plans)' in text
    assert 'decoding' not in pb.flown_by([{'plan_reports': [{'decoding': 'none'}]}])


def _slow_fly(cell, args, out, prov):
    """A stand-in mission for the pool test: cell 0 is quick, the rest would take long."""
    import os
    import signal
    import time
    if cell:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)   # as a mission stopping slowly
    (Path(out) / f'started_{cell}_{os.getpid()}').touch()
    time.sleep(0.2 if cell == 0 else 60.0)
    return {'outcome': 'INTERRUPTED'}


def test_a_stopped_pool_starts_no_queued_mission_and_leaves_no_worker(tmp_path):
    import argparse
    import time
    gen = pb.fly_all(list(range(8)), argparse.Namespace(workers=2), tmp_path, {},
                     fly_one=_slow_fly)
    cell, row = next(gen)                     # the caller sees INTERRUPTED and stops
    assert cell == 0 and row['outcome'] == 'INTERRUPTED'
    pids = {int(p.name.split('_')[-1]) for p in tmp_path.glob('started_*')}
    gen.close()
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(Path(f'/proc/{p}').exists() for p in pids):
        time.sleep(0.1)
    assert not any(Path(f'/proc/{p}').exists() and 'zombie' not in
                   Path(f'/proc/{p}/status').read_text().lower() for p in pids)
    assert len(list(tmp_path.glob('started_*'))) <= 3        # not the 8 queued


def test_the_header_adds_up_the_runs_that_flew_the_tables(tmp_path):
    """runs.jsonl: each run that flew missions; the header sums the wall time of the
    runs of the rows' commits (a protocol flown in two runs: ground truth, then the
    camera tasks), never a run of another commit."""
    cells = pb.plan_cells(['table1'], 1, 0, ('astar',), tmp_path)
    results = {c.key: _flown(c, reports=[_report()]) for c in cells}
    args = pb.build_parser().parse_args(['--tables', 'table1', '--workers', '2'])
    pb.record_run(tmp_path, PROV, args, 2, 600.0)
    pb.record_run(tmp_path, PROV, pb.build_parser().parse_args(['--tables', 'physical']),
                  3, 120.0)
    pb.record_run(tmp_path, {**PROV, 'commit': 'e' * 40}, args, 9, 999.0)
    (tmp_path / pb.RUNS_FILE).open('a').write('{"cut by a kill": \n')
    runs = pb.load_runs(tmp_path)
    assert [r['flown'] for r in runs] == [2, 3, 9]
    assert runs[0]['workers'] == 2 and runs[0]['settings'] == pb.run_settings(args)
    md = pb.report(results, tmp_path, PROV)
    assert 'Flown by 2 run(s) of 5 missions in 12.0 min of wall time in all' in md
    assert '999' not in md and '16.6 min' not in md
    # No run recorded for these commits: no such sentence.
    assert 'run(s) of' not in pb.report(results, tmp_path / 'nowhere', PROV)


def test_a_mission_that_could_not_start_for_a_taken_port_is_a_harness_failure():
    """Only a start-up failure for a taken port, before anything flew, is flown again."""
    from fm_planner_bringup.paper_benchmark import start_failed
    taken = ("process 'vehicle' exited with code 2; last output:\n"
             "    vehicle: [Errno 98] Address already in use")
    assert start_failed({'outcome': 'ERROR', 'reason': taken, 'ACT': float('nan')})
    assert not start_failed({'outcome': 'ERROR', 'reason': taken, 'ACT': 12.5})
    assert not start_failed({'outcome': 'ERROR', 'reason': 'process exited with code 1',
                             'ACT': float('nan')})
    assert not start_failed({'outcome': 'NO_SAFE_PATH', 'reason': taken, 'ACT': 0.0})
