"""LLM and VLM planners over any OpenAI-compatible chat-completions endpoint.

``llm_openai`` (:class:`OpenAIPlanner`) sends the paper's text prompt (or, for the
shipped small model, its compact dialect) to an endpoint from
``config/endpoints.yaml`` (NVIDIA NIM, Hugging Face, vLLM, llama.cpp, Ollama),
parses the answer with :mod:`fm_planner_llm.parser` and refines it with
:mod:`fm_planner_llm.refine`, like every other LLM backend.

``vlm_openai`` (:class:`VLMPlanner`) is the paper's VLM planner: the bird's-eye map
(:mod:`fm_planner_llm.map_render`) goes to a vision model as a base64 PNG content
part with the instruction and few-shot examples (map + solved waypoints); the
answer is parsed and refined the same way, interpolated at 0.1 m.

HTTP goes through :class:`EndpointClient` (httpx): retries with exponential backoff
on 429/5xx/connection errors honouring ``Retry-After``, a hard deadline over the
whole call including retries and backoff (the request is cancelled when it
passes), a per-endpoint concurrency limit, optional JSONL record/replay, and
latency and token usage in ``PlanResult.info``. Failures are typed:
``PlanningError(TIMEOUT | BACKEND_UNAVAILABLE | NO_VALID_PATH, message, raw_output)``.
"""

from __future__ import annotations

import asyncio
import email.utils
import json
import logging
import math
import random
import ssl
import threading
import time
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence
from urllib.parse import urlparse

import httpx

from fm_planner_core.planning import (Deadline, ErrorCode, PlanResult, Planner, PlanningError,
                                      PlanningProblem)

from .openai_params import OPENAI_SCHEMA, VLM_SCHEMA
from ..endpoints import EndpointConfig, EndpointConfigError, resolve_endpoint
from ..recorder_replay import Recorder, Replayer, ReplayMiss, request_key

log = logging.getLogger('fm_planner_llm.openai')

#: Status codes worth retrying (rate limits, overload, gateway trouble).
RETRYABLE_STATUS = frozenset({408, 409, 425, 429, 500, 502, 503, 504, 520, 522, 524, 529})
#: Body fields the server may not know; dropped (and remembered) on a 400/422.
_OPTIONAL_FIELDS = ('response_format', 'seed', 'grammar', 'repeat_penalty')
#: JSON schema of the answer, for servers with structured output.
WAYPOINT_SCHEMA = {
    'type': 'object',
    'properties': {'waypoints': {'type': 'array', 'minItems': 2, 'items': {
        'type': 'array', 'minItems': 3, 'maxItems': 3, 'items': {'type': 'number'}}}},
    'required': ['waypoints'],
    'additionalProperties': False,
}

_ssl_lock = threading.Lock()
_ssl_ctx: ssl.SSLContext | None = None
_sem_lock = threading.Lock()
_semaphores: dict[tuple[str, str], threading.BoundedSemaphore] = {}


def _ssl_context() -> ssl.SSLContext:
    """One verified TLS context per process (building one costs ~10 ms)."""
    global _ssl_ctx
    with _ssl_lock:
        if _ssl_ctx is None:
            _ssl_ctx = httpx.create_ssl_context()
        return _ssl_ctx


def _semaphore(cfg: EndpointConfig) -> threading.BoundedSemaphore:
    key = (cfg.base_url, cfg.model)
    with _sem_lock:
        sem = _semaphores.get(key)
        if sem is None:
            sem = _semaphores[key] = threading.BoundedSemaphore(cfg.max_concurrency)
        return sem


def _is_loopback(url: str) -> bool:
    host = (urlparse(url).hostname or '').lower()
    return host in ('localhost', '::1') or host.startswith('127.')


