"""llm_openai / vlm_openai against a real llama.cpp server process on loopback.

The server runs llama-cpp-python's OpenAI-compatible server. With the tiny
random-weight model it answers garbage (the planner must end in a typed error or
the fallback, never an invalid path); with the shipped small model (when trained)
it must plan S1.
"""

import json

import httpx
import pytest

from fm_planner_ros.testing import assert_safe
from fm_planner_core.planning import (Deadline, ErrorCode, PlanningError, create_planner,
                                      run_planner)
from fm_planner_core.scenarios import load_scenario, random_scenario
from fm_planner_llm.gguf_export import shipped_model_dir
from fm_planner_llm.llama_server import (LlamaServer, free_tcp_port, llama_cpp_available,
                                         tiny_random_gguf)
from fm_planner_llm.parser import parse_dialect

pytestmark = [pytest.mark.node,
              pytest.mark.skipif(not llama_cpp_available(),
                                 reason='llama-cpp-python[server] missing: '
                                        'run scripts/build_llama_cpp.sh')]


@pytest.fixture(scope='module')
def tiny_server(tmp_path_factory):
    gguf = tiny_random_gguf()
    log = tmp_path_factory.mktemp('llama') / 'server.log'
    with LlamaServer(gguf, alias='tiny', log_path=log, n_ctx=8192) as server:
        yield server


# shipped_server (the shipped model behind llama.cpp): conftest.py


def paper_planner(server, **kw):
    kw.setdefault('critique_rounds', 0)  # calls are counted: one per query
    return create_planner('llm_openai', endpoint={
        'name': 'tiny', 'base_url': server.base_url, 'model': 'tiny', 'max_tokens': 48,
        'temperature': 0.0, 'timeout': 20.0, 'max_retries': 1, 'backoff_initial': 0.1}, **kw)


def test_models_route_lists_the_alias(tiny_server):
    r = httpx.get(tiny_server.base_url + '/models', trust_env=False)
    assert r.status_code == 200
    assert 'tiny' in [m['id'] for m in r.json()['data']]


@pytest.mark.parametrize('response_format', ['text', 'json_object'])
def test_garbage_model_gives_typed_error_then_fallback(tiny_server, response_format):
    problem = load_scenario('s1').problem()
    planner = create_planner('llm_openai', endpoint={
        'name': 'tiny', 'base_url': tiny_server.base_url, 'model': 'tiny', 'max_tokens': 48,
        'temperature': 0.0, 'response_format': response_format})
    res = run_planner(planner, problem, 30.0)
    assert res.error == ErrorCode.NO_VALID_PATH, res.message
    assert res.raw_output != ''                       # the model's text is kept
    assert_safe(problem, res)
    res = run_planner(planner, problem, 30.0, fallback=create_planner('astar'))
    assert res.ok and res.fallback_used and res.planner_id == 'astar'
    assert res.info['primary_error'] == 'NO_VALID_PATH'
    assert_safe(problem, res)


def test_small_model_dialect_over_completions(tiny_server):
    """The dialect goes to /completions; llama.cpp's grammar keeps even a random model
    inside it (``W (o<i> v<j>)* G``); without the grammar the answer is garbage."""
    import re
    problem = load_scenario('s2').problem()
    for decoding in ('syntax', 'collision', 'guided'):
        planner = create_planner('llm_openai', endpoint='llamacpp-fmp-small',
                                 base_url=tiny_server.base_url, model='tiny', samples=2,
                                 decoding=decoding)
        api, body, _ = planner.build_request(problem)
        assert api == 'completions' and body['prompt'].startswith('S 0.0 6.0 G -2.5 -7.0')
        if decoding == 'syntax':
            assert 'obs ::= "o0" | "o1" | "o2"' in body['grammar']
        else:
            assert body['grammar'].startswith('root ::= " W" n0\n')
        res = run_planner(planner, problem, 30.0)
        answers = res.raw_output.split('\n---\n') if not res.ok else [res.raw_output]
        for text in answers:
            # collision: the grammar cannot remember visited corners, so a random model
            # may loop until max_tokens cuts it (no G)
            assert re.fullmatch(r' ?W( o[0-2] v[0-7])*( G)?' if decoding == 'collision'
                                else r' ?W( o[0-2] v[0-7])* G', text), text
            if decoding == 'collision' and text.endswith('G'):
                assert problem.checker().path_free(parse_dialect(text, problem).waypoints)
        assert_safe(problem, res)
        if decoding == 'guided':  # even a random model's own answer is collision-free
            assert res.ok and problem.checker().path_free(res.waypoints), res.raw_output
    free = create_planner('llm_openai', endpoint='llamacpp-fmp-small', grammar=False,
                          base_url=tiny_server.base_url, model='tiny', samples=2)
    with pytest.raises(PlanningError) as err:
        free.plan(problem, Deadline(30))
    assert err.value.code == ErrorCode.NO_VALID_PATH
    assert '---' in err.value.raw_output            # both samples' text kept


