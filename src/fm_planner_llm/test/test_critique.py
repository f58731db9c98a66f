"""Critique and revise: the checker's first violation as text, and the backends' loop."""

import math

import pytest

from fm_planner_core.geometry import Box
from fm_planner_core.planning import PlanningProblem, create_planner, run_planner
from fm_planner_llm.critique import (answer_pairs, critique, critique_message,
                                     dialect_critique, revision_prompt, revision_record)
from fm_planner_llm.parser import parse_dialect
from fm_planner_llm.prompt import dialect_frame, dialect_prompt

Z = 0.5
#: A collision-free answer in :func:`two_boxes` (down the east sides of both boxes).
FREE = 'W o0 v2 o0 v1 o1 v2 o1 v1 G'


def two_boxes() -> PlanningProblem:
    """Start north, goal south; box 'b' (listed second) is the northern one, so the
    dialect's canonical order (descending y) swaps the two."""
    return PlanningProblem(start=(0.0, 6.0, Z), goal=(0.0, -6.0, Z),
                           obstacles=(Box((0.3, -3.0, Z), (1.0, 1.0, 1.0), id='a'),
                                      Box((0.0, 2.0, Z), (1.0, 1.0, 1.0), id='b')),
                           clearance=0.7)


def test_the_straight_line_is_critiqued_at_its_first_collision():
    p = two_boxes()
    c = critique(p, [p.start, p.goal])
    # the shared checker's first violation: segment 0, the nearest box on it (b: the line
    # passes through it, distance 0), missed by the whole clearance
    v = p.checker().first_violation([p.start, p.goal])
    assert (c.kind, c.segment, c.obstacle_id) == ('collision', 0, v.obstacle_id)
    assert p.obstacles[c.obstacle].id == v.obstacle_id
    assert c.distance == pytest.approx(v.distance) and c.depth == pytest.approx(0.7 - v.distance)
    msg = critique_message(p, c)
    assert 'Segment 1, from [0.0, 6.0, 0.5] to [0.0, -6.0, 0.5]' in msg
    assert f"obstacle {v.obstacle_id}" in msg and f'by {0.7 - v.distance:.2f} m' in msg
    assert '"waypoints"' in msg


def test_a_free_path_has_no_critique():
    p = PlanningProblem(start=(0.0, 6.0, Z), goal=(0.0, -6.0, Z), clearance=0.7)
    assert critique(p, [p.start, p.goal]) is None


def test_dialect_critique_names_the_segment_ends_and_the_canonical_obstacle():
    p = two_boxes()
    frame = dialect_frame(p)
    assert [o.id for o in frame.problem.obstacles] == ['b', 'a']
    # Past b (canonical o0) at its north-east corner, then straight through a (o1).
    answer = 'W o0 v2 G'
    parsed = parse_dialect(answer, p)
    assert parsed.ok
    c = critique(p, parsed.waypoints)
    assert c.kind == 'collision' and c.segment == 1 and p.obstacles[c.obstacle].id == 'a'
    words = dialect_critique(frame, answer, c)
    depth = 0.7 - c.distance
    assert words.split()[:4] == ['o0', 'v2', 'G', 'o1']
    assert math.isclose(float(words.split()[4]), round(depth, 1), abs_tol=1e-9)
    assert answer_pairs(answer) == [(0, 2)]
    prompt = dialect_prompt(frame)
    rec = revision_record(frame, p, prompt, answer, FREE)
    assert rec == {'prompt': revision_prompt(prompt, answer, words), 'completion': FREE}
    assert rec['prompt'] == f'{prompt} W o0 v2 G {words} >'
    # the straight line: segment S-G, through a (index 0, nearest of the two at distance 0)
    c = critique(p, [p.start, p.goal])
    assert dialect_critique(frame, 'W G', c) == 'S G o1 0.7'
    # no critique, so no revision record, for an answer that does not collide
    assert critique(p, parse_dialect(FREE, p).waypoints) is None
    assert revision_record(frame, p, prompt, FREE, 'W G') is None


class ScriptedLocal:
    """llm_local with its generator replaced by a script (prompt -> answers): the loop,
    checker, parser and selection are the real ones; what the model would say is not
    what is under test here."""

    def __init__(self, script, rounds=2):
        pytest.importorskip('torch')
        self.planner = create_planner('llm_local', samples=2, decoding='syntax',
                                      critique_rounds=rounds)
        self.planner.revises = True  # as a model trained on revision prompts
        self.prompts = []

        def generate(problem, deadline, prompt):
            self.prompts.append(prompt)
            return list(script[len(self.prompts) - 1])
        self.planner._generate_dialect = generate