def parse_retry_after(value: str | None, now: float | None = None) -> float | None:
    """Seconds from a ``Retry-After`` header (delta-seconds or HTTP-date), else None."""
    if not value:
        return None
    value = value.strip()
    try:
        secs = float(value)
        return max(0.0, secs) if math.isfinite(secs) else None
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(value)
    except (TypeError, ValueError):
        return None
    if when is None:
        return None
    return max(0.0, when.timestamp() - (time.time() if now is None else now))


@dataclass
class CallResult:
    """One successful model call.

    Attributes:
        text: completion text (chat ``message.content`` or completions ``text``);
            a separate ``reasoning_content`` (DeepSeek-R1 on some servers) is prefixed
            in ``<think>`` tags so the parser sees what the model wrote.
        response: the server's JSON body.
        usage: token usage as reported (prompt/completion/total tokens).
        latency_s: wall time of the whole call including retries [s].
        attempts: per-attempt log (status or error, latency).
        finish_reason: as reported ("stop", "length", ...).
        replayed: answered from a replay file.
    """

    text: str
    response: dict
    usage: dict = field(default_factory=dict)
    latency_s: float = 0.0
    attempts: list = field(default_factory=list)
    finish_reason: str = ''
    replayed: bool = False


class _Retry(Exception):
    """An attempt failed in a way worth retrying."""

    def __init__(self, message: str, retry_after: float | None = None, raw: str = ''):
        super().__init__(message)
        self.retry_after = retry_after
        self.raw = raw


