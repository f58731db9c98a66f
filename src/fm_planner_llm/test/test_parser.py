"""Parser corpus: realistic and hostile model answers, each with its expected result."""

import math
from pathlib import Path

import pytest
import yaml

from fm_planner_core.planners.visibility import EPSILON, inflated_vertices
from fm_planner_core.scenarios import load_scenario
from fm_planner_llm.parser import ParseErrorKind, parse_dialect, parse_response
from fm_planner_llm.prompt import dialect_frame

CORPUS = yaml.safe_load((Path(__file__).parent / 'data' / 'parser_corpus.yaml').read_text())


def test_corpus_is_large_enough():
    assert len(CORPUS) >= 40
    assert len({c['name'] for c in CORPUS}) == len(CORPUS)


@pytest.mark.parametrize('case', CORPUS, ids=[c['name'] for c in CORPUS])
def test_corpus_case(case):
    problem = load_scenario(case['problem']).problem() if case.get('problem') else None
    res = parse_response(case['text'], problem)
    exp = case['expect']
    if 'error' in exp:
        assert not res.ok, f'expected {exp["error"]}, parsed {res.waypoints}'
        assert res.error == ParseErrorKind(exp['error']), res.message
        assert res.message
        return
    assert res.ok, f'{res.error}: {res.message}'
    if 'waypoints' in exp:
        assert len(res.waypoints) == len(exp['waypoints'])
        for got, want in zip(res.waypoints, exp['waypoints']):
            assert all(math.isclose(g, w, abs_tol=1e-9) for g, w in zip(got, want)), (got, want)
    if 'vertex_ids' in exp:
        assert res.format == 'dialect'
        frame = dialect_frame(problem)
        p = frame.problem
        want = [tuple(problem.start)]
        for i, j in exp['vertex_ids']:
            x, y = inflated_vertices(p.obstacles[i], p.clearance + EPSILON, 1, p.mode)[j]
            want.append(frame.to_original((x, y, 0.0)))
        want.append(tuple(problem.goal))
        assert len(res.waypoints) == len(want)
        for got, w in zip(res.waypoints, want):
            assert math.isclose(got[0], w[0], abs_tol=1e-9)
            assert math.isclose(got[1], w[1], abs_tol=1e-9)
        assert res.waypoints[0] == tuple(problem.start)
        assert res.waypoints[-1] == tuple(problem.goal)


def test_flipped_dialect_label_is_collision_free():
    # T1's goal lies north of its start: the dialect frame mirrors y; this answer is
    # the visibility planner's label in that frame.
    problem = load_scenario('t1').problem()
    res = parse_dialect('W o0 v3 o0 v2 o3 v1 G', problem)
    assert res.ok
    assert problem.checker().path_free(res.waypoints)


@pytest.mark.parametrize('junk', [b'bytes', 12, 3.5, ['W', 'G'], {'waypoints': 1}, object()])
def test_non_text_never_raises(junk):
    res = parse_response(junk, load_scenario('s1').problem())
    assert not res.ok and res.error == ParseErrorKind.EMPTY


def test_random_garbage_never_raises():
    import random
    rng = random.Random(7)
    alphabet = '{}[]()",:.-+0123456789eE naNinfW o v G<think></think>`json'
    problem = load_scenario('s2').problem()
    for _ in range(500):
        text = ''.join(rng.choice(alphabet) for _ in range(rng.randint(0, 80)))
        res = parse_response(text, problem)
        assert res.ok or isinstance(res.error, ParseErrorKind)
        if res.ok:
            assert all(len(p) == 3 and all(math.isfinite(v) for v in p) for p in res.waypoints)
