"""HTTP transport of the OpenAI-compatible backends (``llm_openai``, ``vlm_openai``).

:class:`EndpointClient` POSTs one request body to a chat-completions or completions
route of an endpoint (:class:`~fm_planner_llm.endpoints.EndpointConfig`):

* one reused ``httpx.AsyncClient`` per endpoint URL (connection pool, TLS context),
  living on one process-wide event loop thread, so a call pays no client set-up and
  keep-alive connections are reused;
* retries with exponential backoff and jitter on 429/5xx/connection errors and
  malformed bodies, honouring ``Retry-After``;
* optional body fields a server rejects (HTTP 400/422) are dropped and remembered,
  the grammar last, unless the caller marks them as required (``call(keep=...)``);
  the answer says what was dropped (:attr:`CallResult.dropped`);
* a hard deadline over the whole call including retries and backoff: the request is
  cancelled when it passes, whatever the server does (slow, drip-feeding);
* a per-endpoint concurrency limit (``max_concurrency``);
* a size cap: a response body is read only up to :data:`~fm_planner_llm.parser.
  MAX_ANSWER_BYTES`; a longer successful answer fails with NO_VALID_PATH at once
  (a runaway generation or a hostile server must not hold the planner);
* optional JSONL record/replay (:mod:`fm_planner_llm.recorder_replay`);
* latency, attempts and token usage in the :class:`CallResult`.

Failures are typed: ``PlanningError(TIMEOUT | BACKEND_UNAVAILABLE | NO_VALID_PATH,
message, raw_output)``. Pure Python (no rclpy).
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import email.utils
import json
import logging
import math
import os
import random
import ssl
import threading
import time
from dataclasses import dataclass, field
from typing import Any
from urllib.parse import urlparse

import httpx

from fm_planner_core.planning import Deadline, ErrorCode, PlanningError

from ..endpoints import EndpointConfig
from ..parser import MAX_ANSWER_BYTES
from ..recorder_replay import Recorder, Replayer, ReplayMiss, request_key

log = logging.getLogger('fm_planner_llm.openai')

#: Status codes worth retrying (rate limits, overload, gateway trouble).
RETRYABLE_STATUS = frozenset({408, 409, 425, 429, 500, 502, 503, 504, 520, 522, 524, 529})
#: Body fields the server may not know, dropped (and remembered) on a 400/422: those the
#: error message names, else one tier per rejection, in this order. The grammar goes
#: last: without it a dialect answer is unconstrained, so it is not given up for a
#: server that only rejects a seed.
_OPTIONAL_TIERS = (('response_format', 'seed', 'repeat_penalty'), ('grammar',))
#: Extra wait for the loop thread beyond a call's budget before the caller gives up on
#: it [s]; the coroutine enforces the budget itself, this only guards a stuck loop.
_LOOP_GRACE_S = 0.25

_ssl_lock = threading.Lock()
_ssl_ctx: ssl.SSLContext | None = None
_sem_lock = threading.Lock()
_semaphores: dict[tuple[str, str], threading.BoundedSemaphore] = {}
_http_lock = threading.Lock()
_http_loop: asyncio.AbstractEventLoop | None = None
_http_clients: dict[str, httpx.AsyncClient] = {}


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


def _loop() -> asyncio.AbstractEventLoop:
    """The event loop all HTTP calls run on, on its own daemon thread (started once).

    An ``httpx.AsyncClient`` is bound to the loop it first ran on, so reusing one
    client per endpoint needs one long-lived loop rather than ``asyncio.run`` per call;
    it also makes calls from inside a caller's own running loop work.
    """
    global _http_loop
    with _http_lock:
        if _http_loop is None:
            loop = asyncio.new_event_loop()
            threading.Thread(target=loop.run_forever, name='fmp-http', daemon=True).start()
            _http_loop = loop
        return _http_loop


def _forget_http_state() -> None:
    """In a forked child: the loop thread was not copied, so start afresh."""
    global _http_loop, _http_lock
    _http_lock = threading.Lock()
    _http_loop = None
    _http_clients.clear()


os.register_at_fork(after_in_child=_forget_http_state)


def _http_client(base_url: str) -> httpx.AsyncClient:
    """The reused client of one endpoint (keyed by its base URL).

    Proxies from the environment are ignored for loopback servers (a corporate proxy
    must not see llama.cpp on 127.0.0.1); redirects are never followed (an API key
    must not travel to another host).
    """
    with _http_lock:
        client = _http_clients.get(base_url)
        if client is None:
            client = _http_clients[base_url] = httpx.AsyncClient(
                verify=_ssl_context(), trust_env=not _is_loopback(base_url),
                follow_redirects=False)
        return client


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
        dropped: fields of the request body the answering attempt did not send (the
            server rejected them; see ``_OPTIONAL_TIERS``).
    """

    text: str
    response: dict
    usage: dict = field(default_factory=dict)
    latency_s: float = 0.0
    attempts: list = field(default_factory=list)
    finish_reason: str = ''
    replayed: bool = False
    dropped: tuple[str, ...] = ()


