"""Safety benchmark bookkeeping (no missions flown here)."""

import math

from fm_planner_bringup import safety_benchmark as sb


def row(cond, scen, outcome, act=20.0, holds=0, clearance=0.4, stops=()):
    return {'key': f'{cond}|{scen}', 'condition': cond, 'scenario': scen, 'outcome': outcome,
            'ACT': act, 'holds': holds, 'min_clearance': clearance,
            'stop_distances': list(stops), 'reason': 'r|x', 'commit': 'abc', 'model_sha256': 'f'}


def test_plan_trials_makes_seeded_random_scenarios_once(tmp_path):
    trials = sb.plan_trials(['s1'], 2, ['0s', '3s'], tmp_path)
    assert [t.key.split('|')[0] for t in trials] == ['0s'] * 3 + ['3s'] * 3
    files = sorted((tmp_path / 'scenarios').glob('*.yaml'))
    assert len(files) == 2
    before = [f.read_text() for f in files]
    sb.plan_trials(['s1'], 2, ['0s'], tmp_path)
    assert [f.read_text() for f in files] == before


def test_random_scenarios_have_varied_sizes(tmp_path):
    from fm_planner_core.scenarios import load_scenario
    sb.plan_trials([], 5, ['0s'], tmp_path)
    sizes = {o.size[0] for f in (tmp_path / 'scenarios').glob('*.yaml')
             for o in load_scenario(str(f)).obstacles}
    assert min(sizes) >= 0.5 and max(sizes) <= 1.2 and len(sizes) > 3


def test_summary_counts_collisions_holds_and_stops():
    rows = [row('3s', 's1', 'SUCCESS', holds=2, stops=[0.3, 0.6]),
            row('3s', 's2', 'COLLISION', clearance=-0.01),
            row('3s', 'obs4', 'NO_SAFE_PATH', act=math.nan)]
    s = sb.summarize(rows)
    assert (s['n'], s['collisions'], s['holds'], s['no_safe_path']) == (3, 1, 2, 1)
    assert s['SR'] == 1 / 3 and s['ACT'] == 20.0
    assert s['min_clearance'] == -0.01 and s['max_stop'] == 0.6
    text = sb.report({r['key']: r for r in rows})
    assert '| 3s | 3 | 1 | 33 % |' in text and 'r/x' in text
    # Who planned: rows without PlanReports say so ('–'), never a share.
    assert '| 0.60 | 1 | – | – | – | – |' in text


def test_table_says_how_many_missions_shared_the_machine():
    rows = [row('3s', 's1', 'SUCCESS'), row('3s', 's2', 'SUCCESS')]
    rows[1]['workers'] = 2
    assert sb.summarize(rows)['at_once'] == '1/2'
    assert 'missions at once' in sb.report({r['key']: r for r in rows})


def test_hog_trials_fly_alone_after_the_rest(tmp_path, monkeypatch):
    flown = []

    def fake_fly_all(trials, args, out, prov, fly_one=None, workers=None):
        flown.append(([t.condition for t in trials], workers))
        return iter(())
    monkeypatch.setattr(sb, 'fly_all', fake_fly_all)
    monkeypatch.setattr(sb, 'ensure_ros_domain', lambda: None, raising=False)
    sb.main(['--out', str(tmp_path), '--scenarios', 's1', '--random', '0', '--workers', '2'])
    assert flown == [(['0s', '3s', '10s'], None), (['0s+hog'], 1)]
    flown.clear()
    sb.main(['--out', str(tmp_path), '--scenarios', 's1', '--random', '0', '--workers', '2',
             '--hog-workers', '2'])
    assert flown == [(['0s', '3s', '10s'], None), (['0s+hog'], 2)]


def test_table_says_who_planned():
    rows = [row('0s', 's1', 'SUCCESS'), row('0s', 's2', 'SUCCESS')]
    rows[0]['plan_reports'] = [{'raw_valid': True}, {'raw_valid': False, 'repaired': True}]
    rows[1]['plan_reports'] = [{'raw_valid': False, 'fallback_used': True},
                               {'raw_valid': True}]
    text = sb.report({r['key']: r for r in rows})
    assert '| 4 | 50 % | 25 % | 25 % |' in text and 'raw-valid' in text


def test_conditions_inject_delay_and_raise_the_deadline(tmp_path):
    class A:
        timeout, record = 100.0, False
    opt = sb.mission_options(sb.Trial('s1', '10s'), A(), tmp_path)
    assert opt.extra_params['planner'] == {'llm_local.delay': 10.0, 'timeout': 20.0}
    assert opt.fallback == ''


def test_other_endings_are_counted_and_plotted(tmp_path):
    rows = [row('10s', 's1', 'SUCCESS'), row('10s', 's2', 'FAILED'),
            row('10s', 'obs4', 'NO_SAFE_PATH'), row('0s', 's1', 'TIMEOUT')]
    s = sb.summarize(rows[:3])
    assert (s['no_safe_path'], s['other'], s['collisions']) == (1, 1, 0)
    assert 'other endings' in sb.report({r['key']: r for r in rows})
    sb.plot_summary(tmp_path / 'summary.png', {r['key']: r for r in rows})
    assert (tmp_path / 'summary.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
