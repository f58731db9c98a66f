"""Parser corpus: realistic and hostile model answers, each with its expected result."""

import math
import time
from pathlib import Path

import pytest
import yaml

from fm_planner_core.planners.visibility import EPSILON, inflated_vertices
from fm_planner_core.scenarios import load_scenario
from fm_planner_llm.parser import MAX_ANSWER_BYTES, ParseErrorKind, parse_dialect, parse_response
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


# -- bounded input: size cap and linear time ---------------------------------------------

def _nested(n):
    return '[' * (n // 2) + ']' * (n - n // 2)


#: Answers that made the old parser quadratic (or worse), by length n [chars].
HOSTILE = {
    'nested': _nested,
    'unclosed': lambda n: '[' * n,
    'nested_numbers': lambda n: '[1,' * (n // 3),
    'curly': lambda n: '{' * n,
    'keys': lambda n: '{"a":' * (n // 5),
    'open_strings': lambda n: '["' * (n // 2),
    'unclosed_think': lambda n: 'x <think>' * (n // 9),
    'digit_run': lambda n: '(' + '1' * (n - 1),
    'fence_tag': lambda n: 'ok ```' + 'a' * (n - 6),
    'prose_brackets': lambda n: '[see note] ' * (n // 11),
}


def _cost(fn, reps=3):
    """Least wall time of ``reps`` calls [s] (the least is the least disturbed by load)."""
    best = math.inf
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


@pytest.mark.parametrize('text', [_nested(200_000), 'é' * (MAX_ANSWER_BYTES // 2 + 1),
                                  bytes(range(256)).decode('latin-1') * 300],
                         ids=['nested-200kB', 'utf8-past-cap', 'garbage-77kB'])
def test_answers_past_the_cap_are_rejected_unparsed(text):
    problem = load_scenario('s1').problem()
    for res in (parse_response(text, problem), parse_dialect(text, problem)):
        assert res.error == ParseErrorKind.TOO_LONG and str(MAX_ANSWER_BYTES) in res.message
    # rejected before any parsing: about as dear as parsing a small answer
    small = '{"waypoints": [[0.0, 6.0, 1.0], [0.0, -7.0, 1.0]]}'
    parse_response(small, problem)
    base = _cost(lambda: parse_response(small, problem), reps=20)
    assert _cost(lambda: parse_response(text, problem), reps=5) < 20 * base


@pytest.mark.parametrize('name', sorted(HOSTILE))
def test_parse_time_is_linear_in_the_answer_length(name):
    """8x the length may cost at most ~8x the time (x3 for noise); quadratic would be 64x.
    And a 60 kB hostile answer costs less than 20,000 small ones (quadratic: millions)."""
    problem = load_scenario('s1').problem()
    make = HOSTILE[name]
    small = '{"waypoints": [[0.0, 6.0, 1.0], [1.5, 0.0, 1.0], [0.0, -7.0, 1.0]]}'
    parse_response(small, problem)                              # imports, caches
    base = _cost(lambda: parse_response(small, problem), reps=20)
    short, long_ = make(7_500), make(60_000)
    assert len(long_.encode()) < MAX_ANSWER_BYTES
    t_short = _cost(lambda: parse_response(short, problem))
    t_long = _cost(lambda: parse_response(long_, problem))
    assert t_long < 3 * 8 * t_short + 50 * base, (name, t_short, t_long)
    assert t_long < 20_000 * base, (name, base, t_long)
    res = parse_response(long_, problem)
    assert not res.ok and isinstance(res.error, ParseErrorKind)


def test_a_valid_answer_after_many_brackets_is_still_found():
    problem = load_scenario('s1').problem()
    text = 'see [1] and [note], ' * 500 + '{"waypoints": [[0, 6, 1], [1, 2, 1], [0, -7, 1]]}'
    res = parse_response(text, problem)
    assert res.ok and res.format == 'json' and len(res.waypoints) == 3
