"""Executor node: parameter validation, shipped configs, mocap forwarding over real links."""

import re
import sys
import time
from pathlib import Path

import pytest
import yaml

from fm_planner_ros.testing import executable, free_udp_port, wait_for
from fm_planner_core.params import defaults, validate
from fm_planner_exec.executor_node import PARAMS, ExecutorNode
from fm_planner_exec.harness import Observer, executor_command, sim_command

CONFIG = Path(__file__).resolve().parents[1] / 'config'


DEFAULTS = defaults(PARAMS)


def _problem(overrides) -> str:
    """Why the executor refuses ``overrides`` ('' = accepted): the table's own checks
    (types, ranges, choices, lengths), then the node's (values that must fit together)."""
    try:
        p = validate(PARAMS, {**DEFAULTS, **overrides})
    except ValueError as exc:
        return str(exc)
    return ExecutorNode._validate(p)


@pytest.mark.parametrize('name', ['sim.yaml', 'px4_sitl.yaml', 'qav250.yaml'])
def test_shipped_configs_are_valid_and_complete(name):
    data = yaml.safe_load((CONFIG / name).read_text())
    params = data['/**']['ros__parameters']
    unknown = set(params) - set(DEFAULTS)
    assert not unknown, unknown
    assert _problem(params) == ''


def test_defaults_in_code_match_sim_yaml():
    params = yaml.safe_load((CONFIG / 'sim.yaml').read_text())['/**']['ros__parameters']
    for k, v in params.items():
        if k == 'connection':
            continue
        default = DEFAULTS[k]
        assert (v == default) or (isinstance(v, (int, float)) and float(v) == default), k


@pytest.mark.parametrize('overrides,needle', [
    ({'cruise_speed': 3.0, 'max_speed': 2.0}, 'exceeds max_speed'),
    ({'geofence.x': [1.0, -1.0]}, 'lo < hi'),
    ({'geofence.y': [1.0]}, 'geofence.y must have 2 elements'),
    ({'setpoint_rate_hz': 500.0}, 'setpoint_rate_hz = 500.0 is outside [2.0, 250.0]'),
    ({'mocap_forward_rate_hz': 120.0}, 'outside [30.0, 50.0]'),
    ({'yaw_mode': 'spin'}, 'yaw_mode'),
    ({'local_origin_enu': [0.0, 1.0]}, 'local_origin_enu'),
    ({'lookahead': float('nan')}, 'lookahead'),
])
def test_invalid_parameters_are_refused_with_a_reason(overrides, needle):
    assert needle in _problem(overrides)


@pytest.mark.node
def test_link_timeout_at_the_heartbeat_period_warns(processes):
    p = processes.start(executor_command(free_udp_port(), 20.0, {'link_timeout': 1.0}),
                        'executor')
    assert wait_for(lambda: 'executor up' in processes.log(p), 30.0), processes.log(p)
    assert 'link_timeout 1.00 s <= the heartbeat period' in processes.log(p)
    assert processes.stop(p) == 0


@pytest.mark.node
def test_node_refuses_to_start_with_bad_parameters(processes):
    p = processes.start(executor_command(free_udp_port(), 20.0,
                                         {'cruise_speed': 4.0, 'max_speed': 1.0}), 'executor')
    assert p.wait(20) == 2
    assert 'cannot start' in processes.log(p) and 'max_speed' in processes.log(p)
    p = processes.start([str(executable('fm_planner_exec', 'executor')), '--ros-args',
                         '-p', 'connection:=udpin:300.0.0.1:1'], 'executor2')
    assert p.wait(20) == 2
    assert 'cannot open MAVLink connection' in processes.log(p)


@pytest.mark.node
@pytest.mark.e2e
def test_mocap_is_forwarded_downsampled_to_px4(processes, rclpy_context):
    from geometry_msgs.msg import PoseStamped
    from rclpy.qos import qos_profile_sensor_data
    sp, lp = free_udp_port(), free_udp_port()
    sim = processes.start(sim_command(sp, lp, 's1'), 'sim')
    ex = processes.start(executor_command(sp, 20.0, {'mocap_forward_rate_hz': 30.0}),
                         'executor')
    obs = Observer(rclpy_context)
    try:
        pub = obs.node.create_publisher(PoseStamped, 'mocap/pose', qos_profile_sensor_data)
        assert obs.wait_state('IDLE', 20.0)
        assert wait_for(lambda: pub.get_subscription_count() > 0, 10.0)
        end = time.monotonic() + 7.0
        while time.monotonic() < end:         # OptiTrack-like 120 Hz
            m = PoseStamped()
            m.header.frame_id = 'map'
            m.header.stamp = obs.node.get_clock().now().to_msg()
            m.pose.position.x, m.pose.position.y = 0.0, 6.0
            m.pose.orientation.w = 1.0
            pub.publish(m)
            time.sleep(1.0 / 120.0)
        assert wait_for(lambda: 'VISION_POSITION_ESTIMATE' in processes.log(sim), 5.0)
        rates = [float(r) for r in re.findall(r'VISION_POSITION_ESTIMATE: ([\d.]+) Hz',
                                              processes.log(sim))]
        # Sleep-paced 120 Hz publishing on a busy machine runs slower: only an upper bound
        # is sharp (never more than the configured rate), the lower one is loose.
        assert rates and 15.0 <= rates[-1] <= 31.0, rates
        assert ex.poll() is None, processes.log(ex)[-2000:]
    finally:
        obs.close()


