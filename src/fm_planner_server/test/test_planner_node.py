"""The installed planner node over real DDS: plan_path, latched planned_path, error codes,
parameter validation, and replanning on goal_pose / new obstacles."""

import math
import time
from pathlib import Path as FsPath

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from fm_planner_core.geometry import Box, CollisionChecker  # noqa: E402
from fm_planner_core.scenarios import load_scenario  # noqa: E402
from fm_planner_ros.testing import executable, wait_for  # noqa: E402
from fm_planner_ros.services import call_service  # noqa: E402
from fm_planner_msgs.msg import ObstacleArray, PlanReport  # noqa: E402
from fm_planner_msgs.srv import PlanPath  # noqa: E402
from geometry_msgs.msg import PoseStamped  # noqa: E402
from nav_msgs.msg import Path  # noqa: E402
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402

from fm_planner_ros.conversions import (obstacles_to_msg, path_from_msg,  # noqa: E402
                                        point_to_pose)

CONFIG = FsPath(__file__).resolve().parents[1] / 'config' / 'planner.yaml'
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)


class Client:
    """Test-side node: service calls and topic I/O with a private executor."""

    def __init__(self, context):
        self.node = rclpy.create_node('planner_test_client', context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.plan = self.node.create_client(PlanPath, 'plan_path')
        self.params = self.node.create_client(SetParameters, 'planner/set_parameters')

    def call(self, client, request, timeout=30.0, resend_after=None):
        """``resend_after`` [s] for idempotent services only (fm_planner_ros.services)."""
        return call_service(self.executor, client, request, timeout,
                            resend_after=resend_after)

    def spin(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)

    def spin_until(self, pred, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if pred():
                return True
            self.executor.spin_once(timeout_sec=0.05)
        return pred()

    def set_param(self, name, value):
        v = ParameterValue()
        if isinstance(value, bool):
            v.type, v.bool_value = ParameterType.PARAMETER_BOOL, value
        elif isinstance(value, int):
            v.type, v.integer_value = ParameterType.PARAMETER_INTEGER, value
        elif isinstance(value, float):
            v.type, v.double_value = ParameterType.PARAMETER_DOUBLE, value
        else:
            v.type, v.string_value = ParameterType.PARAMETER_STRING, value
        res = self.call(self.params, SetParameters.Request(parameters=[Parameter(name=name,
                                                                                  value=v)]),
                        resend_after=3.0)
        return res.results[0]

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()


def _assert_same(a, b):
    np.testing.assert_allclose(np.asarray(a), np.asarray(b), atol=1e-9)


def _request(scenario, planner_id='', **over):
    sc = load_scenario(scenario)
    req = PlanPath.Request()
    req.start = point_to_pose(over.get('start', sc.start), 'map')
    req.goal = point_to_pose(over.get('goal', sc.goal), 'map')
    req.obstacles = obstacles_to_msg(sc.obstacles, 'map')
    req.planner_id = planner_id
    return req, sc


def _start_node(processes, env=None):
    proc = processes.start([executable('fm_planner_server', 'planner'), '--ros-args',
                            '--params-file', CONFIG], 'planner', env=env)
    return proc


@pytest.mark.node
@pytest.mark.parametrize('executor', ['default', 'events'])
def test_plan_path_service(processes, rclpy_context, executor):
    """plan_path end to end; with FMP_EXECUTOR=events (lockstep missions) the service
    waits for the core on the spinning thread and answers all the same."""
    from fm_planner_ros.node import EXECUTOR_ENV
    proc = _start_node(processes, env={EXECUTOR_ENV: 'events'} if executor == 'events'
                       else None)
    cl = Client(rclpy_context)
    try:
        assert cl.plan.wait_for_service(timeout_sec=30.0), processes.log(proc)

        # S2 with the default planner: a collision-free dense path in frame map.
        req, sc = _request('s2')
        res = cl.call(cl.plan, req)
        assert res.error_code == PlanPath.Response.ERROR_NONE, res.error_msg
        assert res.planner_used == 'astar' and not res.fallback_used
        assert res.path.header.frame_id == 'map' and res.waypoints.header.frame_id == 'map'
        pts = path_from_msg(res.path)
        checker = CollisionChecker(sc.obstacles, sc.bounds, 0.7)
        assert len(pts) >= 10 and checker.path_free(pts)
        assert pts[0] == pytest.approx(sc.start) and pts[-1] == pytest.approx(sc.goal)
        assert max(math.dist(a, b) for a, b in zip(pts, pts[1:])) <= 0.5 + 1e-9
        assert res.path_length == pytest.approx(
            sum(math.dist(a, b) for a, b in zip(pts, pts[1:])), rel=1e-9)
        assert 0.0 < res.planning_time < 30.0 and len(res.waypoints.poses) >= 2
        # who did what: the classical planner's own answer, no repair, no fallback
        rep = res.report
        assert rep.trigger == 'plan_path' and rep.planner_used == 'astar'
        assert rep.planner_requested == 'astar' and rep.decoding == 'none'
        assert rep.raw_valid and not rep.repaired and not rep.fallback_used
        assert rep.path_length == pytest.approx(res.path_length)
        reports = []
        cl.node.create_subscription(PlanReport, 'plan_report', reports.append,
                                    QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                                               durability=DurabilityPolicy.TRANSIENT_LOCAL))
        assert cl.spin_until(lambda: reports, 10.0), 'no plan_report with the path'
        assert reports[-1].planner_used == 'astar'

        # planned_path is latched: a subscriber that joins late still gets the plan.
        got = []
        cl.node.create_subscription(Path, 'planned_path', got.append, LATCHED)
        assert cl.spin_until(lambda: got, 10.0), 'no latched planned_path'
        _assert_same(path_from_msg(got[-1]), pts)

        # every other backend by id
        for pid in ('visibility', 'rrt', 'greedy'):
            r = cl.call(cl.plan, _request('s2', pid)[0])
            assert r.error_code == 0 and r.planner_used == pid, (pid, r.error_msg)
            assert checker.path_free(path_from_msg(r.path))

        # error codes; the node stays up after each
        R = PlanPath.Response
        cases = [
            (_request('s2', start=(0.0, -1.5, 0.5))[0], R.ERROR_START_IN_COLLISION),
            (_request('s2', goal=(-2.5, -3.5, 0.5))[0], R.ERROR_GOAL_IN_COLLISION),
            (_request('s2', 'no_such_planner')[0], R.ERROR_UNKNOWN_PLANNER),
            (_request('s2', 'llm_openai')[0], R.ERROR_UNKNOWN_PLANNER),  # not enabled
            (_request('s2', start=(math.nan, 6.0, 0.5))[0], R.ERROR_INVALID_REQUEST),
            (_request('s2', goal=(0.0, math.inf, 0.5))[0], R.ERROR_INVALID_REQUEST),
            (_request('s2', start=(9.0, 6.0, 0.5))[0], R.ERROR_OUT_OF_BOUNDS),
        ]
        bad_frame = _request('s2')[0]
        bad_frame.start.header.frame_id = 'odom'
        cases.append((bad_frame, PlanPath.Response.ERROR_INVALID_REQUEST))
        bad_box = _request('s2')[0]
        bad_box.obstacles.obstacles[0].size.x = -1.0
        cases.append((bad_box, PlanPath.Response.ERROR_INVALID_REQUEST))
        nan_box = _request('s2')[0]
        nan_box.obstacles.obstacles[1].center.y = math.nan
        cases.append((nan_box, PlanPath.Response.ERROR_INVALID_REQUEST))
        latest = _request('s2')[0]
        latest.use_latest_obstacles = True          # nothing received on obstacles yet
        cases.append((latest, PlanPath.Response.ERROR_INVALID_REQUEST))
        for req, code in cases:
            r = cl.call(cl.plan, req)
            assert r.error_code == code, (code, r.error_code, r.error_msg)
            assert r.error_msg and len(r.path.poses) == 0 and r.path_length == 0.0
            assert proc.poll() is None, processes.log(proc)

        # use_latest_obstacles: the obstacles topic replaces the request's (empty) list.
        pub = cl.node.create_publisher(ObstacleArray, 'obstacles', RELIABLE)
        assert cl.spin_until(lambda: pub.get_subscription_count() > 0, 10.0)
        pub.publish(obstacles_to_msg(sc.obstacles, 'map'))
        cl.spin(0.5)
        latest.obstacles = ObstacleArray()
        r = cl.call(cl.plan, latest)
        assert r.error_code == 0, r.error_msg
        assert checker.path_free(path_from_msg(r.path))
        _assert_same(path_from_msg(r.path), pts)   # same as with explicit obstacles

        # parameters: validated on change, backend parameters rebuild the backend
        assert not cl.set_param('default_planner', 'nope').successful
        assert not cl.set_param('clearance', -1.0).successful          # descriptor range
        assert not cl.set_param('clearance_mode', 'edges').successful
        assert not cl.set_param('fallback_planner', 'llm_local').successful  # not enabled
        assert not cl.set_param('astar.connectivity', 6).successful
        assert cl.set_param('astar.connectivity', 8).successful
        r8 = cl.call(cl.plan, _request('s2')[0])
        assert r8.error_code == 0 and r8.path_length < res.path_length - 1.0
        assert cl.set_param('default_planner', 'visibility').successful
        rv = cl.call(cl.plan, _request('s2')[0])
        assert rv.planner_used == 'visibility' and rv.path_length < r8.path_length
        assert cl.set_param('clearance_mode', 'center').successful
        assert cl.set_param('clearance', 1.2).successful
        rc = cl.call(cl.plan, _request('s2')[0])
        assert rc.error_code == 0
        cen = CollisionChecker(sc.obstacles, sc.bounds, 1.2, mode='center')
        assert cen.path_free(path_from_msg(rc.path))
        assert proc.poll() is None
    finally:
        cl.close()


@pytest.mark.node
def test_fallback_and_timeout(processes, rclpy_context):
    proc = processes.start([executable('fm_planner_server', 'planner'), '--ros-args',
                            '--params-file', CONFIG, '-p', 'fallback_planner:=visibility',
                            '-p', 'greedy.max_steps:=5'], 'planner')
    cl = Client(rclpy_context)
    try:
        assert cl.plan.wait_for_service(timeout_sec=30.0), processes.log(proc)
        r = cl.call(cl.plan, _request('s1', 'greedy')[0])   # 5 steps cannot reach the goal
        assert r.error_code == 0 and r.fallback_used and r.planner_used == 'visibility'
        assert cl.set_param('fallback_planner', '').successful
        r = cl.call(cl.plan, _request('s1', 'greedy')[0])
        assert r.error_code == PlanPath.Response.ERROR_NO_VALID_PATH and not r.fallback_used
        assert cl.set_param('timeout', 0.001).successful
        assert cl.set_param('rrt.max_iterations', 10_000_000).successful
        wall = _request('s1', 'rrt')[0]
        wall.obstacles = obstacles_to_msg(
            [Box((x, 0, 0.5), (1.0, 1.0, 1.0)) for x in (-2.5, -1.5, -0.5, 0.5, 1.5, 2.5)])
        r = cl.call(cl.plan, wall)
        assert r.error_code == PlanPath.Response.ERROR_TIMEOUT, r.error_msg
        assert proc.poll() is None
    finally:
        cl.close()


@pytest.mark.node
def _start_replanner(processes, context, *params, env=None):
    """Planner process + a client with planned_path/obstacles/vehicle/pose/goal_pose I/O,
    once all of them are matched."""
    args = [executable('fm_planner_server', 'planner'), '--ros-args', '--params-file', CONFIG]
    for p in params:
        args += ['-p', p]
    proc = processes.start(args, 'planner', env=env)
    cl = Client(context)
    paths = []
    cl.node.create_subscription(Path, 'planned_path', paths.append, LATCHED)
    obs_pub = cl.node.create_publisher(ObstacleArray, 'obstacles', RELIABLE)
    pose_pub = cl.node.create_publisher(PoseStamped, 'vehicle/pose', RELIABLE)
    goal_pub = cl.node.create_publisher(PoseStamped, 'goal_pose', RELIABLE)
    assert cl.spin_until(lambda: goal_pub.get_subscription_count() > 0
                         and obs_pub.get_subscription_count() > 0
                         and pose_pub.get_subscription_count() > 0, 30.0), \
        processes.log(proc)
    return proc, cl, paths, obs_pub, pose_pub, goal_pub


def test_replanning_on_goal_and_new_obstacles(processes, rclpy_context):
    proc, cl, paths, obs_pub, pose_pub, goal_pub = _start_replanner(
        processes, rclpy_context, 'replan_min_interval:=1.5', 'default_planner:=visibility')
    try:
        start, goal = (0.0, 6.0, 0.5), (0.0, -7.0, 0.5)
        first = [Box((0.0, -1.5, 0.5), id='o1')]
        obs_pub.publish(obstacles_to_msg(first))
        vehicle = [start]   # streamed at 10 Hz like the executor's pose
        cl.node.create_timer(0.1, lambda: pose_pub.publish(point_to_pose(vehicle[0], 'map')))
        cl.spin(0.8)
        goal_pub.publish(point_to_pose(goal, 'map'))
        assert cl.spin_until(lambda: len(paths) >= 1, 15.0), processes.log(proc)
        p1 = path_from_msg(paths[-1])
        assert p1[0] == pytest.approx(start) and p1[-1] == pytest.approx(goal)
        assert CollisionChecker(first, None, 0.7).path_free(p1)

        # Obstacles that leave the path valid: no replan.
        harmless = first + [Box((-2.5, 3.0, 0.5), id='far')]
        obs_pub.publish(obstacles_to_msg(harmless))
        cl.spin(1.0)
        assert len(paths) == 1

        # A new obstacle on the path, after the vehicle moved on: replan from the vehicle.
        moved = (p1[3][0], p1[3][1], 0.5)
        vehicle[0] = moved
        cl.spin(0.5)
        blocked_at = next(p for p in p1 if p[1] < -3.0)
        blocker = Box((blocked_at[0], blocked_at[1] - 1.0, 0.5), id='new')
        now_obs = first + [blocker]
        obs_pub.publish(obstacles_to_msg(now_obs))
        assert cl.spin_until(lambda: len(paths) >= 2, 10.0), processes.log(proc)
        p2 = path_from_msg(paths[-1])
        assert p2[0] == pytest.approx(moved) and p2[-1] == pytest.approx(goal)
        assert CollisionChecker(now_obs, None, 0.7).path_free(p2)
        assert not CollisionChecker(now_obs, None, 0.7).path_free(p1)
        log = processes.log(proc)
        assert 'new obstacles invalidate the current path' in log
        assert wait_for(lambda: 'replanning' in processes.log(proc), 5.0)

        # Rate limit: another blocker right after that replan waits for the interval.
        n = len(paths)
        on_p2 = next(p for p in p2 if -1.0 > p[1] > -3.0)
        later = now_obs + [Box((on_p2[0], on_p2[1], 0.5), (0.4, 0.4, 1.0), id='later')]
        obs_pub.publish(obstacles_to_msg(later))
        cl.spin(0.7)
        assert len(paths) == n, 'replanned before replan_min_interval'
        assert cl.spin_until(lambda: len(paths) > n, 10.0), processes.log(proc)
        assert CollisionChecker(later, None, 0.7).path_free(path_from_msg(paths[-1]))
        assert 'replan deferred' in processes.log(proc)

        # ... but a blocker on the leg being flown right now is not made to wait.
        p3 = path_from_msg(paths[-1])
        vehicle[0] = p3[0]
        cl.spin(0.3)
        n = len(paths)
        leg = np.subtract(p3[1], p3[0])
        ahead = np.add(p3[0], 2.0 * leg / np.linalg.norm(leg))
        urgent = later + [Box((ahead[0], ahead[1], 0.5), (0.4, 0.4, 1.0), id='urgent')]
        obs_pub.publish(obstacles_to_msg(urgent))
        t0 = time.monotonic()
        assert cl.spin_until(lambda: len(paths) > n, 10.0), processes.log(proc)
        assert time.monotonic() - t0 < 1.2  # well inside replan_min_interval (1.5 s)
        assert CollisionChecker(urgent, None, 0.7).path_free(path_from_msg(paths[-1]))

        # The service still answers while the replanner is active.
        r = cl.call(cl.plan, _request('s1')[0])
        assert r.error_code == 0
        assert proc.poll() is None
    finally:
        cl.close()


def test_obstacle_acks_name_the_newest_path_for_a_lockstep_simulator(processes,
                                                                    rclpy_context):
    """``planner/obstacles_seen``: every obstacle set is acked once dealt with, and the
    ack's mark names the stamp of the newest path published, so a lockstep simulator
    waits for the executor to take a replan even before the path has reached the
    simulator's own subscription."""
    from builtin_interfaces.msg import Time
    from std_msgs.msg import Header
    from fm_planner_ros.conversions import stamp_ns
    from fm_planner_ros.lockstep import parse_path_mark
    proc, cl, paths, obs_pub, pose_pub, goal_pub = _start_replanner(
        processes, rclpy_context, 'replan_min_interval:=0.0', 'default_planner:=visibility')
    acks = []
    sub = cl.node.create_subscription(Header, 'planner/obstacles_seen', acks.append,
                                      RELIABLE)
    try:
        assert cl.spin_until(lambda: sub.get_publisher_count() > 0, 30.0)
        start, goal = (0.0, 6.0, 0.5), (0.0, -7.0, 0.5)
        first = [Box((0.0, -1.5, 0.5), id='o1')]
        # Stamped as a camera's frames are (an ack answers for its stamp and earlier).
        obs_pub.publish(obstacles_to_msg(first, stamp=Time(sec=1)))
        cl.node.create_timer(0.1, lambda: pose_pub.publish(point_to_pose(start, 'map')))
        assert cl.spin_until(lambda: len(acks) >= 1, 10.0), processes.log(proc)
        assert acks[-1].frame_id == ''                  # no path published yet
        goal_pub.publish(point_to_pose(goal, 'map'))
        assert cl.spin_until(lambda: len(paths) >= 1, 15.0), processes.log(proc)
        p1 = path_from_msg(paths[-1])
        blocked_at = next(p for p in p1 if p[1] < -3.0)
        blocked = first + [Box((blocked_at[0], blocked_at[1], 0.5), id='new')]
        n = len(acks)
        obs_pub.publish(obstacles_to_msg(blocked, stamp=Time(sec=2)))
        assert cl.spin_until(lambda: len(acks) > n and len(paths) >= 2, 10.0), \
            processes.log(proc)
        # The ack of the set that made the replan names the replan's path.
        assert parse_path_mark(acks[-1].frame_id) == stamp_ns(paths[-1].header.stamp)
        assert stamp_ns(paths[-1].header.stamp) > 0
    finally:
        cl.close()


def test_replanning_with_late_obstacles(processes, rclpy_context):
    """Detection jitter does not trigger replans; a vehicle already inside the margin of a
    late-seen obstacle backs out to full clearance first (escape), or, with escapes off,
    gets a path with the clearance it still has, never below the floor; below it, the
    planner publishes an empty path (the executor holds)."""
    proc, cl, paths, obs_pub, pose_pub, goal_pub = _start_replanner(
        processes, rclpy_context, 'replan_min_interval:=0.0', 'default_planner:=visibility')
    try:
        start, goal = (0.0, 6.0, 0.5), (0.0, -7.0, 0.5)
        first = [Box((0.0, 0.0, 0.5), id='o1')]
        obs_pub.publish(obstacles_to_msg(first))
        vehicle = [start]
        cl.node.create_timer(0.1, lambda: pose_pub.publish(point_to_pose(vehicle[0], 'map')))
        cl.spin(0.8)
        goal_pub.publish(point_to_pose(goal, 'map'))
        assert cl.spin_until(lambda: len(paths) >= 1, 15.0), processes.log(proc)
        p1 = path_from_msg(paths[-1])

        # The same box seen 5 cm larger: the path now passes ~0.65 m from it, inside the
        # 0.1 m replan tolerance -> no replan.
        jitter = [Box((0.0, 0.0, 0.5), (1.1, 1.1, 1.0), id='o1')]
        obs_pub.publish(obstacles_to_msg(jitter))
        cl.spin(1.0)
        assert len(paths) == 1, 'replanned on detection jitter'

        # A box seen late, straight ahead: its face 0.5 m in front of the vehicle
        # (inside the 0.7 m clearance), blocking the path -> escape, then a new path.
        vehicle[0] = (p1[2][0], p1[2][1], 0.5)
        cl.spin(0.5)
        d = np.subtract(p1[4][:2], p1[2][:2])
        d = d / np.linalg.norm(d)
        ahead = (vehicle[0][0] + 1.0 * d[0], vehicle[0][1] + 1.0 * d[1], 0.5)
        late = jitter + [Box(ahead, (1.0, 1.0, 1.0), id='late')]
        have = CollisionChecker(late, None, 0.0).point_clearance(vehicle[0])
        assert 0.4 < have < 0.7
        obs_pub.publish(obstacles_to_msg(late))
        assert cl.spin_until(lambda: len(paths) >= 2, 10.0), processes.log(proc)
        p2 = path_from_msg(paths[-1])
        assert p2[0] == pytest.approx(vehicle[0])
        bare = CollisionChecker(late, None, 0.0)
        assert bare.segment_clearance(p2[0], p2[1]) >= have - 0.011  # never closer
        assert CollisionChecker(late, None, 0.7).path_free(p2[1:])   # then full clearance
        assert p2[-1] == pytest.approx(goal)
        assert wait_for(lambda: 'escaping' in processes.log(proc), 5.0)
        # Flying the escape leg does not re-trigger replans (the leg moves away).
        n = len(paths)
        vehicle[0] = tuple(np.add(p2[0], 0.5 * np.subtract(p2[1], p2[0])))
        obs_pub.publish(obstacles_to_msg(late))
        cl.spin(1.0)
        assert len(paths) == n, 'replanned while escaping'

        # Escapes off: plan with the clearance the vehicle still has.
        assert cl.set_param('escape_distance', 0.0).successful
        vehicle[0] = p2[0]
        cl.spin(0.5)
        n = len(paths)
        goal_pub.publish(point_to_pose(goal, 'map'))  # the escape path is fine: ask again
        assert cl.spin_until(lambda: len(paths) > n, 10.0), processes.log(proc)
        p3 = path_from_msg(paths[-1])
        assert p3[0] == pytest.approx(vehicle[0])
        assert CollisionChecker(late, None, 0.35).path_free(p3)
        assert wait_for(lambda: 'replanning with clearance' in processes.log(proc), 5.0)

        # Closer than min_replan_clearance (0.35 m): the replan fails and the planner
        # publishes an empty path, so the executor holds instead of flying on.
        n = len(paths)
        vehicle[0] = (p3[1][0], p3[1][1], 0.5)
        cl.spin(0.5)
        close = late + [Box((vehicle[0][0] + 0.7 * d[0], vehicle[0][1] + 0.7 * d[1], 0.5),
                            id='close')]
        obs_pub.publish(obstacles_to_msg(close))
        assert wait_for(lambda: 'START_IN_COLLISION' in processes.log(proc), 10.0)
        assert cl.spin_until(lambda: len(paths) > n, 10.0), processes.log(proc)
        assert len(paths[-1].poses) == 0
        assert 'the vehicle holds' in processes.log(proc)
        assert proc.poll() is None
    finally:
        cl.close()


def test_goal_before_first_vehicle_pose_is_kept(processes, rclpy_context):
    """Nodes start together: a goal that arrives before any vehicle pose is planned as
    soon as the first pose arrives, not dropped."""
    proc = processes.start([executable('fm_planner_server', 'planner'), '--ros-args',
                            '--params-file', CONFIG, '-p', 'default_planner:=visibility'],
                           'planner')
    cl = Client(rclpy_context)
    try:
        paths = []
        cl.node.create_subscription(Path, 'planned_path', paths.append, LATCHED)
        pose_pub = cl.node.create_publisher(PoseStamped, 'vehicle/pose', RELIABLE)
        goal_pub = cl.node.create_publisher(PoseStamped, 'goal_pose', RELIABLE)
        assert cl.spin_until(lambda: goal_pub.get_subscription_count() > 0
                             and pose_pub.get_subscription_count() > 0, 30.0), \
            processes.log(proc)
        goal_pub.publish(point_to_pose((0.0, -7.0, 0.5), 'map'))
        assert wait_for(lambda: 'no vehicle/pose received yet' in processes.log(proc), 10.0)
        cl.spin(0.5)
        assert not paths
        pose_pub.publish(point_to_pose((0.0, 6.0, 0.5), 'map'))
        assert cl.spin_until(lambda: len(paths) >= 1, 10.0), processes.log(proc)
        p = path_from_msg(paths[-1])
        assert p[0] == pytest.approx((0.0, 6.0, 0.5)) and p[-1] == pytest.approx((0.0, -7.0, 0.5))
    finally:
        cl.close()


def _slow_query(processes, context, delay: float):
    """A planner whose visibility backend answers after ``delay`` [s], and one plan_path
    call sent to it, once the planner says it is busy: (process, client, call future)."""
    proc = processes.start([executable('fm_planner_server', 'planner'), '--ros-args',
                            '--params-file', CONFIG, '-p', 'default_planner:=visibility',
                            '-p', f'visibility.delay:={delay}', '-p', 'timeout:=120.0'],
                           'planner')
    cl = Client(context)
    assert cl.plan.wait_for_service(timeout_sec=30.0), processes.log(proc)
    from std_msgs.msg import Bool
    busy = []
    cl.node.create_subscription(Bool, 'planner/busy', lambda m: busy.append(m.data), LATCHED)
    future = cl.plan.call_async(_request('s1')[0])
    assert cl.spin_until(lambda: busy and busy[-1], 30.0), processes.log(proc)
    return proc, cl, future


@pytest.mark.node
def test_stopping_while_a_query_runs_exits_cleanly(processes, rclpy_context):
    """SIGINT while a backend is still planning (a mission that ended mid-plan): the node
    stops with status 0 and says it left the query behind (before, the interpreter's
    finalisation stopped a torch query mid-call: SIGABRT in 6 safety missions)."""
    proc, cl, future = _slow_query(processes, rclpy_context, 60.0)
    try:
        assert not future.done()
        log = FsPath(processes.log_dir) / 'planner.log'
        assert processes.stop(proc, timeout=20.0) == 0, processes.log(proc)
        assert 'busy threads left behind' in log.read_text(errors='replace')
    finally:
        cl.close()


@pytest.mark.node
def test_node_stays_responsive_while_a_service_query_plans(processes, rclpy_context):
    """The node spins single-threaded and the service awaits the core's answer: while a
    slow query plans, the node still answers (a parameter change here), and the query's
    answer arrives afterwards. A blocking service callback would hold the parameter call
    until the plan ended."""
    proc, cl, slow = _slow_query(processes, rclpy_context, 10.0)
    try:
        # Answered while the query sleeps its 10 s: the node is not stuck in the service.
        assert cl.set_param('replan_min_interval', 2.0).successful
        assert not slow.done(), 'the slow query should still be planning'
        assert cl.spin_until(slow.done, 60.0), processes.log(proc)
        r = slow.result()
        assert r.error_code == 0 and r.planner_used == 'visibility', r.error_msg
        assert proc.poll() is None
    finally:
        cl.close()


@pytest.mark.node
@pytest.mark.parametrize('executor', ['default', 'events'])
def test_reset_gives_the_next_trial_a_planner_without_the_last_trials_path(
        processes, rclpy_context, executor):
    """``~/reset`` (a benchmark keeps one planner per worker): the next trial's executor,
    a late joiner of the latched ``planned_path``, must never get the last trial's path,
    or it would fly it in the next scenario. On rclpy's EventsExecutor too (lockstep
    missions: the services then wait for the core instead of awaiting it)."""
    from std_srvs.srv import Trigger
    from fm_planner_ros.node import EXECUTOR_ENV
    proc, cl, paths, obs_pub, pose_pub, goal_pub = _start_replanner(
        processes, rclpy_context, 'default_planner:=visibility',
        env={EXECUTOR_ENV: 'events'} if executor == 'events' else None)
    try:
        goal = point_to_pose((0.0, -7.0, 0.5), 'map')

        def plan_from(start, got):
            for _ in range(5):      # a goal sent before the planner's reader matched is lost
                # So is a pose (best effort): both again each time.
                pose_pub.publish(point_to_pose(start, 'map'))
                goal_pub.publish(goal)
                if cl.spin_until(lambda: got, 3.0):
                    return path_from_msg(got[0])
            raise AssertionError(processes.log(proc))

        obs_pub.publish(obstacles_to_msg([Box((0.0, -1.5, 0.5), id='o1')]))
        assert plan_from((0.0, 6.0, 0.5), paths)[0] == pytest.approx((0.0, 6.0, 0.5))
        reset = cl.node.create_client(Trigger, 'planner/reset')
        r = cl.call(reset, Trigger.Request(), resend_after=3.0)
        assert r.success and 'cleared' in r.message, r.message
        late = []
        sub = cl.node.create_subscription(Path, 'planned_path', late.append, LATCHED)
        assert cl.spin_until(lambda: sub.get_publisher_count() > 0, 15.0)
        # Matched: a latched sample would come now (within milliseconds); none may.
        assert not cl.spin_until(lambda: late, 2.0), 'the last trial\'s path was latched'
        # The first path the late joiner gets is the new trial's, from the new start (a
        # reset planner plans a goal only once it has the new trial's obstacles).
        obs_pub.publish(obstacles_to_msg([Box((0.0, -1.5, 0.5), id='o1')]))
        assert plan_from((1.0, 6.0, 0.5), late)[0] == pytest.approx((1.0, 6.0, 0.5))
        assert proc.poll() is None
    finally:
        cl.close()
