"""Lockstep executor on the ground: ticks that decide nothing do not hold sim time.

The embedded simulator (``vehicle --lockstep --clock``) sends its time where it waits
for the executor's next tick, on the MAVLink link (the executor's clock) and on
``/clock``. Waiting on the ground for a path, the executor asks
for its next tick ``lockstep_idle_period`` later instead of one setpoint period
(``0``: every period), so the clock the simulator publishes moves in those steps."""

from __future__ import annotations

import threading

import pytest

from fm_planner_ros.runtime import executable, free_udp_port
from fm_planner_ros.testing import wait_for

pytestmark = [pytest.mark.node]


def _clock_steps(processes, rclpy_context, idle_period: float) -> list[float]:
    """Gaps [s] between the distinct /clock times while the executor is IDLE."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from fm_planner_msgs.msg import ExecutorState
    import rclpy
    node = rclpy.create_node('idle_probe', context=rclpy_context)
    times, states, lock = [], [], threading.Lock()

    def on_clock(msg):
        t = msg.clock.sec + msg.clock.nanosec * 1e-9
        with lock:
            if states and states[-1] == ExecutorState.STATE_IDLE and (
                    not times or t > times[-1]):
                times.append(t)

    node.create_subscription(Clock, '/clock', on_clock,
                             QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    node.create_subscription(ExecutorState, 'executor/state',
                             lambda m: states.append(m.state), 10)
    ex = SingleThreadedExecutor(context=rclpy_context)
    ex.add_node(node)
    spin = threading.Thread(target=ex.spin, daemon=True)
    spin.start()
    send, listen = free_udp_port(), free_udp_port()
    veh = processes.start([executable('fm_planner_sim', 'vehicle'), '--send-port', send,
                           '--listen-port', listen, '--speed-factor', 20.0, '--clock',
                           '--lockstep'], 'vehicle')
    exe = processes.start([executable('fm_planner_exec', 'executor'), '--ros-args',
                           '-p', 'use_sim_time:=true', '-p', 'lockstep:=true',
                           '-p', f'connection:=udpin:127.0.0.1:{send}',
                           '-p', f'lockstep_idle_period:={idle_period}'], 'executor')
    try:
        assert wait_for(lambda: len(times) >= 6, 60.0), (states[-3:], times,
                                                          processes.log(exe))
        # Its sim time comes over the MAVLink link: no /clock subscription of its own.
        readers = {i.node_name for i in node.get_subscriptions_info_by_topic('/clock')}
        assert 'idle_probe' in readers and 'executor' not in readers, readers
        with lock:
            t = list(times)
        return [b - a for a, b in zip(t[1:], t[2:])]   # the first may be before the ack
    finally:
        processes.stop(exe)
        processes.stop(veh)
        ex.shutdown(timeout_sec=2.0)
        node.destroy_node()


def test_an_idle_executor_lets_sim_time_run_in_idle_periods(processes, rclpy_context):
    gaps = _clock_steps(processes, rclpy_context, 0.5)
    assert min(gaps) >= 0.5 - 1e-6 and max(gaps) <= 0.5 + 0.02, gaps


def test_with_idle_period_zero_every_setpoint_period_is_a_tick(processes, rclpy_context):
    gaps = _clock_steps(processes, rclpy_context, 0.0)
    assert max(gaps) <= 0.05 + 0.02, gaps


def test_landing_in_auto_land_is_idle_but_lowering_under_offboard_is_not():
    """PX4 lands by itself in AUTO.LAND (touchdown, land detector, disarm: 3.5-4 s of sim
    time): nothing to stream, so no tick every setpoint period; anything sent, or the
    vehicle still ours (lowering to NAV_LAND height in OFFBOARD), ticks every period."""
    from fm_planner_exec.executor_node import lockstep_idle
    from fm_planner_exec.offboard import State
    assert lockstep_idle(State.LANDING, in_control=False, sends=False)
    assert not lockstep_idle(State.LANDING, in_control=True, sends=False)
    assert not lockstep_idle(State.LANDING, in_control=False, sends=True)
    assert not lockstep_idle(State.FOLLOWING, in_control=False, sends=False)
    assert lockstep_idle(State.IDLE, in_control=False, sends=False)
    assert lockstep_idle(State.LANDED, in_control=False, sends=False)
    # A goal out: its path is coming, the simulator waits at real time for it to be taken.
    assert not lockstep_idle(State.IDLE, in_control=False, sends=False, goal_out=True)
    assert lockstep_idle(State.LANDED, in_control=False, sends=False, goal_out=True)
