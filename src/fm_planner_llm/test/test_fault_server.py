"""Faults between the planner and a real llama.cpp server, injected by the fault proxy.

Processes: llama.cpp server <- fault proxy <- planner (in this process, or the
installed planner node over DDS). Every fault must end in a typed error or the
fallback path, the next request must be answered, and no invalid path may ever
come back.
"""

import json
import logging
import math
import sys
import threading
import time

import pytest

from fm_planner_core.planning import Deadline, ErrorCode, create_planner, run_planner
from fm_planner_core.scenarios import load_scenario
from fm_planner_ros.testing import assert_safe as check_safe, wait_for
from fm_planner_llm.backends.openai_transport import EndpointClient, FieldRejected
from fm_planner_llm.endpoints import EndpointConfig
from fm_planner_llm.fault_proxy import DEFAULT_GARBAGE_CONTENT, FaultProxyControl
from fm_planner_llm.llama_server import LlamaServer, llama_cpp_available, tiny_random_gguf

pytestmark = [pytest.mark.node,
              pytest.mark.skipif(not llama_cpp_available(),
                                 reason='llama-cpp-python[server] missing: '
                                        'run scripts/build_llama_cpp.sh')]

TYPED = {ErrorCode.TIMEOUT, ErrorCode.BACKEND_UNAVAILABLE, ErrorCode.NO_VALID_PATH}
#: (name, fault spec, deadline [s]) - each fault is permanent until cleared.
FAULTS = [
    ('drop', {'mode': 'drop'}, 3.0),
    ('drop_mid', {'mode': 'drop_mid'}, 3.0),
    ('http500', {'mode': 'status', 'status': 500}, 3.0),
    ('http429', {'mode': 'status', 'status': 429, 'retry_after': 1}, 3.0),
    ('slow', {'mode': 'slow', 'delay_s': 6.0}, 2.0),
    ('drip', {'mode': 'drip', 'delay_s': 0.4, 'chunk': 4}, 2.0),
    ('truncate', {'mode': 'truncate'}, 3.0),
    ('garbage', {'mode': 'garbage'}, 3.0),
    ('garbage_json', {'mode': 'garbage_json'}, 3.0),
    ('garbage_content', {'mode': 'garbage_content'}, 3.0),
    ('huge', {'mode': 'huge', 'bytes': 200_000}, 3.0),
]


def start_proxy(processes, tmp_path, upstream):
    port_file = tmp_path / f'proxy-{time.monotonic_ns()}.port'
    proc = processes.start([sys.executable, '-m', 'fm_planner_llm.fault_proxy',
                            '--upstream', upstream, '--port-file', port_file], 'proxy')
    assert wait_for(lambda: port_file.exists() or proc.poll() is not None, 20)
    assert proc.poll() is None, processes.log(proc)
    url = f'http://127.0.0.1:{port_file.read_text()}'
    return proc, url, FaultProxyControl(url)


@pytest.fixture(scope='module')
def server(tmp_path_factory):
    log = tmp_path_factory.mktemp('llama') / 'server.log'
    with LlamaServer(tiny_random_gguf(), alias='tiny', log_path=log) as s:
        yield s


@pytest.fixture
def proxy(processes, tmp_path, server):
    proc, url, ctl = start_proxy(processes, tmp_path, server.origin)
    yield url, ctl
    ctl.close()


def endpoint(url, **kw):
    return {'name': 'via-proxy', 'base_url': url + '/v1', 'model': 'tiny', 'max_tokens': 32,
            'temperature': 0.0, 'timeout': 10.0, 'max_retries': 2, 'backoff_initial': 0.1,
            'backoff_max': 0.5, **kw}


def assert_safe(problem, res):
    check_safe(problem, res, TYPED)


