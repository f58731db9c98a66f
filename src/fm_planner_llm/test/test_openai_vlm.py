"""vlm_openai and llm_openai answer handling, offline: the request each backend sends,
and answers fed back through a replay file (the same path a recorded run takes)."""

import base64
import json
import math

import pytest

from fm_planner_core.planning import ErrorCode, create_planner, run_planner
from fm_planner_core.scenarios import load_scenario
from fm_planner_llm.map_render import GOAL_RGB, START_RGB, render_map
from fm_planner_llm.recorder_replay import Recorder, request_key

S1_PATH = [[0.0, 6.0, 0.5], [1.25, -0.7, 0.5], [1.25, -6.3, 0.5], [0.8, -6.75, 0.5],
           [0.0, -7.0, 0.5]]


def chat_response(content, reasoning=None):
    msg = {'role': 'assistant', 'content': content}
    if reasoning:
        msg['reasoning_content'] = reasoning
    return {'id': 'x', 'object': 'chat.completion', 'model': 'm',
            'choices': [{'index': 0, 'message': msg, 'finish_reason': 'stop'}],
            'usage': {'prompt_tokens': 100, 'completion_tokens': 20, 'total_tokens': 120}}


def replay_planner(tmp_path, planner_id, problem, answers, **kw):
    """A planner whose endpoint is a closed port, answering ``answers`` from replay."""
    ep = {'name': 'offline', 'base_url': 'http://127.0.0.1:9/v1', 'model': 'm',
          'vision': planner_id == 'vlm_openai'}
    probe = create_planner(planner_id, endpoint=ep, **kw)
    f = tmp_path / 'replay.jsonl'
    rec = Recorder(f)
    for i, answer in enumerate(answers):
        api, body, _ = probe.build_request(problem, i)
        rec.record(key=request_key(api, body), endpoint='offline', model='m', url='u',
                   request=body, response=answer, latency_s=1.5)
    rec.close()
    return create_planner(planner_id, endpoint=ep, replay_path=str(f), **kw)


def test_vlm_messages_follow_the_openai_image_format():
    problem = load_scenario('s2').problem()
    planner = create_planner('vlm_openai', endpoint={
        'name': 'v', 'base_url': 'http://127.0.0.1:9/v1', 'model': 'm', 'vision': True},
        image_height=400)
    api, body, _ = planner.build_request(problem)
    assert api == 'chat'
    msgs = body['messages']
    assert [m['role'] for m in msgs] == ['system'] + ['user', 'assistant'] * 3 + ['user']
    query = msgs[-1]['content']
    assert query[0]['type'] == 'text' and query[1]['type'] == 'image_url'
    assert '[0.0, 6.0, 0.5]' in query[0]['text'] and '[-2.5, -7.0, 0.5]' in query[0]['text']
    assert 'Analyze the visual map' in query[0]['text']
    assert 'o1' not in query[0]['text']                 # obstacles only in the image
    url = query[1]['image_url']['url']
    assert url.startswith('data:image/png;base64,')
    ref = render_map(problem, height_px=400)
    assert base64.b64decode(url.split(',', 1)[1]) == ref.png
    img = ref.rgb()
    for p, rgb in ((problem.start, START_RGB), (problem.goal, GOAL_RGB)):
        c, r = ref.world_to_pixel(p[0], p[1])
        assert tuple(img[round(r), round(c)]) == rgb
    for m in msgs[2:-1:2]:                            # few-shot answers are JSON waypoints
        assert len(json.loads(m['content'])['waypoints']) >= 2
    json.dumps(body)                                  # serializable as sent


def test_vlm_answer_is_refined_at_0_1_m(tmp_path):
    problem = load_scenario('s1').problem()
    planner = replay_planner(tmp_path, 'vlm_openai', problem,
                             [chat_response('```json\n' + json.dumps({'waypoints': S1_PATH})
                                            + '\n```')], few_shot=1, image_height=300)
    res = run_planner(planner, problem, 10.0)
    assert res.ok, res.message
    assert res.info['replayed'] and res.info['latency_s'] == [1.5]
    gaps = [math.dist(a, b) for a, b in zip(res.path, res.path[1:])]
    assert max(gaps) <= 0.1 + 1e-9
    assert problem.checker().first_violation(res.path) is None


@pytest.mark.parametrize('planner_id', ['llm_openai', 'vlm_openai'])
def test_colliding_answer_is_repaired_or_rejected_never_returned(tmp_path, planner_id):
    problem = load_scenario('s1').problem()
    straight = {'waypoints': [S1_PATH[0], S1_PATH[-1]]}       # through both obstacles
    planner = replay_planner(tmp_path, planner_id, problem,
                             [chat_response(json.dumps(straight))], few_shot=0)
    res = run_planner(planner, problem, 10.0)
    if res.ok:
        assert problem.checker().first_violation(res.path) is None
        assert res.info['raw_valid'] == [False] and res.info['repaired']
    else:
        assert res.error == ErrorCode.NO_VALID_PATH


def test_reasoning_models_and_samples(tmp_path):
    problem = load_scenario('s1').problem()
    long_path = [S1_PATH[0], [2.4, 0.0, 0.5], [2.4, -6.0, 0.5], S1_PATH[-1]]
    answers = [
        chat_response('I think the answer is ' + json.dumps({'waypoints': long_path}),
                      reasoning='Obstacles at y=-1.5 and -5.5, so go east.'),
        chat_response(json.dumps({'waypoints': S1_PATH})),
        chat_response('no idea, sorry'),
    ]
    planner = replay_planner(tmp_path, 'llm_openai', problem, answers, samples=3,
                             seed=7)
    res = run_planner(planner, problem, 10.0)
    assert res.ok and res.info['samples'] == 3
    assert res.info['raw_valid'] == [True, True, False]
    assert res.length < 14.8                                  # the shorter answer won
    assert res.info['usage'] == {'prompt_tokens': 300, 'completion_tokens': 60}


def test_unclosed_think_block_is_a_typed_error(tmp_path):
    problem = load_scenario('s2').problem()
    planner = replay_planner(tmp_path, 'llm_openai', problem,
                             [chat_response('<think>first I consider [[0, 6, 0.5], [3')])
    res = run_planner(planner, problem, 10.0, fallback=create_planner('astar'))
    assert res.ok and res.fallback_used and res.info['primary_error'] == 'NO_VALID_PATH'
    assert '<think>' in res.raw_output