class EndpointClient:
    """Calls one endpoint with retries, a hard deadline, a concurrency limit and
    optional record/replay.

    Args:
        cfg: the endpoint.
        record_path: append every call (request, response or error) as JSONL.
        replay_path: answer from such a file instead of the network.
        deadline_reserve: time kept back from the deadline for parsing and
            refinement after the call [s].
    """

    def __init__(self, cfg: EndpointConfig, record_path: str | None = None,
                 replay_path: str | None = None, deadline_reserve: float = 0.05):
        self.cfg = cfg
        self.recorder = Recorder(record_path) if record_path else None
        self.replayer = Replayer(replay_path) if replay_path else None
        self.deadline_reserve = max(0.0, float(deadline_reserve))
        self._dropped_fields: set[str] = set()
        self._rng = random.Random()
        self.stats = {'calls': 0, 'attempts': 0, 'retries': 0, 'errors': 0,
                      'prompt_tokens': 0, 'completion_tokens': 0}

    # -- public -----------------------------------------------------------------------
    def url(self, api: str) -> str:
        return f'{self.cfg.base_url}/{"chat/completions" if api == "chat" else "completions"}'

    def call(self, api: str, body: dict, deadline: Deadline) -> CallResult:
        """POST ``body`` to the ``api`` route; a :class:`CallResult` or PlanningError."""
        url = self.url(api)
        # Keyed on the route and body, not the host: a replay matches a recording
        # made through another port or proxy.
        key = request_key(api, body)
        self.stats['calls'] += 1
        if self.replayer is not None:
            return self._replay(key, api)
        ok, why = self.cfg.availability()
        if not ok:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'endpoint {self.cfg.name!r} is unavailable: {why}')
        t0 = time.monotonic()
        attempts: list[dict] = []
        sem = _semaphore(self.cfg)
        wait = deadline.remaining() - self.deadline_reserve
        if wait <= 0 or not sem.acquire(timeout=wait):
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'endpoint {self.cfg.name!r}: no free request slot '
                                f'(max_concurrency {self.cfg.max_concurrency}) before the '
                                f'deadline')
        try:
            budget = deadline.remaining() - self.deadline_reserve
            if budget <= 0:
                raise PlanningError(ErrorCode.TIMEOUT, f'endpoint {self.cfg.name!r}: '
                                    f'deadline passed before the request was sent')
            try:
                result = _run_coroutine(self._call_with_deadline(api, url, body, budget,
                                                                 attempts, t0))
            except PlanningError as exc:
                self.stats['errors'] += 1
                self._record(key, url, body, None, exc, time.monotonic() - t0, attempts)
                raise
        finally:
            sem.release()
        self._record(key, url, body, result.response, None, result.latency_s, attempts)
        usage = result.usage
        self.stats['prompt_tokens'] += int(usage.get('prompt_tokens') or 0)
        self.stats['completion_tokens'] += int(usage.get('completion_tokens') or 0)
        log.info('%s %s: %.3f s, %d attempt(s), tokens %s/%s, finish %s', self.cfg.name,
                 self.cfg.model, result.latency_s, len(attempts),
                 usage.get('prompt_tokens'), usage.get('completion_tokens'),
                 result.finish_reason)
        return result

    def close(self) -> None:
        if self.recorder is not None:
            self.recorder.close()

    # -- internals ----------------------------------------------------------------------
    def _replay(self, key: str, api: str) -> CallResult:
        try:
            entry = self.replayer.lookup(key)
        except ReplayMiss as exc:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE, str(exc)) from exc
        if entry.outcome != 'ok':
            err = entry.error or {}
            code = ErrorCode.__members__.get(str(err.get('code')), ErrorCode.BACKEND_UNAVAILABLE)
            raise PlanningError(code, f'(replayed) {err.get("message", "recorded failure")}',
                                str(err.get('raw_output', '')))
        try:
            text, usage, finish = _extract(entry.response, api)
        except (KeyError, TypeError, IndexError) as exc:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'replay file {self.replayer.path} line {entry.line}: '
                                f'recorded response is malformed ({exc!r})') from exc
        return CallResult(text=text, response=entry.response, usage=usage,
                          latency_s=entry.latency_s, attempts=entry.attempts,
                          finish_reason=finish, replayed=True)

    def _record(self, key, url, body, response, exc, latency, attempts) -> None:
        if self.recorder is None:
            return
        error = None
        if exc is not None:
            error = {'code': exc.code.name, 'message': exc.message,
                     'raw_output': exc.raw_output[:2000]}
        try:
            self.recorder.record(key=key, endpoint=self.cfg.name, model=self.cfg.model,
                                 url=url, request=body, response=response, error=error,
                                 latency_s=latency, attempts=attempts)
        except (OSError, ValueError) as e:  # a full disk must not fail the plan
            log.warning('recording to %s failed: %s', self.recorder.path, e)

    def _headers(self) -> dict:
        headers = {'Content-Type': 'application/json', 'Accept': 'application/json',
                   **self.cfg.headers}
        key = self.cfg.api_key()
        # Local servers ignore the key; some (vLLM --api-key) need one if set.
        headers['Authorization'] = f'Bearer {key or "none"}'
        return headers

    async def _call_with_deadline(self, api, url, body, budget, attempts, t0) -> CallResult:
        try:
            return await asyncio.wait_for(self._attempts(api, url, body, attempts, t0,
                                                         time.monotonic() + budget),
                                          timeout=budget)
        except asyncio.TimeoutError:
            last = attempts[-1] if attempts else {}
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'endpoint {self.cfg.name!r}: no answer within the '
                                f'{budget:.2f} s deadline after {len(attempts)} attempt(s)'
                                + (f' (last: {last.get("error") or last.get("status")})'
                                   if last else ''),
                                str(last.get('raw', ''))) from None

    async def _attempts(self, api, url, body, attempts, t0, end) -> CallResult:
        cfg = self.cfg
        last_raw = ''
        async with httpx.AsyncClient(verify=_ssl_context(), trust_env=not _is_loopback(url),
                                     follow_redirects=False) as client:
            for attempt in range(cfg.max_retries + 1):
                send = {k: v for k, v in body.items() if k not in self._dropped_fields}
                left = end - time.monotonic()
                timeout = httpx.Timeout(min(cfg.timeout, left),
                                        connect=min(cfg.connect_timeout, left))
                ta = time.monotonic()
                rec: dict = {'attempt': attempt + 1}
                attempts.append(rec)
                self.stats['attempts'] += 1
                try:
                    resp = await client.post(url, json=send, headers=self._headers(),
                                             timeout=timeout)
                    rec['status'] = resp.status_code
                    rec['latency_s'] = round(time.monotonic() - ta, 4)
                    return self._handle(api, resp, send, attempts, t0)
                except _Retry as exc:
                    rec['error'] = str(exc)
                    rec['raw'] = exc.raw[:500]
                    last_raw = exc.raw
                    retry_after = exc.retry_after
                except httpx.HTTPError as exc:
                    rec['error'] = f'{type(exc).__name__}: {exc}'
                    rec['latency_s'] = round(time.monotonic() - ta, 4)
                    retry_after = None
                if attempt == cfg.max_retries:
                    break
                delay = min(cfg.backoff_max, cfg.backoff_initial * 2 ** attempt)
                delay *= 0.5 + 0.5 * self._rng.random()
                left = end - time.monotonic()
                if retry_after is not None:
                    if retry_after > left:
                        raise PlanningError(
                            ErrorCode.BACKEND_UNAVAILABLE,
                            f'endpoint {cfg.name!r}: rate limited, server asks to retry '
                            f'after {retry_after:.1f} s but only {max(left, 0):.1f} s of the '
                            f'deadline are left', last_raw)
                    delay = max(delay, retry_after)
                if delay >= left:
                    break
                self.stats['retries'] += 1
                log.warning('%s: attempt %d failed (%s); retrying in %.2f s', cfg.name,
                            attempt + 1, rec.get('error'), delay)
                await asyncio.sleep(delay)
        if end - time.monotonic() <= 0.0:
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'endpoint {cfg.name!r}: deadline passed after '
                                f'{len(attempts)} attempt(s) (last: {attempts[-1].get("error")})',
                                last_raw)
        raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                            f'endpoint {cfg.name!r} failed after {len(attempts)} attempt(s): '
                            f'{attempts[-1].get("error")}', last_raw)

    def _handle(self, api, resp: httpx.Response, sent: dict, attempts, t0) -> CallResult:
        status = resp.status_code
        raw = resp.text[:4000] if resp.content else ''
        if status in RETRYABLE_STATUS:
            raise _Retry(f'HTTP {status}', parse_retry_after(resp.headers.get('retry-after')),
                         raw)
        if status in (400, 422):
            optional = [f for f in _OPTIONAL_FIELDS if f in sent]
            if optional:
                # Servers differ in what they accept (json_schema, seed): drop the
                # optional fields once and remember, rather than fail every call.
                self._dropped_fields.update(optional)
                log.warning('%s rejected the request (HTTP %d: %s); retrying without %s',
                            self.cfg.name, status, raw[:200], optional)
                raise _Retry(f'HTTP {status}, retrying without {optional}', 0.0, raw)
        if status in (401, 403):
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'endpoint {self.cfg.name!r}: HTTP {status}, authentication '
                                f'failed (check ${self.cfg.api_key_env or "API key"})', raw)
        if status != 200:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'endpoint {self.cfg.name!r}: HTTP {status}: {raw[:300]}', raw)
        try:
            data = resp.json()
            text, usage, finish = _extract(data, api)
        except (ValueError, KeyError, TypeError, IndexError) as exc:
            # Garbage from a proxy or a crashing server: transient more often than not.
            raise _Retry(f'malformed response body ({type(exc).__name__}: {exc})', None,
                         raw) from None
        return CallResult(text=text, response=data, usage=usage,
                          latency_s=round(time.monotonic() - t0, 4), attempts=attempts,
                          finish_reason=finish)


