"""forward_python_logging: the pure-Python packages' records reach a node's log (/rosout)."""

import logging

import pytest

rclpy = pytest.importorskip('rclpy')

from rcl_interfaces.msg import Log  # noqa: E402

from fm_planner_ros.node import forward_python_logging  # noqa: E402
from fm_planner_ros.testing import wait_for  # noqa: E402


def test_core_records_reach_rosout_at_their_severity_until_removed(rclpy_context):
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    node = rclpy.create_node('log_source', context=rclpy_context)
    listener = rclpy.create_node('log_listener', context=rclpy_context)
    seen = []
    listener.create_subscription(Log, '/rosout', lambda m: seen.append(m), QoSProfile(
        depth=100, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(listener)
    remove = forward_python_logging(node.get_logger())
    try:
        lg = logging.getLogger('fm_planner_llm.openai')
        lg.error('grammar refused %s', 'once')
        lg.warning('a retry')
        lg.info('below the forwarding level')

        def got(text):
            ex.spin_once(timeout_sec=0.05)
            return any(text in m.msg and m.name == 'log_source' for m in seen)
        assert wait_for(lambda: got('grammar refused once'), 10.0)
        assert wait_for(lambda: got('a retry'), 10.0)
        levels = {m.msg: m.level for m in seen if m.name == 'log_source'}
        assert levels['[fm_planner_llm.openai] grammar refused once'] == Log.ERROR
        assert levels['[fm_planner_llm.openai] a retry'] == Log.WARN
        assert not any('below the forwarding level' in m for m in levels)
        remove()
        lg.error('after removal')
        node.get_logger().info('sentinel')     # /rosout keeps the node's order
        assert wait_for(lambda: got('sentinel'), 10.0)
        assert not any('after removal' in m.msg for m in seen)
    finally:
        remove()
        ex.shutdown()
        node.destroy_node()
        listener.destroy_node()
