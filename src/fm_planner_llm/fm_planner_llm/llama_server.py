"""Start and stop a local llama.cpp server (llama-cpp-python) for tests and benchmarks.

``python -m llama_cpp.server --model X.gguf --host 127.0.0.1 --port P`` serves the
OpenAI routes (/v1/models, /v1/completions, /v1/chat/completions). This module
runs it as a separate process on loopback, waits until ``/v1/models`` answers,
and stops it (its whole process group) afterwards.
"""

from __future__ import annotations

import importlib.util
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from fm_planner_core.processes import kill_group

import httpx


class ServerStartError(RuntimeError):
    """The server process exited or did not answer in time (message has its log tail)."""


def llama_cpp_available() -> bool:
    """Whether llama-cpp-python with its server extra is installed."""
    return all(importlib.util.find_spec(m) is not None
               for m in ('llama_cpp', 'uvicorn', 'fastapi', 'sse_starlette'))


def free_tcp_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def wait_http_ready(url: str, timeout: float, proc: subprocess.Popen | None = None) -> bool:
    """Poll ``url`` until it answers 200 (False on timeout or when ``proc`` exits)."""
    end = time.monotonic() + timeout
    with httpx.Client(timeout=1.0, trust_env=False) as client:
        while time.monotonic() < end:
            if proc is not None and proc.poll() is not None:
                return False
            try:
                if client.get(url).status_code == 200:
                    return True
            except httpx.HTTPError:
                pass
            time.sleep(0.1)
    return False


class LlamaServer:
    """A llama.cpp server process serving one GGUF model on 127.0.0.1.

    Args:
        model: GGUF file.
        alias: model name the server reports and accepts (``model`` field).
        port: TCP port (0: pick a free one).
        n_ctx: context length [tokens].
        n_threads: CPU threads (default 1: leave cores to the rest).
        log_path: server stdout/stderr (default: a file next to the model).
        extra_args: more ``llama_cpp.server`` options.
    """

    def __init__(self, model: str | os.PathLike, alias: str = 'fmp-planner-small',
                 port: int = 0, n_ctx: int = 2048, n_threads: int = 1,
                 log_path: str | os.PathLike | None = None, extra_args: tuple = ()):
        self.model = Path(model)
        self.alias = alias
        self.port = port or free_tcp_port()
        self.n_ctx = n_ctx
        self.n_threads = n_threads
        self.log_path = Path(log_path) if log_path else self.model.with_suffix(
            f'.server-{self.port}.log')
        self.extra_args = tuple(str(a) for a in extra_args)
        self.proc: subprocess.Popen | None = None
        self._log = None

    @property
    def origin(self) -> str:
        return f'http://127.0.0.1:{self.port}'

    @property
    def base_url(self) -> str:
        return f'{self.origin}/v1'

    def start(self, timeout: float = 60.0) -> 'LlamaServer':
        if not self.model.exists():
            raise ServerStartError(f'model file {self.model} does not exist')
        cmd = [sys.executable, '-m', 'llama_cpp.server', '--model', str(self.model),
               '--model_alias', self.alias, '--host', '127.0.0.1', '--port', str(self.port),
               '--n_ctx', str(self.n_ctx), '--n_threads', str(self.n_threads),
               '--n_threads_batch', str(self.n_threads), *self.extra_args]
        self._log = open(self.log_path, 'w')
        self.proc = subprocess.Popen(cmd, stdout=self._log, stderr=subprocess.STDOUT,
                                     start_new_session=True,
                                     env={**os.environ, 'PYTHONUNBUFFERED': '1'})
        if not wait_http_ready(f'{self.base_url}/models', timeout, self.proc):
            tail = self.log_tail()
            self.stop()
            raise ServerStartError(f'llama.cpp server did not come up on {self.origin} '
                                   f'within {timeout:.0f} s:\n{tail}')
        return self

    def log_tail(self, n: int = 3000) -> str:
        try:
            return self.log_path.read_text(errors='replace')[-n:]
        except OSError:
            return ''

    def kill(self) -> None:
        """SIGKILL the server (a crash, for fault tests)."""
        kill_group(self.proc, 10)

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGINT)
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()
            except ProcessLookupError:
                pass
        if self._log is not None:
            self._log.close()
            self._log = None

    def __enter__(self) -> 'LlamaServer':
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def tiny_random_gguf(cache_dir: str | os.PathLike | None = None, seed: int = 0) -> Path:
    """A tiny random-weight Llama (the small model's SentencePiece tokenizer) as GGUF.

    For tests and smoke checks of the serving path: the server loads it in well
    under a second and answers with garbage, which is what fault tests need. Built
    once per cache directory (default: the system temp dir) and reused; the file
    is written atomically, so concurrent test runs can share it. The Hugging Face
    directory it was converted from is kept beside it (:func:`tiny_random_hf_dir`).
    """
    import tempfile
    from .gguf_export import export_gguf
    cache = Path(cache_dir) if cache_dir else Path(tempfile.gettempdir()) / 'fm_planner_test_cache'
    cache.mkdir(parents=True, exist_ok=True)
    out = cache / f'tiny-llama-bytefb2-s{seed}.gguf'
    hf = cache / f'tiny-llama-bytefb2-s{seed}'
    if out.exists() and (hf / 'config.json').exists():
        return out
    with tempfile.TemporaryDirectory(dir=cache) as tmp:
        model_dir = Path(tmp) / 'hf'
        build_tiny_random_llama(model_dir, seed)
        export_gguf(model_dir, Path(tmp) / 'model.gguf')
        if not (hf / 'config.json').exists():
            try:
                os.replace(model_dir, hf)
            except OSError:  # a concurrent run got there first
                pass
        os.replace(Path(tmp) / 'model.gguf', out)
    return out