def _run_coroutine(coro):
    """``asyncio.run`` that also works when the caller already runs an event loop
    (a notebook, an async node): then the coroutine runs on a private thread."""
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        return asyncio.run(coro)
    out: dict = {}

    def target():
        try:
            out['value'] = asyncio.run(coro)
        except BaseException as exc:  # re-raised in the caller's thread
            out['error'] = exc
    t = threading.Thread(target=target, name='fmp-http', daemon=True)
    t.start()
    t.join()
    if 'error' in out:
        raise out['error']
    return out['value']


def _extract(data: Any, api: str) -> tuple[str, dict, str]:
    """(text, usage, finish_reason) of a completion body; raises on a wrong shape."""
    if not isinstance(data, dict):
        raise TypeError(f'expected a JSON object, got {type(data).__name__}')
    choice = data['choices'][0]
    if not isinstance(choice, dict):
        raise TypeError('choices[0] is not an object')
    if api == 'chat':
        msg = choice['message']
        if not isinstance(msg, dict):
            raise TypeError('choices[0].message is not an object')
        content = msg.get('content') or ''
        reasoning = msg.get('reasoning_content') or msg.get('reasoning') or ''
        if not isinstance(content, str) or not isinstance(reasoning, str):
            raise TypeError('message content is not text')
        text = f'<think>{reasoning}</think>{content}' if reasoning else content
    else:
        text = choice['text']
        if not isinstance(text, str):
            raise TypeError('choices[0].text is not text')
    usage = data.get('usage') or {}
    if not isinstance(usage, dict):
        usage = {}
    return text, usage, str(choice.get('finish_reason') or '')


