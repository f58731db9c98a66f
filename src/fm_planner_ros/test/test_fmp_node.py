"""FmpNode: rclpy's default QoS event handlers kept by default, left out when asked,
and the node still talks over DDS without them."""

import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.event_handler import SubscriptionEventCallbacks  # noqa: E402
from rclpy.qos import QoSProfile  # noqa: E402
from std_msgs.msg import Int32  # noqa: E402

from fm_planner_ros.node import QOS_EVENTS_ENV, FmpNode  # noqa: E402
from fm_planner_ros.testing import wait_for  # noqa: E402


def _handlers(node):
    return len(list(node.waitables))


def test_default_keeps_the_handlers_env_zero_drops_them(rclpy_context, monkeypatch):
    monkeypatch.delenv(QOS_EVENTS_ENV, raising=False)
    warned = FmpNode('fmp_warned', context=rclpy_context)
    monkeypatch.setenv(QOS_EVENTS_ENV, '0')
    lean = FmpNode('fmp_lean', context=rclpy_context)
    explicit = FmpNode('fmp_explicit', context=rclpy_context, qos_event_warnings=True)
    try:
        # /parameter_events (made by rclpy itself) has its handlers only where kept.
        assert _handlers(warned) > 0 and _handlers(explicit) > 0
        assert _handlers(lean) == 0
        before = _handlers(warned)
        warned.create_publisher(Int32, 'x', 1)
        warned.create_subscription(Int32, 'x', lambda m: None, 1)
        assert _handlers(warned) == before + 4
        lean.create_publisher(Int32, 'x', 1)
        lean.create_subscription(Int32, 'x', lambda m: None, 1)
        assert _handlers(lean) == 0
        # Callbacks passed explicitly stay.
        lean.create_subscription(Int32, 'y', lambda m: None, 1, event_callbacks=(
            SubscriptionEventCallbacks(incompatible_qos=lambda e: None,
                                       use_default_callbacks=False)))
        assert _handlers(lean) == 1
    finally:
        for n in (warned, lean, explicit):
            n.destroy_node()


def test_a_lean_pair_exchanges_messages(rclpy_context):
    from rclpy.executors import SingleThreadedExecutor
    qos = QoSProfile(depth=10)
    a = FmpNode('fmp_a', context=rclpy_context, qos_event_warnings=False)
    b = FmpNode('fmp_b', context=rclpy_context, qos_event_warnings=False)
    got = []
    b.create_subscription(Int32, 'n', lambda m: got.append(m.data), qos)
    pub = a.create_publisher(Int32, 'n', qos)
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(b)
    try:
        def arrived():
            pub.publish(Int32(data=7))
            ex.spin_once(timeout_sec=0.05)
            return 7 in got
        assert wait_for(arrived, 20.0)
        a.destroy_publisher(pub)     # no handlers registered: destroying still works
    finally:
        ex.shutdown()
        a.destroy_node()
        b.destroy_node()


def test_the_events_executor_spins_messages_and_sim_time_timers(rclpy_context, monkeypatch):
    """FMP_EXECUTOR=events: single-threaded spinning on rclpy's EventsExecutor, which
    delivers messages and runs a timer on ROS time set by another thread (as the
    executor's lockstep clock does), spun by spin_once in the BackgroundSpinner; the
    default stays rclpy's SingleThreadedExecutor."""
    import threading
    from rclpy.clock import ClockType
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.time import Time
    from fm_planner_ros.node import EXECUTOR_ENV, single_threaded_executor
    from fm_planner_ros.spinner import BackgroundSpinner
    monkeypatch.delenv(EXECUTOR_ENV, raising=False)
    assert isinstance(single_threaded_executor(context=rclpy_context), SingleThreadedExecutor)
    monkeypatch.setenv(EXECUTOR_ENV, 'events')
    ex = single_threaded_executor(context=rclpy_context)
    assert not isinstance(ex, SingleThreadedExecutor)
    ex.shutdown()
    a = FmpNode('fmp_ev_a', context=rclpy_context, qos_event_warnings=False)
    b = FmpNode('fmp_ev_b', context=rclpy_context, qos_event_warnings=False,
                parameter_overrides=[Parameter('use_sim_time', value=True)])
    got, ticks = [], []
    b.create_subscription(Int32, 'ev', lambda m: got.append(m.data), QoSProfile(depth=10))
    b.create_timer(0.1, lambda: ticks.append(b.get_clock().now().nanoseconds))
    pub = a.create_publisher(Int32, 'ev', QoSProfile(depth=10))
    spinner = BackgroundSpinner(b, context=rclpy_context, period=0.05)
    try:
        assert not isinstance(spinner.executor, SingleThreadedExecutor)

        def arrived():
            pub.publish(Int32(data=5))
            return bool(got)
        assert wait_for(arrived, timeout=30.0)
        clock = b.get_clock()

        def advance():      # sim time 10 ms a step from this thread
            for k in range(1, 101):
                clock.set_ros_time_override(Time(nanoseconds=k * 10_000_000,
                                                 clock_type=ClockType.ROS_TIME))
                threading.Event().wait(0.002)
        advance()
        assert wait_for(lambda: len(ticks) >= 10, timeout=30.0), ticks
        assert ticks[0] == 100_000_000 and ticks[9] == 1_000_000_000
    finally:
        spinner.stop()
        a.destroy_node()
        b.destroy_node()


def test_spin_until_shutdown_ends_cleanly_when_the_context_shuts_down_mid_spin():
    """The EventsExecutor raises from spin_once when a SIGINT shuts its context down
    meanwhile (or just before it does): a clean stop; the same error again and again
    with the context still up is not."""
    from types import SimpleNamespace
    from fm_planner_ros.node import SPIN_FAILURES_FATAL, spin_until_shutdown

    class Events:
        def __init__(self, shut_down_after):
            self.ok = True
            self.calls = 0
            self.context = SimpleNamespace(ok=lambda: self.ok)
            self.shut_down_after = shut_down_after    # calls until the shutdown lands

        def spin_once(self, timeout_sec=None):
            self.calls += 1
            if self.calls >= self.shut_down_after:
                self.ok = False
            raise RuntimeError('Unable to convert call argument')
    spin_until_shutdown(Events(shut_down_after=1))      # down during the call: returns
    spin_until_shutdown(Events(shut_down_after=2))      # down a moment later: returns
    never = Events(shut_down_after=10 ** 9)
    with pytest.raises(RuntimeError):
        spin_until_shutdown(never)
    assert never.calls == SPIN_FAILURES_FATAL