def test_local_loop_revises_until_an_answer_is_free():
    p = two_boxes()
    s = ScriptedLocal([['W G', 'W G'], ['W o0 v2 G', 'W o0 v2 G'], [FREE, 'W G']])
    res = run_planner(s.planner, p, 30.0)
    assert res.ok
    rounds = res.info['rounds']
    assert [r['greedy_raw_valid'] for r in rounds] == [False, False, True]
    assert res.info['critique_rounds'] == 2 and res.info['greedy_raw_valid'] is False
    frame = dialect_frame(p)
    base = dialect_prompt(frame)
    assert s.prompts[0] == base
    # each revision prompt carries the previous greedy answer and its critique
    for k, prev in ((1, 'W G'), (2, 'W o0 v2 G')):
        c = critique(p, parse_dialect(prev, p).waypoints)
        assert s.prompts[k] == revision_prompt(base, prev, dialect_critique(frame, prev, c))
        assert rounds[k - 1]['critique'] == dialect_critique(frame, prev, c)
    assert res.raw_output == FREE
    assert p.checker().path_free(res.path)


def test_local_loop_stops_at_critique_rounds_and_without_a_revising_model():
    p = two_boxes()
    s = ScriptedLocal([['W G', 'W G']] * 5, rounds=1)
    res = run_planner(s.planner, p, 30.0)
    assert len(s.prompts) == 2 and res.info['critique_rounds'] == 1
    s = ScriptedLocal([['W G', 'W G']] * 5, rounds=2)
    s.planner.revises = False  # e.g. a model without revision training: no rounds
    run_planner(s.planner, p, 30.0)
    assert len(s.prompts) == 1
    s = ScriptedLocal([[FREE, 'W G']] * 5)
    res = run_planner(s.planner, p, 30.0)
    assert len(s.prompts) == 1 and res.info['critique_rounds'] == 0
    assert res.info['greedy_raw_valid'] is True


def _chat(content):
    return {'id': 'x', 'object': 'chat.completion', 'model': 'm',
            'choices': [{'index': 0, 'message': {'role': 'assistant', 'content': content},
                         'finish_reason': 'stop'}],
            'usage': {'prompt_tokens': 10, 'completion_tokens': 5, 'total_tokens': 15}}


def test_openai_critique_is_a_follow_up_user_message(tmp_path):
    """llm_openai (paper prompt): a colliding answer gets the checker's critique as a
    user message after it, and the revised answer wins. The endpoint is a closed port
    answering from a replay file: a request the backend did not send would miss."""
    import json

    from fm_planner_llm.recorder_replay import Recorder, request_key
    p = two_boxes()
    ep = {'name': 'offline', 'base_url': 'http://127.0.0.1:9/v1', 'model': 'm',
          'prompt_format': 'paper'}
    probe = create_planner('llm_openai', endpoint=ep)
    straight = json.dumps({'waypoints': [list(p.start), list(p.goal)]})
    around = json.dumps({"waypoints": [list(p.start), [1.7, 4.0, Z], [1.7, -4.5, Z],
                                       list(p.goal)]})
    api, body, ctx = probe.build_request(p, 0)
    c = critique(p, [p.start, p.goal])
    follow = probe.revision_request(p, body, ctx, straight, c)
    assert [m['role'] for m in follow['messages'][-2:]] == ['assistant', 'user']
    assert follow['messages'][-2]['content'] == straight
    assert follow['messages'][-1]['content'] == critique_message(p, c)
    assert follow['messages'][:-2] == body['messages']
    f = tmp_path / 'replay.jsonl'
    rec = Recorder(f)
    for b, answer in ((body, straight), (follow, around)):
        rec.record(key=request_key(api, b), endpoint='offline', model='m', url='u',
                   request=b, response=_chat(answer), latency_s=0.1)
    rec.close()
    planner = create_planner('llm_openai', endpoint=ep, replay_path=str(f))
    res = run_planner(planner, p, 30.0)
    assert res.ok, res.message
    assert res.info['critique_rounds'] == 1
    assert [r['raw_valid'] for r in res.info['rounds']] == [False, True]
    assert res.raw_output == around and not res.info['repaired']
    # critique_rounds = 0: the first answer only (then refined, as before)
    planner = create_planner('llm_openai', endpoint=ep, replay_path=str(f), critique_rounds=0)
    res = run_planner(planner, p, 30.0)
    assert res.info['critique_rounds'] == 0 and res.info['samples'] == 1