# ---------------------------------------------------------------------------------------
# Planners
# ---------------------------------------------------------------------------------------

_ENDPOINT_OVERRIDES = ('base_url', 'model', 'api_key_env', 'api', 'prompt_format',
                       'response_format', 'timeout', 'max_tokens', 'temperature', 'top_p',
                       'seed', 'max_retries', 'max_concurrency', 'vision')


def dialect_grammar(n_obstacles: int) -> str:
    """GBNF grammar of a small-model answer for ``n_obstacles`` obstacles:
    ``W (o<i> v<j>)* G`` with only existing obstacle indices (llama.cpp ``grammar``)."""
    from ..tokenizer import MAX_OBSTACLES, MAX_VERTICES
    from .local import MAX_DIALECT_WAYPOINTS
    n = max(0, min(int(n_obstacles), MAX_OBSTACLES))
    lines = [f'root ::= " W" pair{{0,{MAX_DIALECT_WAYPOINTS}}} " G"' if n else 'root ::= " W G"']
    if n:
        lines.append('pair ::= " " obs " " vtx')
        lines.append('obs ::= ' + ' | '.join(f'"o{i}"' for i in range(n)))
        lines.append('vtx ::= ' + ' | '.join(f'"v{j}"' for j in range(MAX_VERTICES)))
    return '\n'.join(lines) + '\n'


def _clean_overrides(params: Mapping[str, Any]) -> dict:
    """Endpoint overrides from planner parameters; "unset" values are dropped.

    ROS parameters cannot be None, so the node passes '' for unset strings and 0
    (or -1 for temperature/seed/top_p) for unset numbers; those keep the preset's value.
    """
    out = {}
    for k in _ENDPOINT_OVERRIDES:
        v = params.get(k)
        if v is None or (isinstance(v, str) and v == ''):
            continue
        if k in ('timeout', 'max_tokens', 'max_concurrency') and v <= 0:
            continue
        if k in ('temperature', 'seed', 'top_p', 'max_retries') and v < 0:
            continue
        if k == 'top_p' and v == 0:
            continue
        out[k] = v
    return out