def tiny_random_hf_dir(seed: int = 0, cache_dir: str | os.PathLike | None = None) -> Path:
    """The Hugging Face directory the tiny GGUF of :func:`tiny_random_gguf` came from."""
    gguf = tiny_random_gguf(cache_dir, seed)
    return gguf.with_suffix('')


def build_tiny_random_llama(out_dir: str | os.PathLike, seed: int = 0) -> Path:
    """A Hugging Face Llama directory with random weights (1 layer, d=32).

    The tokenizer is SentencePiece BPE over the small model's task words (as in
    :mod:`fm_planner_llm.tokenizer`) but *with byte fallback*, so any text (the
    paper prompt's newlines, non-ASCII) tokenizes. Without byte fallback llama.cpp
    aborts the whole server process (``std::out_of_range`` in its SPM tokenizer) on
    a character outside the vocabulary.
    """
    import json

    import torch
    from transformers import LlamaConfig, LlamaForCausalLM

    from .tokenizer import SPECIAL, load_tokenizer, task_words, train_sentencepiece
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    train_sentencepiece(out / 'tokenizer.model', task_words(), repeats=20, vocab_size=1000,
                        byte_fallback=True, seed=seed)
    (out / 'tokenizer_config.json').write_text(json.dumps({
        'tokenizer_class': 'LlamaTokenizer', **SPECIAL, 'add_bos_token': True,
        'add_eos_token': False, 'legacy': False, 'model_max_length': 512}))
    (out / 'special_tokens_map.json').write_text(json.dumps(SPECIAL))
    tok = load_tokenizer(out)
    torch.manual_seed(seed)
    cfg = LlamaConfig(vocab_size=len(tok), hidden_size=32, intermediate_size=64,
                      num_hidden_layers=1, num_attention_heads=2, num_key_value_heads=2,
                      max_position_embeddings=512, bos_token_id=tok.bos_token_id,
                      eos_token_id=tok.eos_token_id, pad_token_id=tok.pad_token_id,
                      tie_word_embeddings=False)
    LlamaForCausalLM(cfg).save_pretrained(out, safe_serialization=True)
    return out