@pytest.mark.parametrize('name, spec, deadline', FAULTS, ids=[f[0] for f in FAULTS])
def test_fault_gives_typed_error_or_fallback_and_the_next_request_is_answered(
        proxy, name, spec, deadline):
    url, ctl = proxy
    problem = load_scenario('s1').problem()
    # one request per plan (round trips are counted below): no critique rounds
    planner = create_planner('llm_openai', endpoint=endpoint(url), critique_rounds=0)
    fallback = create_planner('astar')
    ctl.set(**spec)
    t0 = time.monotonic()
    res = run_planner(planner, problem, deadline)
    took = time.monotonic() - t0
    assert not res.ok and res.error in TYPED, (res.error, res.message)
    assert took < deadline + 0.3, f'{name}: {took:.2f} s for a {deadline} s deadline'
    assert_safe(problem, res)
    res = run_planner(planner, problem, deadline, fallback=fallback)
    assert res.ok and res.fallback_used and res.planner_id == 'astar', res.message
    assert_safe(problem, res)
    # the same planner object answers the next request once the fault is gone
    ctl.clear()
    before = ctl.stats()['counts'].get('pass', 0)
    res = run_planner(planner, problem, 20.0)
    assert ctl.stats()['counts'].get('pass', 0) == before + 1     # one clean round trip
    assert res.raw_output and DEFAULT_GARBAGE_CONTENT not in res.raw_output
    assert_safe(problem, res)


@pytest.mark.parametrize('spec', [
    {'mode': 'status', 'status': 503, 'count': 1},
    {'mode': 'status', 'status': 429, 'retry_after': 0.5, 'count': 1},
    {'mode': 'drop', 'count': 1},
    {'mode': 'drop_mid', 'count': 2},
    {'mode': 'truncate', 'count': 1},
    {'mode': 'garbage', 'count': 1},
], ids=lambda s: f'{s["mode"]}x{s["count"]}')
def test_transient_faults_are_retried_to_success(proxy, spec):
    url, ctl = proxy
    ctl.set(**spec)
    client = EndpointClient(EndpointConfig.from_dict('p', endpoint(url)))
    body = {'model': 'tiny', 'prompt': 'S 0.0 6.0 G 0.0 -7.0 C 0.7 >', 'max_tokens': 8}
    call = client.call('completions', body, Deadline(15.0))
    assert len(call.attempts) == spec['count'] + 1
    assert call.attempts[-1]['status'] == 200 and isinstance(call.text, str)
    if spec.get('retry_after'):
        assert call.latency_s >= spec['retry_after']


GRAMMAR_BODY = {'model': 'tiny', 'prompt': 'S 0.0 6.0 G 0.0 -7.0 C 0.7 >', 'max_tokens': 8,
                'seed': 3, 'grammar': 'root ::= " W G"\n'}


def test_a_rejected_grammar_is_dropped_alone_and_last_or_kept(proxy, tmp_path):
    """A server that does not know ``grammar`` (HTTP 400): the client sends the request
    again without it, says so in the answer and remembers; when the error names no
    field, the grammar is the last thing given up; a caller that requires it gets a
    typed failure instead of an unconstrained answer."""
    url, ctl = proxy
    cfg = EndpointConfig.from_dict('p', endpoint(url))
    ctl.set('reject_field', fields=['grammar'])      # "unrecognized ... ['grammar']"
    c = EndpointClient(cfg, record_path=str(tmp_path / 'rec.jsonl'))
    call = c.call('completions', GRAMMAR_BODY, Deadline(15.0))
    assert [a.get('status') for a in call.attempts] == [400, 200]
    assert call.dropped == ('grammar',)               # the seed still went
    c.close()
    replayed = EndpointClient(cfg, replay_path=str(tmp_path / 'rec.jsonl')).call(
        'completions', GRAMMAR_BODY, Deadline(15.0))
    assert replayed.replayed and replayed.dropped == ('grammar',)   # a replay knows it too
    call = c.call('completions', GRAMMAR_BODY, Deadline(15.0))
    assert len(call.attempts) == 1 and call.dropped == ('grammar',)

    ctl.set('reject_field', fields=['grammar'], message='bad request')
    call = EndpointClient(cfg).call('completions', GRAMMAR_BODY, Deadline(15.0))
    assert [(a.get('status'), a.get('dropped')) for a in call.attempts] == [
        (400, None), (400, ['seed']), (200, ['grammar', 'seed'])]

    ctl.set('reject_field', fields=['grammar'])
    before = ctl.stats()['requests']
    with pytest.raises(FieldRejected) as err:
        EndpointClient(cfg).call('completions', GRAMMAR_BODY, Deadline(15.0),
                                 keep=('grammar',))
    assert err.value.code == ErrorCode.BACKEND_UNAVAILABLE and err.value.fields == ('grammar',)
    assert 'HTTP 400' in err.value.message
    assert ctl.stats()['requests'] == before + 1      # not retried