@dataclass
class _Body:
    """A response as read within the size cap."""

    status: int
    headers: httpx.Headers
    content: bytes
    oversized: bool      # the body went on past MAX_ANSWER_BYTES (reading stopped there)

    @property
    def text(self) -> str:
        return self.content.decode('utf-8', 'replace')


class FieldRejected(PlanningError):
    """BACKEND_UNAVAILABLE: the server rejected a request whose ``fields`` the caller
    required (``EndpointClient.call(keep=...)``), and nothing else was left to drop."""

    def __init__(self, fields, message: str, raw_output: str = ''):
        super().__init__(ErrorCode.BACKEND_UNAVAILABLE, message, raw_output)
        self.fields = tuple(fields)


class _Retry(Exception):
    """An attempt failed in a way worth retrying.

    ``reshaped``: the request was changed (fields dropped), so the next attempt is a
    different request: sent at once and not counted against ``max_retries`` (at most
    one per tier of ``_OPTIONAL_TIERS``).
    """

    def __init__(self, message: str, retry_after: float | None = None, raw: str = '',
                 reshaped: bool = False):
        super().__init__(message)
        self.retry_after = retry_after
        self.raw = raw
        self.reshaped = reshaped


async def _read_capped(resp: httpx.Response, cap: int) -> tuple[bytes, bool]:
    """At most ``cap`` bytes of the (decoded) body; (content, whether more was sent).

    A declared Content-Length beyond the cap is refused before reading anything.
    """
    declared = resp.headers.get('content-length', '')
    if declared.isdigit() and int(declared) > cap:
        return b'', True
    parts: list[bytes] = []
    size = 0
    async for chunk in resp.aiter_bytes():
        if size + len(chunk) > cap:
            parts.append(chunk[:cap - size])
            return b''.join(parts), True
        parts.append(chunk)
        size += len(chunk)
    return b''.join(parts), False


