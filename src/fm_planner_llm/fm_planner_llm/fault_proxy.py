"""A small fault-injecting HTTP proxy for testing the OpenAI-compatible backends.

Runs as its own process between the planner and a real server (llama.cpp, vLLM)::

    fmp-fault-proxy --upstream http://127.0.0.1:8080 --port 0 --port-file /tmp/p

and forwards every request unchanged until told otherwise through its control
route (never forwarded)::

    POST /__fault__  {"mode": "status", "status": 429, "retry_after": 1, "count": 1}
    GET  /__fault__  -> current fault and per-mode request counters
    DELETE /__fault__ -> back to "pass"

Faults apply to POST requests (model calls); GETs such as ``/v1/models`` pass, so
readiness checks keep working. ``count`` is how many requests get the fault before
the proxy returns to ``pass`` (-1: until changed).

Modes:
    pass             forward unchanged
    status           answer ``status`` (default 500) with an OpenAI-style error body,
                     and ``Retry-After: <retry_after>`` when given
    reject_field     a server that does not know some body fields: answer ``status``
                     (default 400) to a request whose JSON body has any of ``fields``
                     (default ``["grammar"]``), forward the others unchanged
    drop             read the request, then close the connection without answering
                     (a server that died before it replied)
    drop_mid         forward, send the status line, headers and half the body, then
                     reset the connection (a server killed mid-response)
    slow             wait ``delay_s`` before forwarding (slower than the deadline)
    drip             forward, then send the body a few bytes at a time, one chunk
                     every ``delay_s`` (defeats per-read timeouts)
    truncate         forward, announce the full Content-Length, send half, close
    garbage          200 with a Content-Type of JSON and random bytes as the body
    garbage_json     200 with valid JSON that is not a completion ({"ok": true, ...})
    garbage_content  forward, then replace the completion text with ``content``
                     (default: hostile nonsense that no parser should turn into a path)
    huge             200 with a well-formed completion (no upstream) whose text is
                     ``bytes`` (default 200000) characters of nested brackets
                     ``[[[...]]]``; ``chunked: true`` sends it without a Content-Length
                     (the client must stop reading by itself)

The process also counts requests (``GET /__fault__``) so tests can assert that a
retry really happened. It binds to loopback only.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import socket
import struct
import sys
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import httpx

MODES = ('pass', 'status', 'reject_field', 'drop', 'drop_mid', 'slow', 'drip', 'truncate',
         'garbage', 'garbage_json', 'garbage_content', 'huge')
CONTROL_PATH = '/__fault__'
DEFAULT_GARBAGE_CONTENT = ('Sure! Here is a path: [[nan, 1e308, 0.5], [inf, "x"]] '
                           '<think>so the goal is')
_HOP_HEADERS = {'connection', 'keep-alive', 'transfer-encoding', 'content-length',
                'content-encoding', 'proxy-connection', 'te', 'trailer', 'upgrade', 'host'}


class FaultState:
    """The active fault and counters; shared by all handler threads."""

    def __init__(self):
        self.lock = threading.Lock()
        self.fault: dict = {'mode': 'pass'}
        self.remaining = -1
        self.counts: dict[str, int] = {}
        self.requests = 0

    def set(self, spec: dict) -> dict:
        mode = spec.get('mode', 'pass')
        if mode not in MODES:
            raise ValueError(f'unknown mode {mode!r}; known: {", ".join(MODES)}')
        count = int(spec.get('count', -1))
        with self.lock:
            self.fault = dict(spec, mode=mode)
            self.remaining = count
        return self.snapshot()

    def take(self) -> dict:
        """The fault for the next model request (consumes one of ``count``)."""
        with self.lock:
            self.requests += 1
            fault = dict(self.fault)
            if fault['mode'] != 'pass' and self.remaining > 0:
                self.remaining -= 1
                if self.remaining == 0:
                    self.fault, self.remaining = {'mode': 'pass'}, -1
            self.counts[fault['mode']] = self.counts.get(fault['mode'], 0) + 1
            return fault

    def snapshot(self) -> dict:
        with self.lock:
            return {'fault': dict(self.fault), 'remaining': self.remaining,
                    'requests': self.requests, 'counts': dict(self.counts)}


class ProxyHandler(BaseHTTPRequestHandler):
    server_version = 'fmp-fault-proxy/1'
    protocol_version = 'HTTP/1.1'

    # -- plumbing ---------------------------------------------------------------
    def log_message(self, fmt, *args):  # one line per request on stderr
        sys.stderr.write('%s %s\n' % (self.address_string(), fmt % args))

    def _read_body(self) -> bytes:
        n = int(self.headers.get('Content-Length') or 0)
        return self.rfile.read(n) if n > 0 else b''

    def _send(self, status: int, body: bytes, headers: dict | None = None,
              content_type: str = 'application/json') -> None:
        self.send_response(status)
        self.send_header('Content-Type', content_type)
        self.send_header('Content-Length', str(len(body)))
        self.send_header('Connection', 'close')
        for k, v in (headers or {}).items():
            self.send_header(k, str(v))
        self.end_headers()
        self.wfile.write(body)
        self.wfile.flush()
        self.close_connection = True

    def _json_head(self, status: int, length: int, close: bool) -> None:
        """Status line and headers of a JSON body of ``length`` bytes (sent or not)."""
        self.send_response(status)
        self.send_header('Content-Type', 'application/json')
        self.send_header('Content-Length', str(length))
        if close:
            self.send_header('Connection', 'close')
        self.end_headers()

    def _reset(self) -> None:
        """Abort the TCP connection (RST), as a crashed server's kernel does."""
        try:
            self.wfile.flush()
        except OSError:
            pass
        try:
            self.connection.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER,
                                       struct.pack('ii', 1, 0))
            self.connection.close()
        except OSError:
            pass
        self.close_connection = True

    def _forward(self, method: str, body: bytes) -> httpx.Response:
        headers = {k: v for k, v in self.headers.items() if k.lower() not in _HOP_HEADERS}
        return self.server.client.request(method, self.server.upstream + self.path,
                                          content=body, headers=headers)

    def _relay(self, resp: httpx.Response, content: bytes | None = None) -> None:
        body = resp.content if content is None else content
        headers = {k: v for k, v in resp.headers.items() if k.lower() not in _HOP_HEADERS
                   and k.lower() != 'content-type'}
        self._send(resp.status_code, body, headers,
                   resp.headers.get('content-type', 'application/json'))

    def _send_huge(self, n: int, chunked: bool) -> None:
        body = _huge_completion(self.path, n)
        if not chunked:
            self._send(200, body)
            return
        self.send_response(200)
        self.send_header('Content-Type', 'application/json')
        self.send_header('Transfer-Encoding', 'chunked')
        self.send_header('Connection', 'close')
        self.end_headers()
        for i in range(0, len(body), 16384):
            part = body[i:i + 16384]
            self.wfile.write(b'%x\r\n%s\r\n' % (len(part), part))
        self.wfile.write(b'0\r\n\r\n')
        self.wfile.flush()
        self.close_connection = True

    # -- control ----------------------------------------------------------------
    def _control(self, method: str) -> None:
        state: FaultState = self.server.state
        if method == 'GET':
            self._send(200, json.dumps(state.snapshot()).encode())
            return
        if method == 'DELETE':
            self._send(200, json.dumps(state.set({'mode': 'pass'})).encode())
            return
        try:
            spec = json.loads(self._read_body() or b'{}')
            if not isinstance(spec, dict):
                raise ValueError('expected a JSON object')
            snap = state.set(spec)
        except (ValueError, TypeError) as exc:
            self._send(400, json.dumps({'error': str(exc)}).encode())
            return
        self._send(200, json.dumps(snap).encode())

    # -- requests -----------------------------------------------------------------
    def do_GET(self):
        if self.path.startswith(CONTROL_PATH):
            return self._control('GET')
        self._passthrough('GET', b'')

    def do_DELETE(self):
        if self.path.startswith(CONTROL_PATH):
            return self._control('DELETE')
        self._passthrough('DELETE', b'')

    def do_POST(self):
        if self.path.startswith(CONTROL_PATH):
            return self._control('POST')
        body = self._read_body()
        fault = self.server.state.take()
        try:
            self._apply(fault, body)
        except (BrokenPipeError, ConnectionResetError):
            pass  # the client gave up (its deadline): nothing to answer

    def _passthrough(self, method: str, body: bytes) -> None:
        try:
            self._relay(self._forward(method, body))
        except httpx.HTTPError as exc:
            self._bad_gateway(exc)

    def _bad_gateway(self, exc: Exception) -> None:
        msg = {'error': {'message': f'upstream unreachable: {exc}', 'type': 'bad_gateway'}}
        try:
            self._send(502, json.dumps(msg).encode())
        except OSError:
            pass

    def _apply(self, fault: dict, body: bytes) -> None:
        mode = fault['mode']
        if mode == 'reject_field':
            try:
                sent = json.loads(body or b'{}')
            except ValueError:
                sent = {}
            bad = [f for f in fault.get('fields', ['grammar'])
                   if isinstance(sent, dict) and f in sent]
            if not bad:
                mode = 'pass'
            else:
                fault = {'status': 400, 'message': f'unrecognized request argument(s): '
                                                   f'{bad}', **fault}
                mode = 'status'
        if mode == 'status':
            status = int(fault.get('status', 500))
            headers = {}
            if 'retry_after' in fault:
                headers['Retry-After'] = fault['retry_after']
            msg = {'error': {'message': fault.get('message', f'injected HTTP {status}'),
                             'type': 'injected_fault', 'code': status}}
            self._send(status, json.dumps(msg).encode(), headers)
            return
        if mode == 'drop':
            self._reset()
            return
        if mode == 'garbage':
            rnd = random.Random(fault.get('seed', 0))
            junk = bytes(rnd.randrange(256) for _ in range(int(fault.get('bytes', 512))))
            self._send(200, junk)
            return
        if mode == 'garbage_json':
            self._send(200, json.dumps({'ok': True, 'choices': 'none', 'id': 7}).encode())
            return
        if mode == 'huge':
            self._send_huge(int(fault.get('bytes', 200_000)), bool(fault.get('chunked')))
            return
        if mode == 'slow':
            time.sleep(float(fault.get('delay_s', 5.0)))
        try:
            resp = self._forward('POST', body)
        except httpx.HTTPError as exc:
            self._bad_gateway(exc)
            return
        if mode in ('pass', 'slow'):
            self._relay(resp)
        elif mode == 'garbage_content':
            self._relay(resp, _replace_content(resp.content, fault.get(
                'content', DEFAULT_GARBAGE_CONTENT)))
        elif mode == 'truncate':
            data = resp.content
            self._json_head(resp.status_code, len(data), close=True)
            self.wfile.write(data[:len(data) // 2])
            self.wfile.flush()
            self.close_connection = True
        elif mode == 'drop_mid':
            data = resp.content
            self._json_head(resp.status_code, len(data), close=False)
            self.wfile.write(data[:len(data) // 2])
            self._reset()
        elif mode == 'drip':
            data = resp.content
            self._json_head(resp.status_code, len(data), close=True)
            step = max(1, int(fault.get('chunk', 8)))
            delay = float(fault.get('delay_s', 0.5))
            for i in range(0, len(data), step):
                self.wfile.write(data[i:i + step])
                self.wfile.flush()
                time.sleep(delay)
            self.close_connection = True


def _huge_completion(path: str, n: int) -> bytes:
    """A completion body (chat or completions, by ``path``) whose text is ``n`` characters
    of nested brackets, the answer that once held a planner for minutes."""
    text = '[' * (n // 2) + ']' * (n - n // 2)
    choice = ({'index': 0, 'message': {'role': 'assistant', 'content': text}}
              if 'chat/' in path else {'index': 0, 'text': text})
    choice['finish_reason'] = 'length'
    return json.dumps({'id': 'huge', 'object': 'chat.completion', 'choices': [choice],
                       'usage': {'prompt_tokens': 1, 'completion_tokens': n}}).encode()


def _replace_content(raw: bytes, content: str) -> bytes:
    """The upstream completion with its text replaced (shape kept)."""
    try:
        d = json.loads(raw)
        for choice in d.get('choices', []):
            if isinstance(choice.get('message'), dict):
                choice['message']['content'] = content
            if 'text' in choice:
                choice['text'] = content
        return json.dumps(d).encode()
    except (ValueError, AttributeError, TypeError):
        return raw


class FaultProxy(ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, port: int, upstream: str):
        super().__init__(('127.0.0.1', port), ProxyHandler)
        self.upstream = upstream.rstrip('/')
        self.state = FaultState()
        # A slow upstream (a long generation) must not be cut by the proxy itself.
        self.client = httpx.Client(timeout=httpx.Timeout(300.0, connect=5.0), trust_env=False)


class FaultProxyControl:
    """Client side of the control route (for tests and scripts)."""

    def __init__(self, url: str):
        self.url = url.rstrip('/') + CONTROL_PATH
        self._client = httpx.Client(timeout=5.0, trust_env=False)

    def set(self, mode: str, **kw) -> dict:
        r = self._client.post(self.url, json={'mode': mode, **kw})
        r.raise_for_status()
        return r.json()

    def clear(self) -> dict:
        r = self._client.delete(self.url)
        r.raise_for_status()
        return r.json()

    def stats(self) -> dict:
        r = self._client.get(self.url)
        r.raise_for_status()
        return r.json()

    def close(self) -> None:
        self._client.close()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--upstream', required=True, help='origin of the real server, '
                    'e.g. http://127.0.0.1:8080')
    ap.add_argument('--port', type=int, default=0, help='listen port on 127.0.0.1 (0: any)')
    ap.add_argument('--port-file', type=Path, help='write the bound port here once listening')
    ap.add_argument('--fault', default='pass', choices=MODES, help='initial fault mode')
    args = ap.parse_args(argv)
    server = FaultProxy(args.port, args.upstream)
    if args.fault != 'pass':
        server.state.set({'mode': args.fault})
    port = server.server_address[1]
    if args.port_file:
        tmp = args.port_file.with_suffix('.tmp')
        tmp.write_text(str(port))
        os.replace(tmp, args.port_file)
    print(f'fault proxy listening on http://127.0.0.1:{port} -> {server.upstream}', flush=True)
    try:
        server.serve_forever(poll_interval=0.2)
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
        server.client.close()
    return 0


if __name__ == '__main__':
    sys.exit(main())
