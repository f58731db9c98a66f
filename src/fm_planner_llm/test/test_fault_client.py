"""EndpointClient against the fault proxy process: retries, Retry-After, hard deadline.

The proxy's upstream here is a closed port, so anything it forwards fails like a
dead server (HTTP 502); faults that answer by themselves (status codes, drops,
garbage, slowness) need no upstream. The same faults in front of a real llama.cpp
server, through the planner and the planner node, are in test_fault_server.py.
"""

import sys
import time

import pytest

from fm_planner_core.planning import Deadline, ErrorCode, PlanningError
from fm_planner_llm.backends.openai_transport import EndpointClient, parse_retry_after
from fm_planner_llm.endpoints import EndpointConfig
from fm_planner_llm.fault_proxy import FaultProxyControl
from fm_planner_llm.llama_server import free_tcp_port
from fm_planner_llm.parser import MAX_ANSWER_BYTES
from fm_planner_ros.testing import wait_for

BODY = {'model': 'm', 'messages': [{'role': 'user', 'content': 'hi'}], 'max_tokens': 4}


def start_proxy(processes, tmp_path, upstream):
    port_file = tmp_path / f'proxy-{time.monotonic_ns()}.port'
    proc = processes.start([sys.executable, '-m', 'fm_planner_llm.fault_proxy',
                            '--upstream', upstream, '--port-file', port_file], 'proxy')
    assert wait_for(lambda: port_file.exists() or proc.poll() is not None, 20), 'no proxy'
    assert proc.poll() is None, processes.log(proc)
    url = f'http://127.0.0.1:{port_file.read_text()}'
    return url, FaultProxyControl(url)


@pytest.fixture
def proxy(processes, tmp_path):
    url, ctl = start_proxy(processes, tmp_path, f'http://127.0.0.1:{free_tcp_port()}')
    yield url, ctl
    ctl.close()


def client(url, **kw):
    cfg = EndpointConfig(name='proxy', base_url=url + '/v1', model='m',
                         **{'max_retries': 2, 'backoff_initial': 0.05, 'backoff_max': 0.2, **kw})
    return EndpointClient(cfg)


def test_retry_after_is_parsed():
    assert parse_retry_after('3') == 3.0
    assert parse_retry_after('  0.5 ') == 0.5
    assert parse_retry_after(None) is None and parse_retry_after('soon') is None
    assert parse_retry_after('Wed, 21 Oct 2015 07:28:00 GMT', now=1445412470.0) == 10.0
    assert parse_retry_after('-4') == 0.0


@pytest.mark.parametrize('spec, retried', [
    ({'mode': 'status', 'status': 500}, True),
    ({'mode': 'status', 'status': 503}, True),
    ({'mode': 'drop'}, True),
    ({'mode': 'garbage'}, True),
    ({'mode': 'garbage_json'}, True),
    ({'mode': 'status', 'status': 401}, False),
    ({'mode': 'status', 'status': 404}, False),
])
def test_faults_end_in_a_typed_error_after_the_right_retries(proxy, spec, retried):
    url, ctl = proxy
    ctl.set(**spec)
    c = client(url)
    t0 = time.monotonic()
    with pytest.raises(PlanningError) as err:
        c.call('chat', BODY, Deadline(10.0))
    assert err.value.code == ErrorCode.BACKEND_UNAVAILABLE
    assert time.monotonic() - t0 < 5.0
    posts = ctl.stats()['requests']
    assert posts == (3 if retried else 1), (spec, posts)


def test_429_retry_after_is_honoured_then_the_next_fault_shows(proxy):
    url, ctl = proxy
    ctl.set('status', status=429, retry_after=1, count=1)   # then upstream is dead: 502
    c = client(url, max_retries=1)
    t0 = time.monotonic()
    with pytest.raises(PlanningError) as err:
        c.call('chat', BODY, Deadline(10.0))
    waited = time.monotonic() - t0
    assert waited >= 1.0, 'Retry-After: 1 was not honoured'
    assert err.value.code == ErrorCode.BACKEND_UNAVAILABLE and '502' in err.value.message
    assert ctl.stats()['counts'] == {'status': 1, 'pass': 1}


def test_retry_after_longer_than_the_deadline_fails_fast(proxy):
    url, ctl = proxy
    ctl.set('status', status=429, retry_after=30)
    t0 = time.monotonic()
    with pytest.raises(PlanningError) as err:
        client(url).call('chat', BODY, Deadline(5.0))
    assert time.monotonic() - t0 < 2.0
    assert err.value.code == ErrorCode.BACKEND_UNAVAILABLE
    assert 'retry after 30' in err.value.message


@pytest.mark.parametrize('deadline', [0.5, 1.5])
def test_slow_server_hits_the_hard_deadline(proxy, deadline):
    url, ctl = proxy
    ctl.set('slow', delay_s=5.0)
    t0 = time.monotonic()
    with pytest.raises(PlanningError) as err:
        client(url, timeout=30.0).call('chat', BODY, Deadline(deadline))
    took = time.monotonic() - t0
    assert err.value.code == ErrorCode.TIMEOUT
    assert took <= deadline + 0.15, f'deadline {deadline} s overrun: {took:.3f} s'


def test_retries_and_backoff_never_outlast_the_deadline(proxy):
    url, ctl = proxy
    ctl.set('status', status=503)
    c = client(url, max_retries=20, backoff_initial=0.3, backoff_max=5.0)
    t0 = time.monotonic()
    with pytest.raises(PlanningError) as err:
        c.call('chat', BODY, Deadline(1.2))
    assert time.monotonic() - t0 <= 1.35
    assert err.value.code in (ErrorCode.TIMEOUT, ErrorCode.BACKEND_UNAVAILABLE)
    assert ctl.stats()['requests'] >= 2


