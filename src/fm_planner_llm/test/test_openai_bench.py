"""The endpoint benchmark: skips what it cannot reach, and replays recorded runs offline."""

import json

from fm_planner_core.planning import create_planner
from fm_planner_core.scenarios import load_scenario
from fm_planner_llm import bench_endpoints
from fm_planner_llm.recorder_replay import Recorder, request_key

S1 = [[0.0, 6.0, 0.5], [1.25, -0.7, 0.5], [1.25, -6.3, 0.5], [0.8, -6.75, 0.5], [0.0, -7.0, 0.5]]


def test_replayed_hosted_endpoint_and_skips(tmp_path, monkeypatch):
    monkeypatch.delenv('NVIDIA_API_KEY', raising=False)
    replay = tmp_path / 'replay'
    replay.mkdir()
    planner = create_planner('llm_openai', endpoint='nim-llama-3.1-8b')
    api, body, _ = planner.build_request(load_scenario('s1').problem())
    rec = Recorder(replay / 'nim-llama-3.1-8b.jsonl')
    answer = {'choices': [{'message': {'role': 'assistant',
                                       'content': json.dumps({'waypoints': S1})},
                           'finish_reason': 'stop'}],
              'usage': {'prompt_tokens': 300, 'completion_tokens': 40}}
    rec.record(key=request_key(api, body), endpoint='nim-llama-3.1-8b', model='m', url='u',
               request=body, response=answer, latency_s=9.5)
    rec.close()
    out = tmp_path / 'bench.md'
    rc = bench_endpoints.main(['--only', 'hosted', '--endpoints', 'nim-llama-3.1-8b',
                               'nim-gemma-2-9b', '--scenarios', 's1', '--trials', '3',
                               '--replay-dir', str(replay), '--out', str(out),
                               '--no-progress'])
    assert rc == 0
    md = out.read_text()
    rows = {line.split('|')[1].strip(): line for line in md.splitlines()
            if line.startswith('| nim-')}
    llama = [c.strip() for c in rows['nim-llama-3.1-8b'].split('|')]
    assert llama[4] == '100 %' and llama[8] == '100 %' and llama[9] == '0 %'  # SR, raw, fb
    assert llama[10] == '100 %' and llama[11] == '14.3'                       # paper
    assert llama[6] == '9.500' and 'replayed 3/3' in llama[12]               # latency
    assert 'skipped: environment variable NVIDIA_API_KEY is not set' in rows['nim-gemma-2-9b']
