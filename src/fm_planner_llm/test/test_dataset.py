"""Dataset generator: chat/dialect JSONL whose labels all pass the collision checker."""

import json

import pytest

from fm_planner_core.scenarios import random_scenario
from fm_planner_llm.dataset import main, label
from fm_planner_llm.parser import parse_dialect, parse_response


def _problem(seed, clearance):
    return random_scenario(seed, n_obstacles=(2, 8), clearance=clearance).problem(
        clearance=clearance)


def _records(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_chat_labels_pass_the_checker(tmp_path):
    assert main(['--out', str(tmp_path), '--n', '40', '--heldout', '10',
                 '--train-seed', '5000', '--heldout-seed', '0']) == 0
    train, held = _records(tmp_path / 'train.jsonl'), _records(tmp_path / 'heldout.jsonl')
    assert len(train) == 40 and len(held) == 10
    assert not {r['seed'] for r in train} & {r['seed'] for r in held}
    meta = json.loads((tmp_path / 'meta.json').read_text())
    assert meta['clearance'] == 1.0 and meta['labeler'] == 'visibility'
    for rec in train + held:
        roles = [m['role'] for m in rec['messages']]
        assert roles == ['system', 'user', 'assistant']
        problem = _problem(rec['seed'], 1.0)
        # what a model trained on this text would learn: the rounded JSON answer
        parsed = parse_response(rec['messages'][-1]['content'], problem)
        assert parsed.ok and parsed.format == 'json'
        assert problem.checker().path_free(parsed.waypoints), rec['seed']
        assert parsed.waypoints[0] == pytest.approx(problem.start, abs=0.006)
        assert parsed.waypoints[-1] == pytest.approx(problem.goal, abs=0.006)
        assert 'at least 1.0 m' in rec['messages'][1]['content']


def test_dialect_labels_decode_to_collision_free_paths(tmp_path):
    assert main(['--out', str(tmp_path), '--n', '40', '--heldout', '0', '--format', 'dialect',
                 '--clearance', '0.7', '--train-seed', '7000']) == 0
    recs = _records(tmp_path / 'train.jsonl')
    assert len(recs) == 40
    for rec in recs:
        assert rec['prompt'].startswith('S ') and rec['prompt'].endswith(' >')
        assert rec['completion'].startswith('W') and rec['completion'].endswith('G')
        problem = _problem(rec['seed'], 0.7)
        parsed = parse_dialect(rec['completion'], problem)
        assert parsed.ok, parsed.message
        assert problem.checker().path_free(parsed.waypoints), rec['seed']


def test_rrt_labels_pass_the_checker():
    problem = _problem(5003, 1.0)
    wps, ids, frame = label(problem, 'rrt', seed=1)
    assert ids is None and problem.checker().path_free(wps)


def test_overlapping_seed_ranges_are_refused(tmp_path):
    with pytest.raises(SystemExit):
        main(['--out', str(tmp_path), '--n', '100', '--heldout', '100',
              '--train-seed', '0', '--heldout-seed', '50'])


def test_dialect_needs_visibility_labels(tmp_path):
    with pytest.raises(SystemExit):
        main(['--out', str(tmp_path), '--n', '5', '--format', 'dialect', '--labeler', 'rrt'])