def _dialect_endpoint(url, model):
    return {**endpoint(url), 'model': model, 'api': 'completions', 'prompt_format': 'fmp',
            'max_tokens': 40}


def test_llm_openai_without_its_grammar_logs_once_or_fails_when_required(proxy, caplog):
    """After the grammar was refused, every answer is unconstrained: one error in the
    log for all of them; with require_grammar the plan fails, typed, and the fallback
    answers."""
    url, ctl = proxy
    problem = load_scenario('s1').problem()
    ctl.set('reject_field', fields=['grammar'])
    planner = create_planner('llm_openai', endpoint=_dialect_endpoint(url, 'tiny'))
    with caplog.at_level(logging.WARNING, logger='fm_planner_llm'):
        for _ in range(3):
            assert_safe(problem, run_planner(planner, problem, 10.0))
    errors = [r.getMessage() for r in caplog.records if r.levelno >= logging.ERROR]
    assert len(errors) == 1 and 'rejected the grammar' in errors[0], errors
    assert "decoding 'none'" in errors[0] and 'require_grammar' in errors[0]

    strict = create_planner('llm_openai', endpoint=_dialect_endpoint(url, 'tiny'),
                            require_grammar=True)
    before = ctl.stats()['requests']
    res = run_planner(strict, problem, 10.0)
    assert res.error == ErrorCode.BACKEND_UNAVAILABLE and 'require_grammar' in res.message
    assert ctl.stats()['requests'] == before + 1
    res = run_planner(strict, problem, 10.0, fallback=create_planner('astar'))
    assert res.ok and res.fallback_used and res.report.planner_used == 'astar'
    assert res.info['primary_error'] == 'BACKEND_UNAVAILABLE'


def test_the_report_says_decoding_none_when_the_grammar_was_refused(processes, tmp_path,
                                                                   shipped_server):
    """The shipped model served by llama.cpp: with its grammar the report names the
    decoding mode; behind a server that refuses the grammar it says 'none'."""
    _, url, ctl = start_proxy(processes, tmp_path, shipped_server.origin)
    try:
        problems = [load_scenario(s).problem() for s in ('s1', 's2', 'obs4', 'obs5')]
        ep = _dialect_endpoint(url, 'fmp-planner-small')
        with_grammar = create_planner('llm_openai', endpoint=ep, decoding='guided')
        ctl.set('reject_field', fields=['grammar'])
        without = create_planner('llm_openai', endpoint=ep)
        answered = 0
        for p in problems:
            ctl.clear()
            res = run_planner(with_grammar, p, 30.0)
            assert res.ok and res.report.decoding == 'guided', res.message
            ctl.set('reject_field', fields=['grammar'])
            res = run_planner(without, p, 30.0)
            assert_safe(p, res)
            if res.ok:
                answered += 1
                assert res.info['decoding'] == 'none' and res.report.decoding == 'none'
                assert res.report.planner_used == 'llm_openai' and not res.fallback_used
        assert answered, 'the unconstrained model answered none of the scenarios'
    finally:
        ctl.close()