def test_usage_and_latency_are_reported(tiny_server):
    planner = paper_planner(tiny_server)
    api, body, ctx = planner.build_request(load_scenario('s1').problem())
    call = planner.client.call(api, body, Deadline(30))
    assert call.usage['prompt_tokens'] > 50 and call.usage['completion_tokens'] >= 1
    assert 0 < call.latency_s < 30 and call.attempts[0]['status'] == 200


def test_vlm_request_format_is_accepted_by_the_server(tiny_server):
    """Our image content parts validate against llama-cpp-python's OpenAI request schema
    (pydantic) and the live server answers them; a malformed part fails both."""
    from pydantic import ValidationError
    from llama_cpp.server.types import CreateChatCompletionRequest
    from fm_planner_llm.backends.vlm_planner import build_vlm_messages
    problem = load_scenario('s2').problem()
    msgs = build_vlm_messages(problem, [(load_scenario('s1').problem(),
                                         [(0, 6, 0.5), (1.5, 0, 0.5), (0, -7, 0.5)])],
                              height=300)
    parts = [p for m in msgs if isinstance(m['content'], list) for p in m['content']]
    assert [p['type'] for p in parts] == ['text', 'image_url'] * 2
    assert all(p['image_url']['url'].startswith('data:image/png;base64,')
               for p in parts if p['type'] == 'image_url')
    CreateChatCompletionRequest(model='tiny', messages=msgs, max_tokens=4)
    url = tiny_server.base_url + '/chat/completions'
    ok = httpx.post(url, json={'model': 'tiny', 'messages': msgs, 'max_tokens': 4},
                    timeout=60, trust_env=False)
    assert ok.status_code == 200, ok.text[:500]
    for broken in ({'type': 'image_url', 'image_url': 42}, {'type': 'image', 'url': 'x'}):
        bad = json.loads(json.dumps(msgs))
        bad[-1]['content'][1] = broken
        with pytest.raises(ValidationError):
            CreateChatCompletionRequest(model='tiny', messages=bad, max_tokens=4)
        rej = httpx.post(url, json={'model': 'tiny', 'messages': bad, 'max_tokens': 4},
                         timeout=60, trust_env=False)
        assert rej.status_code >= 400


def test_vlm_planner_end_to_end_never_returns_an_invalid_path(tiny_server):
    problem = load_scenario('s1').problem()
    planner = create_planner('vlm_openai', endpoint={
        'name': 'tiny-vlm', 'base_url': tiny_server.base_url, 'model': 'tiny',
        'vision': True, 'max_tokens': 32, 'temperature': 0.0}, few_shot=1, image_height=300)
    res = run_planner(planner, problem, 60.0, fallback=create_planner('astar'))
    assert_safe(problem, res)
    assert res.ok and res.fallback_used


def test_record_live_then_replay_without_the_server(tiny_server, tmp_path):
    rec = tmp_path / 'calls.jsonl'
    problems = [load_scenario('s1').problem(), random_scenario(5).problem()]
    live = paper_planner(tiny_server, record_path=str(rec))
    live_out = [run_planner(live, p, 30.0) for p in problems]
    live.close()
    lines = [json.loads(x) for x in rec.read_text().splitlines()]
    assert len(lines) == 2 and all(x['outcome'] == 'ok' for x in lines)
    # replay with the base_url pointing at a closed port: no network involved
    dead = f'http://127.0.0.1:{free_tcp_port()}/v1'
    replay = create_planner('llm_openai', endpoint={
        'name': 'tiny', 'base_url': dead, 'model': 'tiny', 'max_tokens': 48,
        'temperature': 0.0, 'timeout': 20.0, 'max_retries': 1, 'backoff_initial': 0.1},
        replay_path=str(rec))
    for p, ref in zip(problems, live_out):
        res = run_planner(replay, p, 30.0)
        assert res.raw_output == ref.raw_output and res.error == ref.error
    # a request that was never recorded fails loudly
    res = run_planner(replay, random_scenario(6).problem(), 5.0)
    assert res.error == ErrorCode.BACKEND_UNAVAILABLE and 're-record' in res.message