@pytest.mark.node
def test_runtime_parameter_changes_are_validated(processes, rclpy_context):
    import rclpy
    from rcl_interfaces.msg import Parameter as ParamMsg, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from fm_planner_ros.services import call_service
    ex = processes.start(executor_command(free_udp_port(), 20.0), 'executor')
    from rclpy.executors import SingleThreadedExecutor
    node = rclpy.create_node('param_client', context=rclpy_context)
    spinner = SingleThreadedExecutor(context=rclpy_context)
    spinner.add_node(node)
    try:
        cli = node.create_client(SetParameters, '/executor/set_parameters')
        assert cli.wait_for_service(timeout_sec=20.0)

        def set_double(name, value):
            p = ParamMsg(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                         double_value=value))
            return call_service(spinner, cli, SetParameters.Request(parameters=[p]), 30.0,
                                resend_after=3.0).results[0]

        ok = set_double('cruise_speed', 1.5)
        assert ok.successful, ok.reason
        too_fast = set_double('cruise_speed', 3.0)          # max_speed is 2.0
        assert not too_fast.successful and 'max_speed' in too_fast.reason
        ro = set_double('max_speed', 9.0)                   # flight-critical: read-only
        assert not ro.successful and 'read-only' in ro.reason.lower()
        out_of_range = set_double('lookahead', 50.0)
        assert not out_of_range.successful
        assert ex.poll() is None
    finally:
        spinner.shutdown()
        node.destroy_node()


@pytest.mark.node
def test_state_publication_is_consistent_under_concurrent_callbacks(rclpy_context):
    """executor/state is published from the setpoint group and the io group (and the
    obstacle group runs the controller): many threads at once must raise nothing, and
    every message must be one consistent snapshot, published in stamp order."""
    import threading
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from fm_planner_msgs.msg import ExecutorState, ObstacleArray, Obstacle
    from fm_planner_exec.offboard import State

    node = ExecutorNode(context=rclpy_context, parameter_overrides=[
        Parameter('connection', value=f'udpin:127.0.0.1:{free_udp_port()}')])
    got = []
    sub_node = rclpy.create_node('state_listener', context=rclpy_context)
    sub_node.create_subscription(ExecutorState, 'executor/state', got.append, 1000)
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(sub_node)
    spin = threading.Thread(target=ex.spin, daemon=True)
    spin.start()
    errors = []
    try:
        assert wait_for(lambda: node.state_pub.get_subscription_count() > 0, 10.0)
        arr = ObstacleArray()
        arr.header.frame_id = 'map'
        o = Obstacle()
        o.center.x, o.center.y, o.center.z = 0.0, 0.0, 0.5
        o.size.x = o.size.y = o.size.z = 1.0
        arr.obstacles.append(o)

        def hammer(fn, *args):
            try:
                for _ in range(300):
                    fn(*args)
            except Exception as e:  # noqa: BLE001 - the test is that nothing raises
                errors.append(e)
        jobs = ([(node._on_setpoint_timer,)] * 3 + [(node._on_state_timer,)] * 3
                + [(node._publish_state,)] * 3 + [(node._on_obstacles, arr)] * 3)
        ths = [threading.Thread(target=hammer, args=j) for j in jobs]
        old_interval = sys.getswitchinterval()
        sys.setswitchinterval(1e-5)        # switch threads often: races show up
        try:
            for th in ths:
                th.start()
            for th in ths:
                th.join()
        finally:
            sys.setswitchinterval(old_interval)
        assert not errors, errors[:3]
        assert wait_for(lambda: len(got) >= 600, 20.0), len(got)
        stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in got]
        assert stamps == sorted(stamps)
        for m in got:
            assert m.state_name == State(m.state).name and m.header.frame_id == 'map'
    finally:
        ex.shutdown(timeout_sec=1.0)
        sub_node.destroy_node()
        node.destroy_node()


def test_a_lockstep_executor_ticks_on_link_time_and_never_once_its_context_is_down():
    """Lockstep: the simulator's time from the link moves the node's clock (and runs its
    tick); after the context is shut down (a SIGINT does that from rclpy's signal
    handler) or the node is closing, a time from the link does nothing (a tick then
    crashed the process in C, SIGSEGV at the end of 18 of 1,240 missions)."""
    import rclpy
    from rclpy.parameter import Parameter
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx)
    node = ExecutorNode(context=ctx, parameter_overrides=[
        Parameter('connection', value=f'udpin:127.0.0.1:{free_udp_port()}'),
        Parameter('use_sim_time', value=True), Parameter('lockstep', value=True)])
    try:
        node._on_link_sim_time(1_000_000_000)
        assert node.get_clock().now().nanoseconds == 1_000_000_000
        node._on_link_sim_time(500_000_000)           # never backwards
        assert node.get_clock().now().nanoseconds == 1_000_000_000
        rclpy.try_shutdown(context=ctx)
        assert node._closing
        node._on_link_sim_time(2_000_000_000)
        assert node.get_clock().now().nanoseconds == 1_000_000_000
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