@pytest.mark.parametrize('slots, expected', [
    (1, ['BACKEND_UNAVAILABLE', 'TIMEOUT']),           # the second waits for the slot
    (2, ['BACKEND_UNAVAILABLE', 'BACKEND_UNAVAILABLE']),
])
def test_concurrency_limit_queues_callers(proxy, slots, expected):
    import threading
    url, ctl = proxy
    ctl.set('slow', delay_s=0.6)       # then 502: the upstream is dead
    cfg = client(url, max_concurrency=slots, max_retries=0).cfg.with_(model=f'm{slots}')
    results = []

    def worker():
        try:
            EndpointClient(cfg).call('chat', BODY, Deadline(0.9))
        except PlanningError as exc:
            results.append(exc.code.name)

    threads = [threading.Thread(target=worker) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(results) == expected


def test_missing_key_never_sends(proxy, monkeypatch):
    url, ctl = proxy
    monkeypatch.delenv('FMP_TEST_KEY', raising=False)
    c = client(url, api_key_env='FMP_TEST_KEY', key_required=True)
    with pytest.raises(PlanningError, match='FMP_TEST_KEY'):
        c.call('chat', BODY, Deadline(2.0))
    assert ctl.stats()['requests'] == 0


def test_client_works_inside_a_running_event_loop(proxy):
    import asyncio
    url, ctl = proxy
    ctl.set('status', status=401)

    async def main():
        with pytest.raises(PlanningError) as err:
            client(url).call('chat', BODY, Deadline(5.0))
        return err.value.code

    assert asyncio.run(main()) == ErrorCode.BACKEND_UNAVAILABLE


@pytest.mark.parametrize('spec', [
    {'mode': 'huge', 'bytes': 200_000},                     # Content-Length says it all
    {'mode': 'huge', 'bytes': 200_000, 'chunked': True},    # no length: stop while reading
    {'mode': 'garbage', 'bytes': MAX_ANSWER_BYTES + 5000},  # 64 kB+ of random bytes
], ids=['huge', 'huge-chunked', 'garbage-64k+'])
def test_an_answer_past_the_size_cap_is_refused_at_once(proxy, spec):
    """A 200 kB nested-bracket answer once held the planner 133 s with an 8 s timeout:
    now the body is read only up to MAX_ANSWER_BYTES, not retried, and the error says why."""
    url, ctl = proxy
    ctl.set(**spec)
    t0 = time.monotonic()
    with pytest.raises(PlanningError) as err:
        client(url).call('chat', BODY, Deadline(8.0))
    assert time.monotonic() - t0 < 4.0                   # well inside the deadline
    assert err.value.code == ErrorCode.NO_VALID_PATH
    assert 'MAX_ANSWER_BYTES' in err.value.message and str(MAX_ANSWER_BYTES) in err.value.message
    assert ctl.stats()['requests'] == 1                  # a runaway answer is not asked again


def test_a_nested_bracket_answer_under_the_cap_is_parsed_well_inside_the_deadline(proxy):
    """Through the planner: a 60 kB ``[[[...]]]`` answer (under the cap) ends in a typed
    NO_VALID_PATH (the parser is linear), and the 200 kB one is cut by the transport."""
    from fm_planner_core.planning import create_planner, run_planner
    from fm_planner_core.scenarios import load_scenario
    url, ctl = proxy
    problem = load_scenario('s1').problem()
    ep = {'name': 'proxy', 'base_url': url + '/v1', 'model': 'm', 'api': 'chat',
          'prompt_format': 'paper', 'max_retries': 0}
    planner = create_planner('llm_openai', endpoint=ep)
    for n, fragment in ((60_000, 'no valid path'), (200_000, 'MAX_ANSWER_BYTES')):
        ctl.set('huge', bytes=n)
        t0 = time.monotonic()
        res = run_planner(planner, problem, 8.0)
        assert time.monotonic() - t0 < 4.0, n
        assert res.error == ErrorCode.NO_VALID_PATH and res.path == [], (n, res.message)
        assert fragment in res.message, (n, res.message)


def test_calls_to_one_endpoint_reuse_one_http_connection():
    """One httpx client per endpoint: three calls (each from a new EndpointClient, as
    planners are rebuilt) travel over one kept-alive TCP connection."""
    import json
    import threading
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
    connections = []
    answer = json.dumps({'choices': [{'message': {'content': 'hi'},
                                      'finish_reason': 'stop'}]}).encode()

    class Handler(BaseHTTPRequestHandler):
        protocol_version = 'HTTP/1.1'              # keep-alive

        def setup(self):                           # once per TCP connection
            super().setup()
            connections.append(self.client_address)

        def do_POST(self):
            self.rfile.read(int(self.headers.get('Content-Length') or 0))
            self.send_response(200)
            self.send_header('Content-Type', 'application/json')
            self.send_header('Content-Length', str(len(answer)))
            self.end_headers()
            self.wfile.write(answer)

        def log_message(self, *args):
            pass

    server = ThreadingHTTPServer(('127.0.0.1', 0), Handler)
    server.daemon_threads = True
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        url = f'http://127.0.0.1:{server.server_address[1]}'
        for _ in range(3):
            assert client(url).call('chat', BODY, Deadline(5.0)).text == 'hi'
        assert len(connections) == 1, connections
    finally:
        server.shutdown()
        server.server_close()
