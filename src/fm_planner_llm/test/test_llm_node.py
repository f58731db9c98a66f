"""The installed planner node with the llm_local backend (shipped small model) over DDS."""

import math
from pathlib import Path as FsPath

import pytest

rclpy = pytest.importorskip('rclpy')
pytest.importorskip('torch')

from fm_planner_core.geometry import Box, CollisionChecker  # noqa: E402
from fm_planner_core.scenarios import load_scenario  # noqa: E402
from fm_planner_ros.testing import executable  # noqa: E402
from fm_planner_msgs.srv import PlanPath  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402

from fm_planner_ros.conversions import obstacles_to_msg, path_from_msg, point_to_pose  # noqa: E402

CONFIG = FsPath(__file__).resolve().parents[2] / 'fm_planner_server' / 'config' / 'planner.yaml'


def _request(name, planner_id='llm_local'):
    sc = load_scenario(name)
    req = PlanPath.Request()
    req.start = point_to_pose(sc.start, 'map')
    req.goal = point_to_pose(sc.goal, 'map')
    req.obstacles = obstacles_to_msg(sc.obstacles, 'map')
    req.planner_id = planner_id
    return req, sc


def _call(node, executor, client, req, timeout=60.0):
    future = client.call_async(req)
    executor.spin_until_future_complete(future, timeout_sec=timeout)
    assert future.done(), 'plan_path timed out'
    return future.result()


@pytest.mark.node
def test_plan_path_with_llm_local(processes, rclpy_context):
    proc = processes.start([executable('fm_planner_server', 'planner'), '--ros-args',
                            '--params-file', CONFIG,
                            '-p', 'planners:=[astar, visibility, llm_local]',
                            '-p', 'llm_local.threads:=1'], 'planner')
    node = rclpy.create_node('llm_node_test', context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(node)
    client = node.create_client(PlanPath, 'plan_path')
    try:
        assert client.wait_for_service(timeout_sec=60.0), processes.log(proc)
        for name in ('s1', 's2'):
            req, sc = _request(name)
            res = _call(node, executor, client, req)
            assert res.error_code == PlanPath.Response.ERROR_NONE, (name, res.error_msg)
            assert res.planner_used == 'llm_local' and not res.fallback_used
            pts = path_from_msg(res.path)
            checker = CollisionChecker(sc.obstacles, sc.bounds, 0.7)
            assert len(pts) >= 2 and checker.path_free(pts)
            assert pts[0] == pytest.approx(sc.start) and pts[-1] == pytest.approx(sc.goal)
            assert max(math.dist(a, b) for a, b in zip(pts, pts[1:])) <= 0.5 + 1e-9
            # raw_output is the model's own text, in its dialect
            assert res.raw_output.startswith('W') and res.raw_output.endswith('G')
            assert len(res.waypoints.poses) >= 2

        # A wall the model cannot pass: a typed failure that still carries the model's text.
        req, sc = _request('s1')
        req.obstacles = obstacles_to_msg(
            [Box((x, 0.0, 0.5), (1.0, 1.0, 1.0), id=f'w{i}')
             for i, x in enumerate((-2.5, -1.5, -0.5, 0.5, 1.5, 2.5))], 'map')
        res = _call(node, executor, client, req)
        assert res.error_code in (PlanPath.Response.ERROR_NO_VALID_PATH,
                                  PlanPath.Response.ERROR_TIMEOUT), res.error_msg
        assert not res.fallback_used and len(res.path.poses) == 0
        assert 'W' in res.raw_output
        assert proc.poll() is None, processes.log(proc)
    finally:
        executor.shutdown()
        node.destroy_node()
