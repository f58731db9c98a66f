"""Shared pytest fixtures: DDS isolation, installed executables, process cleanup."""

from __future__ import annotations

import os
import sys

import pytest

# One DDS domain per pytest process, so concurrent test runs on one machine never see
# each other's nodes; subprocesses inherit it through the environment.
os.environ.setdefault('ROS_DOMAIN_ID', str(1 + os.getpid() % 100))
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


