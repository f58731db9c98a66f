"""Endpoint presets and the YAML loader (pure Python)."""

import pytest

from fm_planner_llm.endpoints import (EndpointConfig, EndpointConfigError, load_endpoints,
                                      resolve_endpoint)

PAPER_MODELS = {
    'meta/llama-3.1-8b-instruct', 'qwen/qwen2.5-coder-7b-instruct',
    'qwen/qwen2.5-coder-32b-instruct', 'google/gemma-2-9b-it', 'google/gemma-2-27b-it',
    'nv-mistralai/mistral-nemo-12b-instruct', 'mistralai/mistral-small-24b-instruct',
    'deepseek-ai/deepseek-r1',
}


def test_shipped_presets_cover_the_papers_models_and_local_servers():
    eps = load_endpoints()
    nim = {e.model: e for e in eps.values() if 'integrate.api.nvidia.com' in e.base_url}
    assert set(nim) == PAPER_MODELS
    for e in nim.values():
        assert e.base_url == 'https://integrate.api.nvidia.com/v1'
        assert e.api_key_env == 'NVIDIA_API_KEY' and e.key_required
    urls = {e.base_url for e in eps.values()}
    assert 'http://localhost:11434/v1' in urls          # Ollama
    assert any(e.prompt_format == 'fmp' and e.api == 'completions' for e in eps.values())
    assert any(e.vision for e in eps.values())


def test_missing_key_makes_a_hosted_endpoint_unavailable(monkeypatch):
    cfg = load_endpoints()['nim-llama-3.1-8b']
    monkeypatch.delenv('NVIDIA_API_KEY', raising=False)
    ok, why = cfg.availability()
    assert not ok and 'NVIDIA_API_KEY' in why
    monkeypatch.setenv('NVIDIA_API_KEY', 'nvapi-test')
    assert cfg.availability() == (True, '') and cfg.api_key() == 'nvapi-test'


def test_defaults_apply_and_entries_override(tmp_path):
    f = tmp_path / 'e.yaml'
    f.write_text('defaults: {timeout: 7, max_retries: 1}\n'
                 'endpoints:\n'
                 '  a: {base_url: "http://127.0.0.1:1/v1/", model: m}\n'
                 '  b: {base_url: "http://127.0.0.1:1/v1", model: m, timeout: 3.5}\n')
    eps = load_endpoints(f)
    assert eps['a'].timeout == 7.0 and eps['a'].max_retries == 1
    assert eps['a'].base_url == 'http://127.0.0.1:1/v1'   # trailing slash dropped
    assert eps['b'].timeout == 3.5


@pytest.mark.parametrize('entry, field', [
    ('{base_url: "ftp://x/v1", model: m}', 'base_url'),
    ('{base_url: "http://x/v1", model: ""}', 'model'),
    ('{base_url: "http://x/v1", model: m, temprature: 0.1}', 'unknown field'),
    ('{base_url: "http://x/v1", model: m, timeout: -1}', 'timeout'),
    ('{base_url: "http://x/v1", model: m, timeout: .nan}', 'timeout'),
    ('{base_url: "http://x/v1", model: m, api: grpc}', 'api'),
    ('{base_url: "http://x/v1", model: m, response_format: xml}', 'response_format'),
    ('{base_url: "http://x/v1", model: m, max_concurrency: 0}', 'max_concurrency'),
    ('[1, 2]', 'mapping'),
])
def test_bad_entries_are_rejected_with_the_field_named(tmp_path, entry, field):
    f = tmp_path / 'e.yaml'
    f.write_text(f'endpoints:\n  bad: {entry}\n')
    with pytest.raises(EndpointConfigError, match=field):
        load_endpoints(f)


@pytest.mark.parametrize('text', ['', 'endpoints: 3', ': : :', 'defaults: 1\nendpoints: {}'])
def test_bad_files_are_rejected(tmp_path, text):
    f = tmp_path / 'e.yaml'
    f.write_text(text)
    with pytest.raises(EndpointConfigError):
        load_endpoints(f)
    with pytest.raises(EndpointConfigError):
        load_endpoints(tmp_path / 'missing.yaml')


def test_resolve_by_name_mapping_and_overrides():
    cfg = resolve_endpoint('ollama-llama3.1-8b', temperature=0.7, model=None)
    assert cfg.temperature == 0.7 and cfg.model == 'llama3.1:8b'
    inline = resolve_endpoint({'base_url': 'http://127.0.0.1:9/v1', 'model': 'x'})
    assert isinstance(inline, EndpointConfig) and inline.name == 'inline'
    with pytest.raises(EndpointConfigError, match='unknown endpoint'):
        resolve_endpoint('no-such-endpoint')
    with pytest.raises(EndpointConfigError, match='temperature'):
        resolve_endpoint('ollama-llama3.1-8b', temperature=5.0)


def test_planner_parameters_unset_values_keep_the_preset():
    """ROS parameters cannot be None: '' / 0 / -1 (what the node passes) keep the preset."""
    from fm_planner_core.planning import create_planner
    unset = dict(endpoint='nim-deepseek-r1', endpoints_file='', base_url='', model='',
                 temperature=-1.0, max_tokens=0, timeout=0.0, samples=1, few_shot=0,
                 record_path='', replay_path='')
    p = create_planner('llm_openai', **unset)
    assert p.endpoint == load_endpoints()['nim-deepseek-r1']
    p = create_planner('llm_openai', **{**unset, 'temperature': 0.3, 'max_tokens': 64,
                                        'model': 'x/y'})
    assert (p.endpoint.temperature, p.endpoint.max_tokens, p.endpoint.model) == (0.3, 64, 'x/y')
    v = create_planner('vlm_openai', **{**unset, 'endpoint': '', 'image_height': 768,
                                        'step': 0.1, 'few_shot': 3})
    assert v.endpoint.name == 'openai-gpt-4o' and v.step == 0.1


def test_bad_planner_parameters_are_typed_errors():
    import pytest as _pytest
    from fm_planner_core.planning import ErrorCode, PlanningError, create_planner
    with _pytest.raises(PlanningError) as err:
        create_planner('llm_openai', endpoint='no-such')
    assert err.value.code == ErrorCode.BACKEND_UNAVAILABLE
    with _pytest.raises(PlanningError):
        create_planner('llm_openai', samples=0)
    with _pytest.raises(PlanningError):
        create_planner('vlm_openai', step=float('nan'))