class OpenAIPlanner(Planner):
    """``llm_openai``: an LLM behind an OpenAI-compatible endpoint.

    Parameters (keyword arguments, e.g. from the planner node or YAML):
        endpoint: preset name in the endpoints file, or an inline mapping
            (default ``llamacpp-fmp-small``).
        endpoints_file: YAML file of presets (default: the package's
            config/endpoints.yaml, or ``$FMP_ENDPOINTS_FILE``).
        record_path / replay_path: JSONL record of every call / answer from one.
        samples: model calls per plan (self-consistency): the shortest valid
            refined path wins; stops early at the deadline (default 1).
        few_shot: number of solved examples in the paper prompt (default 0).
        grammar: send a GBNF grammar of the small-model dialect (llama.cpp; default
            True; dropped automatically by servers that reject it).
        decoding: with the grammar, 'visible' (default) also restricts the answer to
            corners reachable by free segments (:func:`~fm_planner_llm.constrained.
            visible_grammar`); 'grammar' = the dialect's syntax only.
        sample_temperature: temperature of samples 2..n (default -1: 0.7 when the
            endpoint is greedy, else the endpoint's temperature).
        plus any endpoint field as an override: base_url, model, temperature, ...
            ('' / 0 / -1 mean "keep the preset", see :func:`_clean_overrides`).
    """

    id = 'llm_openai'
    param_schema = OPENAI_SCHEMA
    default_endpoint = 'llamacpp-fmp-small'

    def __init__(self, **params):
        super().__init__(**params)
        spec = params.get('endpoint') or self.default_endpoint
        overrides = _clean_overrides(params)
        try:
            self.endpoint = resolve_endpoint(spec, params.get('endpoints_file') or None,
                                             **overrides)
        except EndpointConfigError as exc:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE, str(exc)) from exc
        self.samples = int(params.get('samples', 1))
        if not 1 <= self.samples <= 64:
            raise PlanningError(ErrorCode.INVALID_REQUEST,
                                f'samples must be in [1, 64], got {self.samples}')
        self.few_shot = int(params.get('few_shot', 0))
        # llama.cpp's GBNF grammar restricts the small model to its dialect, as
        # llm_local's decoding mask does; servers without grammar support drop it.
        self.grammar = bool(params.get('grammar', True))
        # 'visible': the grammar also encodes which corners are reachable by a free
        # segment (fm_planner_llm.constrained), as llm_local's decoding mask does.
        self.decoding = str(params.get('decoding', 'visible'))
        if self.decoding not in ('visible', 'grammar'):
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f"decoding must be 'visible' or 'grammar', got "
                                f'{self.decoding!r}')
        st = params.get('sample_temperature', -1.0)
        st = float(-1.0 if st is None else st)
        if st < 0:
            st = 0.7 if self.endpoint.temperature == 0.0 else None
        self.sample_temperature = st
        self.client = EndpointClient(self.endpoint, params.get('record_path') or None,
                                     params.get('replay_path') or None,
                                     float(params.get('deadline_reserve', 0.05)))
        self._examples_cache: dict = {}

    # -- request -----------------------------------------------------------------------
    def sampling_fields(self, sample_index: int) -> dict:
        cfg = self.endpoint
        body: dict = {'model': cfg.model, 'max_tokens': cfg.max_tokens,
                      'temperature': cfg.temperature}
        if cfg.top_p is not None:
            body['top_p'] = cfg.top_p
        if sample_index > 0 and self.sample_temperature is not None:
            # As llm_local: the first answer is the endpoint's (greedy for the small
            # model), the others are sampled.
            body['temperature'] = self.sample_temperature
        if cfg.seed is not None or sample_index > 0:
            # Distinct seeds per sample: identical bodies would be answered (and
            # replayed) identically.
            body['seed'] = int(cfg.seed or 0) + sample_index
        if cfg.stop:
            body['stop'] = list(cfg.stop)
        body.update(cfg.extra_body)
        return body

    def build_request(self, problem: PlanningProblem, sample_index: int = 0
                      ) -> tuple[str, dict, Any]:
        """(api, body, decode context) for one model call."""
        from .. import prompt
        cfg = self.endpoint
        body = self.sampling_fields(sample_index)
        if cfg.prompt_format == 'fmp':
            try:
                frame = prompt.dialect_frame(problem)
                text = prompt.dialect_prompt(frame)
            except ValueError as exc:
                raise PlanningError(ErrorCode.NO_VALID_PATH, str(exc)) from exc
            if cfg.api == 'chat':
                body['messages'] = [{'role': 'user', 'content': text}]
            else:
                body['prompt'] = text
            if self.grammar and self.decoding == 'visible':
                from ..constrained import CornerGraph, DialectConstraint, visible_grammar
                constraint = DialectConstraint(CornerGraph.build(frame.problem))
                if not constraint.solvable():
                    raise PlanningError(ErrorCode.NO_VALID_PATH,
                                        'no collision-free route through the corners of '
                                        'the clearance zones: the goal is walled off at '
                                        'this clearance')
                body['grammar'] = visible_grammar(constraint)
            elif self.grammar:
                body['grammar'] = dialect_grammar(len(frame.problem.obstacles))
            return cfg.api, body, frame
        messages = prompt.build_messages(problem, self._examples(problem))
        if cfg.api == 'chat':
            body['messages'] = messages
        else:
            body['prompt'] = '\n\n'.join(m['content'] for m in messages)
        self._add_response_format(body)
        return cfg.api, body, None

    def _add_response_format(self, body: dict) -> None:
        rf = self.endpoint.response_format
        if rf == 'json_object':
            body['response_format'] = {'type': 'json_object'}
        elif rf == 'json_schema':
            body['response_format'] = {'type': 'json_schema', 'json_schema': {
                'name': 'waypoints', 'schema': WAYPOINT_SCHEMA, 'strict': True}}

    def _examples(self, problem: PlanningProblem):
        if self.few_shot <= 0:
            return []
        key = (self.few_shot, problem.clearance, problem.mode)
        if key not in self._examples_cache:
            from .. import prompt
            self._examples_cache[key] = prompt.few_shot_examples(
                self.few_shot, problem.clearance, mode=problem.mode)
        return self._examples_cache[key]

    # -- answer ------------------------------------------------------------------------
    def refine_problem(self, problem: PlanningProblem) -> PlanningProblem:
        """The problem the answers are refined against (the VLM's is finer-stepped)."""
        return problem

    # -- plan --------------------------------------------------------------------------
    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        """Draw up to ``samples`` answers within the deadline, then parse, check and
        refine them with :func:`fm_planner_llm.sampling.select` (shortest raw-valid
        answer wins, else the shortest repaired one)."""
        from .. import parser, sampling
        texts: list[str] = []
        errors: list[str] = []
        info: dict = {'endpoint': self.endpoint.name, 'model': self.endpoint.model,
                      'base_url': self.endpoint.base_url, 'latency_s': [], 'attempts': 0,
                      'usage': {'prompt_tokens': 0, 'completion_tokens': 0},
                      'samples': 0, 'raw_valid': [], 'replayed': False,
                      'finish_reason': []}
        last_exc: PlanningError | None = None
        dialect = False
        for i in range(self.samples):
            if i > 0 and deadline.remaining() <= self.client.deadline_reserve:
                break
            api, body, ctx = self.build_request(problem, i)
            dialect = ctx is not None
            try:
                call = self.client.call(api, body, deadline)
            except PlanningError as exc:
                last_exc = exc
                errors.append(exc.message)
                if texts or exc.code == ErrorCode.TIMEOUT:
                    break
                continue
            texts.append(call.text)
            info['samples'] += 1
            info['latency_s'].append(call.latency_s)
            info['attempts'] += len(call.attempts)
            info['replayed'] = info['replayed'] or call.replayed
            info['finish_reason'].append(call.finish_reason)
            for k in ('prompt_tokens', 'completion_tokens'):
                info['usage'][k] += int(call.usage.get(k) or 0)
        if not texts:
            assert last_exc is not None
            raise PlanningError(last_exc.code, last_exc.message, last_exc.raw_output)
        info['latency_total_s'] = round(sum(info['latency_s']), 4)
        parse = (lambda t: parser.parse_dialect(t, problem)) if dialect else None
        sel = sampling.select(self.refine_problem(problem), texts, parse=parse)
        info['raw_valid'] = [s.raw_valid for s in sel.samples]
        info['parse_format'] = [s.parsed.format for s in sel.samples]
        if errors:
            info['call_errors'] = errors
        if sel.best is None:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'{self.id} ({self.endpoint.name}): no valid path in '
                                f'{len(texts)} answer(s): {sel.failure()}', sel.raw_output())
        best = sel.best
        info['repaired'] = best.refined.repaired
        info['refine_actions'] = list(best.refined.actions)
        return PlanResult(path=list(best.refined.path),
                          waypoints=[tuple(map(float, p)) for p in best.parsed.waypoints],
                          planner_id=self.id, raw_output=best.text, info=info)

    def close(self) -> None:
        self.client.close()


