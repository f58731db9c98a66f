"""call_service over real DDS: a lost answer is asked for again (idempotent services only),
a late answer to a forgotten request is not taken for the new one, and a service that
never answers is a ServiceError at the deadline."""

import threading
import time

import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.callback_groups import ReentrantCallbackGroup  # noqa: E402
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from fm_planner_ros.services import ServiceError, call_service  # noqa: E402


class _Server:
    """A Trigger server whose first ``hold`` requests answer only after ``release`` is set
    (or ``hold_s`` passed): an answer that, to the client, is lost."""

    def __init__(self, context, name, hold: int, hold_s: float):
        self.node = rclpy.create_node(f'{name}_server', context=context)
        self.calls = 0
        self.release = threading.Event()
        self._hold, self._hold_s = hold, hold_s
        self._lock = threading.Lock()
        self.node.create_service(Trigger, name, self._on, callback_group=ReentrantCallbackGroup())
        self.executor = MultiThreadedExecutor(num_threads=3, context=context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self.executor.spin, daemon=True)
        self._thread.start()

    def _on(self, _req, res):
        with self._lock:
            self.calls += 1
            n = self.calls
        if n <= self._hold:
            self.release.wait(self._hold_s)
        else:
            self.release.set()          # the resent request frees the held one (late answer)
        res.success, res.message = True, f'answer {n}'
        return res

    def close(self):
        self.release.set()
        self.executor.shutdown()
        self.node.destroy_node()


@pytest.fixture
def client_side(rclpy_context):
    node = rclpy.create_node('call_service_client', context=rclpy_context)
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(node)
    yield node, ex
    ex.shutdown()
    node.destroy_node()


@pytest.mark.node
def test_a_lost_answer_is_asked_for_again(rclpy_context, client_side):
    node, ex = client_side
    srv = _Server(rclpy_context, 'fmp_resend', hold=1, hold_s=30.0)
    try:
        cli = node.create_client(Trigger, 'fmp_resend')
        res = call_service(ex, cli, Trigger.Request(), 30.0, resend_after=0.5)
        # The second send's answer, not the first's (which came late, after the resend).
        assert res.message == 'answer 2', res.message
        assert srv.calls == 2
        # The late answer to the forgotten first request is not waiting to be taken for
        # the next call: a fresh call gets a fresh answer.
        assert call_service(ex, cli, Trigger.Request(), 30.0).message == 'answer 3'
    finally:
        srv.close()


@pytest.mark.node
def test_sent_once_without_resend_and_a_clear_error_at_the_deadline(rclpy_context,
                                                                    client_side):
    node, ex = client_side
    srv = _Server(rclpy_context, 'fmp_once', hold=1, hold_s=30.0)
    try:
        cli = node.create_client(Trigger, 'fmp_once')
        t0 = time.monotonic()
        with pytest.raises(ServiceError, match='did not answer within 2 s .1 send.'):
            call_service(ex, cli, Trigger.Request(), 2.0)
        assert time.monotonic() - t0 < 10.0
        assert srv.calls == 1                    # a non-idempotent call is never resent
    finally:
        srv.close()


@pytest.mark.node
def test_no_server_is_a_clear_error(client_side):
    node, ex = client_side
    cli = node.create_client(Trigger, 'fmp_nobody_serves_this')
    with pytest.raises(ServiceError, match='not available within 1 s'):
        call_service(ex, cli, Trigger.Request(), 1.0, resend_after=0.2)