class EndpointClient:
    """Calls one endpoint with retries, a hard deadline, a concurrency limit, a size cap
    and optional record/replay.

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

    def call(self, api: str, body: dict, deadline: Deadline,
             keep: tuple[str, ...] = ()) -> CallResult:
        """POST ``body`` to the ``api`` route; a :class:`CallResult` or PlanningError.

        ``keep``: optional fields that must not be dropped: a server that rejects a
        request carrying one (HTTP 400/422, nothing else left to drop) fails the call
        with BACKEND_UNAVAILABLE instead.
        """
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
                result = self._run(self._call_with_deadline(api, url, body, budget,
                                                            attempts, t0, keep), budget)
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
        """Close the record file (the endpoint's HTTP client is shared and stays)."""
        if self.recorder is not None:
            self.recorder.close()

    # -- internals ----------------------------------------------------------------------
    def _run(self, coro, budget: float) -> CallResult:
        """Run ``coro`` on the HTTP loop thread and wait for it (at most budget + grace)."""
        fut = asyncio.run_coroutine_threadsafe(coro, _loop())
        try:
            return fut.result(timeout=budget + _LOOP_GRACE_S)
        except concurrent.futures.TimeoutError:
            fut.cancel()
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'endpoint {self.cfg.name!r}: no answer within the '
                                f'{budget:.2f} s deadline (HTTP loop busy)') from None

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
                          finish_reason=finish, replayed=True,
                          dropped=_dropped(entry.attempts))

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

    async def _call_with_deadline(self, api, url, body, budget, attempts, t0,
                                  keep=()) -> CallResult:
        try:
            return await asyncio.wait_for(self._attempts(api, url, body, attempts, t0,
                                                         time.monotonic() + budget, keep),
                                          timeout=budget)
        except asyncio.TimeoutError:
            last = attempts[-1] if attempts else {}
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'endpoint {self.cfg.name!r}: no answer within the '
                                f'{budget:.2f} s deadline after {len(attempts)} attempt(s)'
                                + (f' (last: {last.get("error") or last.get("status")})'
                                   if last else ''),
                                str(last.get('raw', ''))) from None

    async def _post(self, client: httpx.AsyncClient, url: str, send: dict,
                    timeout: httpx.Timeout) -> _Body:
        """One POST whose body is read only up to the size cap."""
        req = client.build_request('POST', url, json=send, headers=self._headers(),
                                   timeout=timeout)
        resp = await client.send(req, stream=True)
        try:
            content, oversized = await _read_capped(resp, MAX_ANSWER_BYTES)
        finally:
            await resp.aclose()    # unread rest: the connection is dropped, not pooled
        return _Body(resp.status_code, resp.headers, content, oversized)

    async def _attempts(self, api, url, body, attempts, t0, end, keep=()) -> CallResult:
        cfg = self.cfg
        last_raw = ''
        client = _http_client(cfg.base_url)
        retry = 0        # retries of the same request so far (reshaped ones not counted)
        while True:
            dropped = self._dropped_fields.difference(keep)
            send = {k: v for k, v in body.items() if k not in dropped}
            left = end - time.monotonic()
            timeout = httpx.Timeout(min(cfg.timeout, left),
                                    connect=min(cfg.connect_timeout, left))
            ta = time.monotonic()
            rec: dict = {'attempt': len(attempts) + 1}
            if len(send) < len(body):
                # Recorded per attempt, so a replay knows what the answer was made without.
                rec['dropped'] = sorted(set(body) - set(send))
            attempts.append(rec)
            self.stats['attempts'] += 1
            try:
                resp = await self._post(client, url, send, timeout)
                rec['status'] = resp.status
                rec['latency_s'] = round(time.monotonic() - ta, 4)
                return self._handle(api, resp, send, attempts, t0, keep)
            except _Retry as exc:
                rec['error'] = str(exc)
                rec['raw'] = exc.raw[:500]
                last_raw = exc.raw
                retry_after = exc.retry_after
                if exc.reshaped:
                    continue
            except httpx.HTTPError as exc:
                rec['error'] = f'{type(exc).__name__}: {exc}'
                rec['latency_s'] = round(time.monotonic() - ta, 4)
                retry_after = None
            if retry == cfg.max_retries:
                break
            delay = min(cfg.backoff_max, cfg.backoff_initial * 2 ** retry)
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
            retry += 1
            self.stats['retries'] += 1
            log.warning('%s: attempt %d failed (%s); retrying in %.2f s', cfg.name,
                        len(attempts), rec.get('error'), delay)
            await asyncio.sleep(delay)
        if end - time.monotonic() <= 0.0:
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'endpoint {cfg.name!r}: deadline passed after '
                                f'{len(attempts)} attempt(s) (last: {attempts[-1].get("error")})',
                                last_raw)
        raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                            f'endpoint {cfg.name!r} failed after {len(attempts)} attempt(s): '
                            f'{attempts[-1].get("error")}', last_raw)

    def _handle(self, api, resp: _Body, sent: dict, attempts, t0, keep=()) -> CallResult:
        status = resp.status
        raw = resp.text[:4000]
        if status in RETRYABLE_STATUS:
            raise _Retry(f'HTTP {status}', parse_retry_after(resp.headers.get('retry-after')),
                         raw)
        if status in (400, 422):
            tiers = [[f for f in tier if f in sent and f not in keep]
                     for tier in _OPTIONAL_TIERS]
            required = [f for f in keep if f in sent]
            # The fields the error names (OpenAI: "Unrecognized request argument
            # supplied: grammar"), else the first tier still present; a required
            # field that is named fails the call at once.
            named = [f for t in tiers for f in t if f in raw]
            if not named and any(f in raw for f in required):
                tiers = []
            optional = named or next((t for t in tiers if t), [])
            if optional:
                # Servers differ in what they accept (json_schema, seed, grammar): drop
                # the optional fields once and remember, rather than fail every call.
                self._dropped_fields.update(optional)
                log.warning('%s rejected the request (HTTP %d: %s); retrying without %s',
                            self.cfg.name, status, raw[:200], optional)
                raise _Retry(f'HTTP {status}, retrying without {optional}', 0.0, raw,
                             reshaped=True)
            if required:
                raise FieldRejected(required, f'endpoint {self.cfg.name!r} rejected the '
                                    f'request (HTTP {status}: {raw[:200]}); it was not '
                                    f'sent again without {required} (required)', raw)
        if status in (401, 403):
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'endpoint {self.cfg.name!r}: HTTP {status}, authentication '
                                f'failed (check ${self.cfg.api_key_env or "API key"})', raw)
        if status != 200:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'endpoint {self.cfg.name!r}: HTTP {status}: {raw[:300]}', raw)
        if resp.oversized:
            # Not retried: a model that rambles past the cap would do it again and eat
            # the rest of the deadline; the caller's fallback answers instead.
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'endpoint {self.cfg.name!r}: the answer exceeds the '
                                f'{MAX_ANSWER_BYTES}-byte limit on model answers '
                                f'(MAX_ANSWER_BYTES); reading stopped there', raw)
        try:
            data = json.loads(resp.content)
            text, usage, finish = _extract(data, api)
        except (ValueError, KeyError, TypeError, IndexError, RecursionError) as exc:
            # Garbage from a proxy or a crashing server: transient more often than not.
            raise _Retry(f'malformed response body ({type(exc).__name__}: {exc})', None,
                         raw) from None
        return CallResult(text=text, response=data, usage=usage,
                          latency_s=round(time.monotonic() - t0, 4), attempts=attempts,
                          finish_reason=finish, dropped=_dropped(attempts))


def _dropped(attempts: list) -> tuple[str, ...]:
    """Fields the last (answering) attempt did not send."""
    last = attempts[-1] if attempts else {}
    return tuple(last.get('dropped') or ()) if isinstance(last, dict) else ()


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