class VLMPlanner(OpenAIPlanner):
    """``vlm_openai``: the paper's VLM planner (bird's-eye map image + instruction).

    Parameters as :class:`OpenAIPlanner`, plus:
        few_shot: solved example maps sent before the query (paper: 3, default 3).
        image_height: map height [px] (default 768).
        step: interpolation step of the refined path [m] (paper: 0.1).
        detail: OpenAI image detail hint, ``low`` | ``high`` | ``auto`` (default auto).
    """

    id = 'vlm_openai'
    param_schema = VLM_SCHEMA
    default_endpoint = 'openai-gpt-4o'

    def __init__(self, **params):
        params.setdefault('few_shot', 3)
        super().__init__(**params)
        self.image_height = int(params.get('image_height', 768))
        self.step = float(params.get('step', 0.1))
        self.detail = str(params.get('detail', 'auto'))
        if not (math.isfinite(self.step) and self.step > 0):
            raise PlanningError(ErrorCode.INVALID_REQUEST, f'step must be > 0, got {self.step}')
        if self.endpoint.prompt_format != 'paper':
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'{self.id} needs prompt_format "paper", endpoint '
                                f'{self.endpoint.name!r} has {self.endpoint.prompt_format!r}')

    def build_request(self, problem: PlanningProblem, sample_index: int = 0):
        body = self.sampling_fields(sample_index)
        body['messages'] = build_vlm_messages(problem, self._examples(problem),
                                              self.image_height, self.detail)
        self._add_response_format(body)
        return 'chat', body, None

    def refine_problem(self, problem: PlanningProblem) -> PlanningProblem:
        return problem.with_(step=min(self.step, problem.step))


