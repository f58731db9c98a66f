"""JSONL record/replay files (pure Python; the live round trip is in test_openai_server)."""

import json

import pytest

from fm_planner_llm.recorder_replay import (Recorder, Replayer, ReplayMiss, redact_images,
                                            request_key)


def _body(content='hi', image=None):
    parts = [{'type': 'text', 'text': content}]
    if image:
        parts.append({'type': 'image_url', 'image_url': {'url': image}})
    return {'model': 'm', 'messages': [{'role': 'user', 'content': parts}]}


def test_key_is_canonical_and_route_specific():
    a = {'model': 'm', 'temperature': 0.1, 'messages': []}
    b = {'messages': [], 'temperature': 0.1, 'model': 'm'}
    assert request_key('chat', a) == request_key('chat', b)
    assert request_key('chat', a) != request_key('completions', a)
    assert request_key('chat', a) != request_key('chat', {**a, 'temperature': 0.2})


def test_record_then_replay_in_order_and_cycle(tmp_path):
    f = tmp_path / 'rec.jsonl'
    rec = Recorder(f)
    body = _body()
    key = request_key('chat', body)
    for i in range(3):
        rec.record(key=key, endpoint='e', model='m', url='http://x/v1/chat/completions',
                   request=body, response={'i': i}, latency_s=0.1 * (i + 1),
                   attempts=[{'attempt': 1, 'status': 200}])
    rec.record(key='other', endpoint='e', model='m', url='u', request={},
               error={'code': 'TIMEOUT', 'message': 'slow'}, latency_s=2.0)
    rec.close()
    lines = [json.loads(line) for line in f.read_text().splitlines()]
    assert len(lines) == 4 and lines[-1]['outcome'] == 'error'
    assert 'Authorization' not in f.read_text()
    rp = Replayer(f)
    assert len(rp) == 4
    got = [rp.lookup(key).response['i'] for _ in range(4)]
    assert got == [0, 1, 2, 0]                     # recorded order, then cycle
    assert rp.lookup('other').error['code'] == 'TIMEOUT'
    with pytest.raises(ReplayMiss, match='no recorded call'):
        rp.lookup('never-seen')
    strict = Replayer(f, on_exhausted='error')
    for _ in range(3):
        strict.lookup(key)
    with pytest.raises(ReplayMiss, match='are used'):
        strict.lookup(key)


def test_images_are_redacted_but_still_match(tmp_path):
    url = 'data:image/png;base64,' + 'A' * 1000
    body = _body(image=url)
    red = redact_images(body)
    assert red['messages'][0]['content'][1]['image_url']['url'].startswith('redacted:sha256:')
    assert body['messages'][0]['content'][1]['image_url']['url'] == url   # not mutated
    f = tmp_path / 'rec.jsonl'
    rec = Recorder(f)
    key = request_key('chat', body)
    rec.record(key=key, endpoint='e', model='m', url='u', request=body, response={'ok': 1})
    rec.close()
    assert 'AAAA' not in f.read_text()
    assert Replayer(f).lookup(key).response == {'ok': 1}


def test_torn_and_garbage_lines_are_skipped(tmp_path):
    f = tmp_path / 'rec.jsonl'
    rec = Recorder(f)
    rec.record(key='k', endpoint='e', model='m', url='u', request={}, response={'a': 1})
    rec.close()
    with open(f, 'a') as fh:
        fh.write('not json\n{"key": "k2", "outc')      # a recorder killed mid-line
    rp = Replayer(f)
    assert rp.skipped_lines == 2 and rp.lookup('k').response == {'a': 1}
    with pytest.raises(ReplayMiss):
        Replayer(tmp_path / 'missing.jsonl')