def test_server_killed_mid_request_then_restarted(processes, tmp_path):
    """SIGKILL the real server while a request is in flight (held by the proxy),
    fall back, bring the server back on the same port and plan again."""
    gguf = tiny_random_gguf()
    srv = LlamaServer(gguf, alias='tiny', log_path=tmp_path / 'a.log').start()
    try:
        _, url, ctl = start_proxy(processes, tmp_path, srv.origin)
        ctl.set('slow', delay_s=1.0, count=1)
        problem = load_scenario('s2').problem()
        planner = create_planner('llm_openai', endpoint=endpoint(url))
        out = {}
        t = threading.Thread(target=lambda: out.setdefault('res', run_planner(
            planner, problem, 6.0, fallback=create_planner('astar'))))
        t.start()
        time.sleep(0.4)
        srv.kill()                                   # the request is in flight now
        t.join(30)
        res = out['res']
        assert res.ok and res.fallback_used
        assert res.info['primary_error'] in ('BACKEND_UNAVAILABLE', 'TIMEOUT')
        assert_safe(problem, res)
        srv2 = LlamaServer(gguf, alias='tiny', port=srv.port,
                           log_path=tmp_path / 'b.log').start()
        try:
            res = run_planner(planner, problem, 20.0)
            assert res.raw_output and res.error in (ErrorCode.NONE, ErrorCode.NO_VALID_PATH)
            assert_safe(problem, res)
        finally:
            srv2.stop()
        ctl.close()
    finally:
        srv.stop()


rclpy = pytest.importorskip('rclpy')


@pytest.mark.e2e
def test_planner_node_stays_up_across_faults(processes, tmp_path, rclpy_context, server):
    """The installed planner node (llm_openai via the proxy, fallback A*) answers every
    request during and after each fault, and never publishes an invalid path."""
    from fm_planner_ros.testing import executable
    from fm_planner_ros.conversions import obstacles_to_msg, path_from_msg, point_to_pose
    from fm_planner_msgs.srv import PlanPath
    from rclpy.executors import SingleThreadedExecutor

    _, url, ctl = start_proxy(processes, tmp_path, server.origin)
    eps = tmp_path / 'endpoints.yaml'
    eps.write_text(json.dumps({'endpoints': {'llamacpp-fmp-small': {
        **endpoint(url), 'name': 'llamacpp-fmp-small', 'api': 'completions',
        'prompt_format': 'fmp'}}}))
    params = tmp_path / 'planner.yaml'
    params.write_text('planner:\n  ros__parameters:\n'
                      '    planners: [astar, llm_openai]\n'
                      '    fallback_planner: astar\n'
                      '    timeout: 2.5\n')
    node = processes.start([executable('fm_planner_server', 'planner'), '--ros-args',
                            '--params-file', params], 'planner',
                           env={'FMP_ENDPOINTS_FILE': str(eps)})
    test_node = rclpy.create_node('fault_test_client', context=rclpy_context)
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(test_node)
    client = test_node.create_client(PlanPath, 'plan_path')
    try:
        assert client.wait_for_service(timeout_sec=30.0), processes.log(node)
        sc = load_scenario('s1')
        problem = sc.problem()

        def plan():
            req = PlanPath.Request()
            req.start = point_to_pose(sc.start, 'map')
            req.goal = point_to_pose(sc.goal, 'map')
            req.obstacles = obstacles_to_msg(sc.obstacles, 'map')
            req.planner_id = 'llm_openai'
            fut = client.call_async(req)
            ex.spin_until_future_complete(fut, timeout_sec=30.0)
            assert fut.done(), 'plan_path timed out: ' + processes.log(node)[-2000:]
            return fut.result()

        for name, spec, _ in FAULTS:
            ctl.set(**spec)
            r = plan()
            assert node.poll() is None, f'node died on {name}: ' + processes.log(node)[-2000:]
            assert r.error_code == 0 and r.fallback_used and r.planner_used == 'astar', \
                (name, r.error_code, r.error_msg)
            pts = path_from_msg(r.path)
            assert problem.checker().first_violation(pts) is None
            assert math.dist(pts[0], sc.start) < 1e-6 and math.dist(pts[-1], sc.goal) < 1e-6
            ctl.clear()
            r = plan()                              # answered by the model again
            assert r.error_code == 0 and r.raw_output, (name, r.error_msg)
        assert node.poll() is None
    finally:
        ex.shutdown()
        test_node.destroy_node()
        ctl.close()
