"""Fixtures shared by this package's tests: a private training cache for every test; the
llama.cpp server for test_openai_server and test_fault_server."""

import pytest


@pytest.fixture(autouse=True)
def _private_train_cache(tmp_path, monkeypatch):
    """Training tests keep their resumable state in their own directory: the default
    (``~/.cache/fm_planner/train/<out name>``) is the user's, where a test run called
    ``small`` would otherwise be resumed by a real ``train --out .../small``."""
    monkeypatch.setenv('FMP_TRAIN_CACHE', str(tmp_path / 'train-cache'))


@pytest.fixture(scope='module')
def shipped_server(tmp_path_factory):
    """The shipped small model, exported to GGUF, behind a llama.cpp server process."""
    from fm_planner_llm.gguf_export import export_gguf, shipped_model_dir
    from fm_planner_llm.llama_server import LlamaServer, llama_cpp_available
    if not llama_cpp_available():
        pytest.skip('llama-cpp-python[server] missing: run scripts/build_llama_cpp.sh')
    if not (shipped_model_dir() / 'config.json').is_file():
        pytest.skip('shipped model not trained yet')
    d = tmp_path_factory.mktemp('shipped')
    gguf = export_gguf(shipped_model_dir(), d / 'fmp-planner-small.gguf')
    with LlamaServer(gguf, alias='fmp-planner-small', log_path=d / 'server.log') as server:
        yield server
