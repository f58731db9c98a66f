"""Shared pytest fixtures: DDS isolation, installed executables, process cleanup, PX4 SITL."""

from __future__ import annotations

import os
import sys

import pytest

# One DDS domain per pytest process (claimed: no other process on this host has it), so
# concurrent test runs and benchmarks never see each other's nodes; subprocesses
# inherit it through the environment.
from fm_planner_ros.runtime import TEST_DOMAINS, ensure_ros_domain  # noqa: E402

ensure_ros_domain(*TEST_DOMAINS)
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')
os.environ.setdefault('PYTHONUNBUFFERED', '1')

from fm_planner_ros.testing import Processes  # noqa: E402


@pytest.fixture
def processes(tmp_path, request):
    procs = Processes(tmp_path)
    yield procs
    procs.stop_all()
    if request.node.rep_call.failed if hasattr(request.node, 'rep_call') else False:
        for p, log in procs.procs:
            sys.stderr.write(f'\n----- {log.name} -----\n{log.read_text(errors="replace")[-4000:]}')


@pytest.hookimpl(tryfirst=True, hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    setattr(item, 'rep_' + rep.when, rep)


@pytest.fixture
def rclpy_context():
    """An initialised rclpy context for test-side nodes, shut down afterwards."""
    import rclpy
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)




@pytest.fixture
def px4_sitl(tmp_path, request):
    """Factory: start a real PX4 SITL (its own instance number) and wait until it is ready.

    ``start(params=None, origin_enu=(0, 0, 0), wait=True, timeout=120, launch=True,
    mocap_node=None)`` returns a :class:`fm_planner_sim.px4_sitl.Px4Sitl` (``launch=False``: its instance
    reserved, not started, for a test that starts something before PX4); every one is stopped (working directory
    removed) after the test; its console log stays in the test's tmp dir and is printed
    when the test fails. Skips the test when ``FMP_PX4_SITL`` names no PX4 SITL folder.
    With ``mocap_node`` (an rclpy node) PX4 flies on emulated motion capture published by
    that node on ``mocap/pose`` (the executor must run for PX4 to become ready: pass
    ``wait=False`` and wait after starting it).
    """
    from fm_planner_sim.px4_sitl import Px4Sitl, unavailable_reason
    reason = unavailable_reason()
    if reason:
        pytest.skip(reason)
    made = []

    def start(params=None, origin_enu=(0.0, 0.0, 0.0), wait=True, timeout=120.0, launch=True,
              mocap_node=None):
        params = dict(params or {})
        if mocap_node is not None:
            # Emulated OptiTrack from PX4's ground truth, published by ``mocap_node``
            # (the executor forwards it; PX4 is ready only once it fuses it).
            from fm_planner_sim.px4_sitl import MOCAP_PARAMS
            from fm_planner_sim.px4_vehicle import MocapEmulator, TruthPublisher
            params = {**MOCAP_PARAMS, **params}
        # With mocap, this test process relays PX4's only position source (its truth
        # thread publishes the mocap): PX4 and that thread run at the hardware priority,
        # as the mission runs them (a normal PX4 and relay starved on a loaded CI machine
        # and PX4 failed safe right after arming).
        from fm_planner_ros.runtime import HARDWARE_NICE, HARDWARE_RT
        sitl = Px4Sitl(params=params, log_path=tmp_path / f'px4-{len(made)}.log',
                       origin_enu=origin_enu,
                       truth_rate_hz=100.0 if mocap_node is not None else None,
                       priority=(HARDWARE_NICE, HARDWARE_RT) if mocap_node is not None
                       else None)
        if mocap_node is not None:
            sitl.add_truth_listener(TruthPublisher(mocap_node, mocap=MocapEmulator()).on_truth)
        made.append(sitl)
        if not launch:
            return sitl.reserve()
        sitl.start()
        if wait:
            sitl.wait_ready(timeout)
        return sitl

    yield start
    for sitl in made:
        sitl.stop()
    if getattr(request.node, 'rep_call', None) is not None and request.node.rep_call.failed:
        for sitl in made:
            if sitl.log_path is not None and sitl.log_path.exists():
                sys.stderr.write(f'\n----- {sitl.log_path.name} (instance {sitl.instance}, '
                                 f'truth thread {sitl.rx_scheduling or "not started"}) -----\n'
                                 + sitl.log_path.read_text(errors='replace')[-4000:])