def _image_part(problem: PlanningProblem, height: int, detail: str) -> dict:
    from ..map_render import render_map
    url = render_map(problem, height_px=height).data_url()
    part: dict = {'type': 'image_url', 'image_url': {'url': url}}
    if detail in ('low', 'high'):
        part['image_url']['detail'] = detail
    return part


def build_vlm_messages(problem: PlanningProblem,
                       examples: Sequence[tuple[PlanningProblem, Sequence]] = (),
                       height: int = 768, detail: str = 'auto') -> list[dict]:
    """Chat messages for the VLM: system role, few-shot (map, waypoints) pairs, query.

    Only the start and goal are given as text, as in the paper; obstacles are in the
    image. Content parts follow the OpenAI format that vLLM, llama.cpp, Ollama and
    NIM accept: ``{"type": "text", "text": ...}`` and ``{"type": "image_url",
    "image_url": {"url": "data:image/png;base64,..."}}``.
    """
    from .. import prompt
    system = prompt.load_template('vlm_system')
    user_tpl = prompt.load_template('vlm_user')
    msgs: list[dict] = [{'role': 'system', 'content': system}]

    def user(p: PlanningProblem) -> dict:
        text = user_tpl.format(start=prompt.format_point(p.start),
                               goal=prompt.format_point(p.goal),
                               clearance=prompt._num(p.clearance))
        return {'role': 'user', 'content': [{'type': 'text', 'text': text},
                                            _image_part(p, height, detail)]}

    for ex_problem, ex_waypoints in examples:
        msgs.append(user(ex_problem))
        msgs.append({'role': 'assistant', 'content': prompt.answer_json(ex_waypoints)})
    msgs.append(user(problem))
    return msgs