def test_shipped_model_plans_s1_through_the_server(shipped_server):
    """S1 through llama.cpp, no fallback. How good the model's own answer is (raw
    validity) is the model's business (its card); that the served model is the same
    model is checked below, answer by answer against transformers."""
    problem = load_scenario('s1').problem()
    planner = create_planner('llm_openai', endpoint='llamacpp-fmp-small',
                             base_url=shipped_server.base_url, critique_rounds=0)
    res = run_planner(planner, problem, 30.0)
    assert res.ok, (res.error, res.message, res.raw_output)
    assert not res.fallback_used and res.planner_id == 'llm_openai'
    assert res.info['parse_format'] == ['dialect'] and res.info['samples'] == 1
    assert res.info['usage']['completion_tokens'] >= 2
    assert_safe(problem, res)


def _dialect_prompts(n=12):
    from fm_planner_llm import prompt
    out = [prompt.dialect_prompt(prompt.dialect_frame(load_scenario(s).problem()))
           for s in ('s1', 's2', 'obs5', 't3')]
    out += [prompt.dialect_prompt(prompt.dialect_frame(random_scenario(i).problem()))
            for i in range(n)]
    return out


def _assert_same_tokens(server, model_dir):
    from fm_planner_llm.tokenizer import load_tokenizer
    tok = load_tokenizer(model_dir)
    for text in _dialect_prompts():
        r = httpx.post(server.origin + '/extras/tokenize', json={'input': text},
                       trust_env=False, timeout=10)
        assert r.status_code == 200
        assert r.json()['tokens'] == tok.encode(text), text


def test_gguf_tokenizer_matches_hugging_face(tiny_server):
    """llama.cpp tokenizes the dialect exactly as the HF tokenizer the model was
    trained with (the conversion kept the vocabulary and merges)."""
    from fm_planner_llm.llama_server import tiny_random_hf_dir
    _assert_same_tokens(tiny_server, tiny_random_hf_dir())


def test_shipped_gguf_tokenizer_matches_hugging_face(shipped_server):
    _assert_same_tokens(shipped_server, shipped_model_dir())


def test_served_gguf_answers_exactly_as_transformers(shipped_server):
    """Greedy answers of the served GGUF (llm_openai) equal those of the same model
    run by transformers (llm_local), scenario by scenario (first answers: no critique)."""
    local = create_planner('llm_local', samples=1, decoding='syntax', critique_rounds=0)
    served = create_planner('llm_openai', endpoint='llamacpp-fmp-small',
                            base_url=shipped_server.base_url, decoding='syntax',
                            critique_rounds=0)
    problems = [load_scenario(s).problem() for s in ('s1', 's2', 'obs4', 'obs5')]
    problems += [random_scenario(i).problem() for i in range(8)]
    for p in problems:
        a, b = run_planner(local, p, 30.0), run_planner(served, p, 30.0)
        assert a.raw_output.strip() == b.raw_output.strip()
        assert_safe(p, b)


def test_served_guided_grammar_gives_raw_valid_answers(shipped_server):
    """The guided GBNF grammar (collision + shortest-path progress): the served model's
    own answers are collision-free (before any repair) on the paper scenarios and random
    ones."""
    served = create_planner('llm_openai', endpoint='llamacpp-fmp-small',
                            base_url=shipped_server.base_url, decoding='guided')
    problems = [load_scenario(s).problem() for s in ('s1', 's2', 'obs4', 'obs5')]
    problems += [random_scenario(i).problem() for i in range(8)]
    for p in problems:
        res = run_planner(served, p, 30.0)
        assert res.ok, (res.message, res.raw_output)
        assert p.checker().path_free(res.waypoints), res.raw_output  # the raw answer
        assert_safe(p, res)


def test_server_survives_text_outside_the_dialect(shipped_server):
    """Byte fallback: a newline or a non-ASCII character no longer aborts llama.cpp."""
    r = httpx.post(shipped_server.origin + '/extras/tokenize',
                   json={'input': 'S 0.0\nG é'}, trust_env=False, timeout=10)
    assert r.status_code == 200 and r.json()['tokens']
    r = httpx.get(shipped_server.origin + '/v1/models', trust_env=False, timeout=10)
    assert r.status_code == 200
