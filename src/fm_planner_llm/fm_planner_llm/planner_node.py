"""The planner node (``ros2 run fm_planner_llm planner``).

Serves ``plan_path`` (fm_planner_msgs/srv/PlanPath) with every backend of
:data:`fm_planner_core.planning.PLANNER_REGISTRY` that the ``planners`` parameter
enables, and replans on its own:

* ``goal_pose`` (PoseStamped, RViz's "2D Goal Pose"): plan from the latest
  ``vehicle/pose`` with the latest ``obstacles`` and publish ``planned_path``.
* ``obstacles`` (ObstacleArray): kept for ``use_latest_obstacles``; when a new set
  makes the rest of the current path (from the vehicle onwards) invalid, replan, at
  most once per ``replan_min_interval`` [s] (a deferred replan runs when the
  interval has passed), publish the new path and log why.

Topics (relative names): in ``obstacles`` (reliable), ``goal_pose``, ``vehicle/pose``
(best effort, matches sensor-data publishers); out ``planned_path`` (nav_msgs/Path,
transient-local + reliable + depth 1, every successful plan of the service and of the
replanner). The service runs in its own mutually exclusive callback group, the
replanner (goal, obstacles, retry timer) in another, so neither blocks the other; the
executor is multi-threaded. All planning goes through
:func:`fm_planner_core.planning.run_planner` (validation, deadline, final collision
check, fallback); this file only adapts messages and parameters.
"""

from __future__ import annotations

import dataclasses
import math
import threading
import time
from dataclasses import dataclass
from typing import Any

import rclpy
from fm_planner_core.escape import escape_point
from fm_planner_core.geometry import Bounds, Box, CollisionChecker, path_length
from fm_planner_core.planning import (PLANNER_REGISTRY, ErrorCode, Planner, PlanningError,
                                      PlanningProblem, PlanResult, create_planner,
                                      run_planner)
from fm_planner_msgs.msg import ObstacleArray
from fm_planner_msgs.srv import PlanPath
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from rcl_interfaces.msg import (FloatingPointRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)

from .backend_params import BACKEND_PARAMS
from .conversions import (ConversionError, check_frame, obstacles_from_msg, path_to_msg,
                          pose_to_point)

CLASSICAL = ['astar', 'rrt', 'greedy', 'visibility']
MODES = ('surface', 'center')


#: A path blocked within this distance [m] ahead of the vehicle is replanned without
#: waiting for replan_min_interval, but at most every URGENT_REPLAN_INTERVAL [s].
URGENT_REPLAN_DISTANCE = 2.5
URGENT_REPLAN_INTERVAL = 0.2


@dataclass(frozen=True)
class Config:
    """Validated node configuration (a snapshot; replaced whole on parameter changes)."""

    default_planner: str
    fallback_planner: str
    planners: tuple[str, ...]
    clearance: float
    clearance_mode: str
    interpolation_step: float
    timeout: float
    bounds: Bounds
    frame_id: str
    replan_on_obstacles: bool
    replan_min_interval: float
    goal_tolerance: float
    plan_at_goal_altitude: bool = True
    replan_tolerance: float = 0.1
    min_replan_clearance: float = 0.35
    escape_distance: float = 2.0

    @classmethod
    def from_values(cls, v: dict[str, Any]) -> 'Config':
        """Build and validate; ValueError with a readable reason on bad values."""
        planners = tuple(str(p) for p in v['planners'])
        unknown = [p for p in planners if p not in PLANNER_REGISTRY]
        if unknown:
            raise ValueError(f'planners: unknown id(s) {unknown}; known: '
                             f'{sorted(PLANNER_REGISTRY)}')
        if not planners:
            raise ValueError('planners: enable at least one backend')
        if v['default_planner'] not in planners:
            raise ValueError(f'default_planner {v["default_planner"]!r} is not in planners '
                             f'{list(planners)}')
        fb = str(v['fallback_planner'])
        if fb and fb not in planners:
            raise ValueError(f'fallback_planner {fb!r} is not in planners {list(planners)}')
        if v['clearance_mode'] not in MODES:
            raise ValueError(f'clearance_mode must be one of {MODES}, got '
                             f'{v["clearance_mode"]!r}')
        for key in ('clearance', 'interpolation_step', 'timeout', 'replan_min_interval',
                    'goal_tolerance'):
            if not math.isfinite(float(v[key])):
                raise ValueError(f'{key} must be finite')
        if float(v['interpolation_step']) <= 0 or float(v['timeout']) <= 0:
            raise ValueError('interpolation_step and timeout must be > 0')
        if float(v['clearance']) < 0 or float(v['replan_min_interval']) < 0:
            raise ValueError('clearance and replan_min_interval must be >= 0')
        ranges = []
        for axis in 'xyz':
            r = [float(a) for a in v[f'bounds.{axis}']]
            if len(r) != 2 or not all(math.isfinite(a) for a in r) or r[0] > r[1]:
                raise ValueError(f'bounds.{axis} must be [min, max] with min <= max, got {r}')
            ranges += r
        if ranges[0] == ranges[1] or ranges[2] == ranges[3]:
            raise ValueError('bounds.x and bounds.y must not be empty')
        return cls(str(v['default_planner']), fb, planners, float(v['clearance']),
                   str(v['clearance_mode']), float(v['interpolation_step']),
                   float(v['timeout']), Bounds(*ranges), str(v['frame_id']),
                   bool(v['replan_on_obstacles']), float(v['replan_min_interval']),
                   float(v['goal_tolerance']), bool(v['plan_at_goal_altitude']),
                   float(v['replan_tolerance']), float(v['min_replan_clearance']),
                   float(v['escape_distance']))

    def problem(self, start, goal, obstacles) -> PlanningProblem:
        return PlanningProblem(start, goal, tuple(obstacles), self.bounds, self.clearance,
                               self.clearance_mode, self.interpolation_step)


def _range(lo: float, hi: float) -> list[FloatingPointRange]:
    return [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]


#: name -> (default, descriptor) of the node's own parameters.
NODE_PARAMS: dict[str, tuple[Any, ParameterDescriptor]] = {
    'default_planner': ('astar', ParameterDescriptor(
        description='backend used when a request leaves planner_id empty and for goal_pose')),
    'fallback_planner': ('', ParameterDescriptor(
        description="backend tried when the chosen one fails ('' = none)")),
    'planners': (CLASSICAL, ParameterDescriptor(
        description='enabled backend ids (from PLANNER_REGISTRY); others are refused')),
    'clearance': (0.7, ParameterDescriptor(
        description='required distance [m] from obstacle surfaces (surface mode) or '
                    'centres (center mode) to the vehicle centre, vehicle radius included',
        floating_point_range=_range(0.0, 5.0))),
    'clearance_mode': ('surface', ParameterDescriptor(
        description="'surface' (from box faces, default) or 'center' (paper rule)")),
    'interpolation_step': (0.5, ParameterDescriptor(
        description='spacing of the refined path [m] (paper: 0.5)',
        floating_point_range=_range(0.01, 5.0))),
    'timeout': (10.0, ParameterDescriptor(
        description='planning deadline per request [s] (the fallback gets its own)',
        floating_point_range=_range(0.001, 600.0))),
    'bounds.x': ([-3.0, 3.0], ParameterDescriptor(description='workspace x range [m]')),
    'bounds.y': ([-8.0, 8.0], ParameterDescriptor(description='workspace y range [m]')),
    'bounds.z': ([0.0, 3.0], ParameterDescriptor(description='workspace z range [m]')),
    'frame_id': ('map', ParameterDescriptor(
        description='planning frame; requests and obstacles must be in it (or empty)',
        read_only=True)),
    'replan_on_obstacles': (True, ParameterDescriptor(
        description='replan the current goal when new obstacles invalidate its path')),
    'replan_min_interval': (1.0, ParameterDescriptor(
        description='minimum time between two replans [s]',
        floating_point_range=_range(0.0, 60.0))),
    'goal_tolerance': (0.3, ParameterDescriptor(
        description='distance to the goal [m] below which the goal counts as reached '
                    '(stops replanning)', floating_point_range=_range(0.0, 10.0))),
    'replan_tolerance': (0.1, ParameterDescriptor(
        description='new obstacles invalidate the current path only when it passes closer '
                    'than clearance - replan_tolerance [m] (detection jitter of a few cm '
                    'must not trigger endless replans)', floating_point_range=_range(0.0, 2.0))),
    'min_replan_clearance': (0.35, ParameterDescriptor(
        description='a replan whose start (the vehicle) is already inside the clearance zone '
                    'of a newly seen obstacle plans with the clearance it still has, down to '
                    'this [m]; below it the replan fails', floating_point_range=_range(0.0, 5.0))),
    'escape_distance': (2.0, ParameterDescriptor(
        description='a vehicle inside the clearance zone of a newly seen obstacle first backs '
                    'out along the shortest heading that restores the clearance without '
                    'getting closer, at most this far [m] (0 = never), then replans from '
                    'there', floating_point_range=_range(0.0, 10.0))),
    'preload_backends': (True, ParameterDescriptor(
        description='create the default and fallback backends at start-up (model loading '
                    'takes seconds: not on the first query)', read_only=True)),
    'plan_at_goal_altitude': (True, ParameterDescriptor(
        description='goal_pose/replans: plan from the vehicle x, y at the goal altitude '
                    '(the paper flies at a fixed altitude; the executor climbs there first)')),
}


class PlannerNode(Node):
    """Adapter between ROS and :func:`run_planner`; see the module docstring."""

    def __init__(self, **kwargs):
        super().__init__('planner', **kwargs)
        for name, (default, desc) in NODE_PARAMS.items():
            self.declare_parameter(name, default, desc)
        for pid, params in BACKEND_PARAMS.items():
            for name, (default, desc) in params.items():
                self.declare_parameter(f'{pid}.{name}', default, desc)
        # Invalid start-up values are fatal (the params file is wrong).
        self.config = Config.from_values(self._values())
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self._lock = threading.Lock()            # config, obstacles, pose, cache, path
        self._backends: dict[str, Planner] = {}
        self._backend_locks: dict[str, threading.Lock] = {}
        self._latest_obstacles: list[Box] | None = None
        self._vehicle: tuple[float, float, float] | None = None
        self._goal: tuple[float, float, float] | None = None
        self._current_path: list[tuple[float, float, float]] = []
        self._last_replan = -math.inf
        self._replan_pending = ''                # reason of a deferred replan
        self._holding = False                    # an empty path was published (hold)
        self._goal_waiting: PoseStamped | None = None   # goal received before any pose

        # Load models before any subscription exists: a goal that arrives while torch
        # is still importing would otherwise wait unseen in a queue.
        c = self.config
        if self.get_parameter('preload_backends').value:
            for pid in dict.fromkeys(filter(None, (c.default_planner, c.fallback_planner))):
                try:
                    self._backend(pid, c)
                except PlanningError as exc:  # reported again on every query that needs it
                    self.get_logger().error(f'backend {pid!r} unavailable: {exc.message}')

        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             history=HistoryPolicy.KEEP_LAST)
        reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.VOLATILE,
                              history=HistoryPolicy.KEEP_LAST)
        self._service_group = MutuallyExclusiveCallbackGroup()
        self._replan_group = MutuallyExclusiveCallbackGroup()
        self._state_group = ReentrantCallbackGroup()
        self.path_pub = self.create_publisher(Path, 'planned_path', latched)
        self.srv = self.create_service(PlanPath, 'plan_path', self._on_plan_path,
                                       callback_group=self._service_group)
        self.create_subscription(ObstacleArray, 'obstacles', self._on_obstacles, reliable,
                                 callback_group=self._replan_group)
        self.create_subscription(PoseStamped, 'goal_pose', self._on_goal, reliable,
                                 callback_group=self._replan_group)
        self.create_subscription(PoseStamped, 'vehicle/pose', self._on_vehicle_pose,
                                 qos_profile_sensor_data, callback_group=self._state_group)
        self._retry_timer = self.create_timer(0.1, self._on_retry_timer,
                                              callback_group=self._replan_group)
        c = self.config
        self.get_logger().info(
            f'planner ready: default {c.default_planner!r}, enabled {list(c.planners)}, '
            f'fallback {c.fallback_planner or "none"}, clearance {c.clearance:.2f} m '
            f'({c.clearance_mode}), step {c.interpolation_step:.2f} m, timeout '
            f'{c.timeout:.1f} s, frame {c.frame_id!r}')

    # -- parameters ----------------------------------------------------------------
    def _values(self, overrides: dict[str, Any] | None = None) -> dict[str, Any]:
        v = {name: self.get_parameter(name).value for name in NODE_PARAMS}
        v.update(overrides or {})
        return v

    def _on_set_parameters(self, params) -> SetParametersResult:
        node_changes = {p.name: p.value for p in params if p.name in NODE_PARAMS}
        try:
            new = Config.from_values(self._values(node_changes))
        except (ValueError, TypeError, KeyError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        for p in params:
            pid, _, name = p.name.partition('.')
            if pid in BACKEND_PARAMS and name in BACKEND_PARAMS[pid]:
                if pid == 'astar' and name == 'connectivity' and p.value not in (4, 8):
                    return SetParametersResult(successful=False,
                                               reason='astar.connectivity must be 4 or 8')
        with self._lock:
            self.config = new
            # Backends rebuild lazily with their new parameters.
            for p in params:
                pid = p.name.partition('.')[0]
                self._backends.pop(pid, None)
        return SetParametersResult(successful=True)

    def _backend_kwargs(self, pid: str) -> dict[str, Any]:
        return {name: self.get_parameter(f'{pid}.{name}').value
                for name in BACKEND_PARAMS.get(pid, {})}

    def _backend(self, pid: str, config: Config) -> Planner:
        """The cached backend ``pid`` (created on first use); PlanningError if refused."""
        if pid not in PLANNER_REGISTRY:
            raise PlanningError(ErrorCode.UNKNOWN_PLANNER,
                                f'unknown planner {pid!r}; enabled: {list(config.planners)}')
        if pid not in config.planners:
            raise PlanningError(ErrorCode.UNKNOWN_PLANNER,
                                f'planner {pid!r} is not enabled; enabled: '
                                f'{list(config.planners)}')
        with self._lock:
            backend = self._backends.get(pid)
            kwargs = self._backend_kwargs(pid) if backend is None else None
        if backend is None:
            backend = create_planner(pid, **kwargs)   # may be slow (models): unlocked
            with self._lock:
                backend = self._backends.setdefault(pid, backend)
                self._backend_locks.setdefault(pid, threading.Lock())
        return backend

    # -- planning (shared by the service and the replanner) -------------------------
    def _plan(self, start, goal, obstacles, planner_id: str, config: Config,
              why: str) -> PlanResult:
        """Run one query; never raises; logs one line."""
        pid = planner_id or config.default_planner
        t0 = time.monotonic()
        try:
            planner = self._backend(pid, config)
            fb_id = config.fallback_planner if config.fallback_planner != pid else ''
            fallback = self._backend(fb_id, config) if fb_id else None
            problem = config.problem(start, goal, obstacles)
            # One query at a time per backend (service and replanner may share one).
            locks = [self._backend_locks[i] for i in dict.fromkeys(filter(None, (pid, fb_id)))]
            for lk in locks:
                lk.acquire()
            try:
                res = run_planner(planner, problem, config.timeout, fallback,
                                  on_log=self.get_logger().warning)
            finally:
                for lk in reversed(locks):
                    lk.release()
        except PlanningError as exc:
            res = PlanResult(error=exc.code, message=exc.message, planner_id=pid,
                             planning_time=time.monotonic() - t0)
        except Exception as exc:  # noqa: BLE001 - the node must stay up
            res = PlanResult(error=ErrorCode.NO_VALID_PATH, planner_id=pid,
                             message=f'internal error: {type(exc).__name__}: {exc}',
                             planning_time=time.monotonic() - t0)
        line = (f'{why}: planner={res.planner_id or pid} code={res.error.name} '
                f'length={res.length:.2f} m time={res.planning_time:.3f} s'
                f'{" fallback" if res.fallback_used else ""}')
        # (rclpy loggers fix the severity per call site: one call site per level)
        if res.ok:
            self.get_logger().info(line)
        else:
            self.get_logger().warning(f'{line} ({res.message})')
        return res

    def _publish(self, res: PlanResult, config: Config) -> Path:
        msg = path_to_msg(res.path, config.frame_id, self.get_clock().now().to_msg())
        self.path_pub.publish(msg)
        return msg

    # -- service -----------------------------------------------------------------------
    def _on_plan_path(self, request: PlanPath.Request, response: PlanPath.Response):
        try:
            return self._answer(request, response)
        except Exception as exc:  # noqa: BLE001 - answer, never drop the request
            self.get_logger().error(f'plan_path failed internally: {type(exc).__name__}: {exc}')
            response.error_code = int(ErrorCode.NO_VALID_PATH)
            response.error_msg = f'internal error: {type(exc).__name__}: {exc}'
            response.path = Path()
            response.path.header.frame_id = self.config.frame_id
            return response

    def _answer(self, request: PlanPath.Request, response: PlanPath.Response):
        with self._lock:
            config = self.config
            latest = self._latest_obstacles
        stamp = self.get_clock().now().to_msg()
        try:
            check_frame(request.start.header.frame_id, config.frame_id, 'start')
            check_frame(request.goal.header.frame_id, config.frame_id, 'goal')
            if request.use_latest_obstacles:
                if latest is None:
                    raise ConversionError('use_latest_obstacles is set but nothing has been '
                                          'received on obstacles yet')
                obstacles = latest
            else:
                obstacles = obstacles_from_msg(request.obstacles, config.frame_id)
        except ConversionError as exc:
            res = PlanResult(error=ErrorCode.INVALID_REQUEST, message=str(exc),
                             planner_id=request.planner_id or config.default_planner)
            self.get_logger().warning(f'plan_path: planner={res.planner_id} '
                                      f'code=INVALID_REQUEST ({exc})')
        else:
            res = self._plan(pose_to_point(request.start), pose_to_point(request.goal),
                             obstacles, request.planner_id, config, 'plan_path')
        response.error_code = int(res.error)
        response.error_msg = res.message
        response.planner_used = res.planner_id
        response.fallback_used = bool(res.fallback_used)
        response.planning_time = float(res.planning_time)
        response.raw_output = res.raw_output
        response.waypoints = path_to_msg(res.waypoints, config.frame_id, stamp)
        if res.ok:
            response.path = self._publish(res, config)
            response.path_length = float(res.length)
        else:
            response.path = path_to_msg([], config.frame_id, stamp)
            response.path_length = 0.0
        return response

    # -- replanning --------------------------------------------------------------------
    def _on_vehicle_pose(self, msg: PoseStamped):
        p = pose_to_point(msg)
        if all(math.isfinite(v) for v in p) and msg.header.frame_id in ('', self.config.frame_id):
            with self._lock:
                self._vehicle = p

    def _on_goal(self, msg: PoseStamped):
        self._guarded('goal_pose', self._handle_goal, msg)

    def _guarded(self, what: str, fn, *args) -> None:
        """Run a replanner callback; log (not raise) unexpected errors so the node stays up."""
        try:
            fn(*args)
        except Exception as exc:  # noqa: BLE001
            self.get_logger().error(f'{what} handler failed: {type(exc).__name__}: {exc}')

    def _handle_goal(self, msg: PoseStamped):
        with self._lock:
            config = self.config
            vehicle = self._vehicle
            obstacles = self._latest_obstacles
        goal = pose_to_point(msg)
        try:
            check_frame(msg.header.frame_id, config.frame_id, 'goal_pose')
        except ConversionError as exc:
            self.get_logger().error(f'goal_pose ignored: {exc}')
            return
        if vehicle is None:
            # Nodes start together: keep the goal and plan on the first vehicle pose
            # (the replan timer picks it up) instead of dropping it.
            self.get_logger().warning('goal_pose: no vehicle/pose received yet; planning '
                                      'as soon as one arrives')
            with self._lock:
                self._goal_waiting = msg
            return
        if obstacles is None:
            self.get_logger().warning('goal_pose: no obstacles received yet; planning in '
                                      'an empty map')
            obstacles = []
        with self._lock:
            self._goal = goal
            self._current_path = []
            self._replan_pending = ''
        self._replan(vehicle, goal, obstacles, config, 'goal_pose')

    def _replan(self, start, goal, obstacles, config: Config, why: str) -> None:
        if config.plan_at_goal_altitude:
            # A vehicle still on the ground would otherwise get a path that starts at
            # z = 0 and "takes off" along the way, skimming the floor into obstacles.
            start = (start[0], start[1], goal[2])
        res = self._plan(start, goal, obstacles, '', config, why)
        if res.error == ErrorCode.START_IN_COLLISION:
            # The vehicle is already inside the margin of an obstacle seen late: back out
            # to full clearance first; failing that, plan with the clearance it still
            # has (never below min_replan_clearance) rather than leave it on a path that
            # is known to be worse.
            res = self._plan_escape(start, goal, obstacles, config, res)
        if res.error == ErrorCode.START_IN_COLLISION:
            have = CollisionChecker(obstacles, config.bounds, 0.0,
                                    config.clearance_mode).point_clearance(start) - 0.02
            if have >= config.min_replan_clearance:
                reduced = dataclasses.replace(config, clearance=min(config.clearance, have))
                self.get_logger().warning(
                    f'{why}: vehicle is {have + 0.02:.2f} m from the nearest obstacle; '
                    f'replanning with clearance {reduced.clearance:.2f} m')
                res = self._plan(start, goal, obstacles, '', reduced, 'replan (reduced)')
        hold = False
        with self._lock:
            self._last_replan = time.monotonic()
            if res.ok:
                self._current_path = list(res.path)
                self._holding = False
            elif why == 'replan':
                # Keep trying (the retry timer, every replan_min_interval): the obstacle
                # estimate may improve, or the operator may move the goal.
                self._current_path = []
                self._replan_pending = f'retry after a failed replan ({res.error.name})'
                hold, self._holding = not self._holding, True
        if res.ok:
            self._publish(res, config)
        elif hold:
            # The path being flown is known to be unsafe and there is no new one: an
            # empty path makes the executor hold where it is (never fly on blindly).
            self.get_logger().error(f'replan failed ({res.error.name}: {res.message}); '
                                    'publishing an empty path: the vehicle holds')
            self.path_pub.publish(path_to_msg([], config.frame_id,
                                              self.get_clock().now().to_msg()))

    def _plan_escape(self, start, goal, obstacles, config: Config,
                     failed: PlanResult) -> PlanResult:
        """Back out of the margin along the shortest free heading, then plan from there."""
        if config.escape_distance <= 0.0:
            return failed
        esc = escape_point(start, obstacles, config.clearance, config.bounds,
                           config.clearance_mode, goal, max_distance=config.escape_distance)
        if esc is None or tuple(esc) == tuple(start):
            return failed
        self.get_logger().warning(
            f'vehicle inside the clearance margin: escaping {math.dist(start, esc):.2f} m '
            f'to ({esc[0]:.2f}, {esc[1]:.2f}, {esc[2]:.2f}) before the new path')
        res = self._plan(esc, goal, obstacles, '', config, 'replan (escape)')
        if not res.ok:
            return failed
        return dataclasses.replace(res, path=[tuple(start)] + list(res.path),
                                   waypoints=[tuple(start)] + list(res.waypoints),
                                   info={**res.info, 'escape': tuple(esc)})

    def _on_obstacles(self, msg: ObstacleArray):
        self._guarded('obstacles', self._handle_obstacles, msg)

    def _handle_obstacles(self, msg: ObstacleArray):
        try:
            boxes = obstacles_from_msg(msg, self.config.frame_id)
        except ConversionError as exc:
            self.get_logger().error(f'obstacles ignored: {exc}')
            return
        with self._lock:
            self._latest_obstacles = boxes
            config, goal = self.config, self._goal
            path, vehicle = list(self._current_path), self._vehicle
        if not (config.replan_on_obstacles and goal is not None and path and vehicle):
            return
        if math.dist(vehicle, goal) <= config.goal_tolerance:
            with self._lock:
                self._goal = None                  # arrived: stop watching this goal
            return
        k = _closest_segment(path, vehicle)
        violation = self._remaining_violation(path[k + 1:], vehicle, boxes, config)
        if violation is None:
            return
        reason = f'new obstacles invalidate the current path ({violation})'
        # Close ahead, waiting out replan_min_interval means flying on towards the
        # obstacle: replan at once.
        ahead = path_length([tuple(vehicle)] + list(path[k + 1:k + 1 + violation.segment]))
        self._request_replan(reason, urgent=ahead <= URGENT_REPLAN_DISTANCE)

    @staticmethod
    def _remaining_violation(rest, vehicle, boxes, config: Config):
        """First violation of the polyline vehicle -> ``rest`` (the path still ahead; None
        when it is clear)."""
        clearance = max(0.0, config.clearance - config.replan_tolerance)
        checker = CollisionChecker(boxes, config.bounds, clearance, config.clearance_mode)
        rest = list(rest)
        have = CollisionChecker(boxes, config.bounds, 0.0,
                                config.clearance_mode).point_clearance(vehicle)
        if have < clearance and rest:
            # Inside the margin (escaping, or an obstacle seen late): the leg from here
            # is fine as long as it never gets closer than the vehicle is now; the rest
            # of the path must have the full clearance.
            leg = CollisionChecker(boxes, config.bounds, max(0.0, have - 0.01),
                                   config.clearance_mode)
            bad = leg.first_violation([tuple(vehicle), rest[0]])
            if bad is not None:
                return bad
            bad = checker.first_violation(rest)
            return None if bad is None else dataclasses.replace(bad, segment=bad.segment + 1)
        return checker.first_violation([tuple(vehicle)] + rest)

    def _request_replan(self, reason: str, urgent: bool = False) -> None:
        with self._lock:
            interval = self.config.replan_min_interval
            if urgent:  # still bounded, so detection jitter cannot replan at camera rate
                interval = min(interval, URGENT_REPLAN_INTERVAL)
            wait = self._last_replan + interval - time.monotonic()
            if wait > 0.0:
                if not self._replan_pending:
                    self.get_logger().info(f'replan deferred {wait:.2f} s '
                                           f'(replan_min_interval): {reason}')
                self._replan_pending = reason
                return
            self._replan_pending = ''
            config, goal = self.config, self._goal
            vehicle, obstacles = self._vehicle, self._latest_obstacles or []
        self.get_logger().info(f'replanning: {reason}')
        self._replan(vehicle, goal, obstacles, config, 'replan')

    def _on_retry_timer(self):
        self._guarded('replan timer', self._handle_retry)

    def _handle_retry(self):
        with self._lock:
            waiting = self._goal_waiting if self._vehicle is not None else None
            if waiting is not None:
                self._goal_waiting = None
        if waiting is not None:
            self._handle_goal(waiting)
            return
        with self._lock:
            pending = self._replan_pending
            due = (self._last_replan + self.config.replan_min_interval <= time.monotonic())
            active = self._goal is not None
        if pending and due and active:
            self._request_replan(pending)
        elif pending and not active:
            with self._lock:
                self._replan_pending = ''


def _closest_segment(path, p) -> int:
    """Index k of the path segment (k, k+1) closest to point ``p``."""
    best, best_k = math.inf, 0
    for k in range(len(path) - 1):
        a, b = path[k], path[k + 1]
        d = [b[i] - a[i] for i in range(3)]
        dd = sum(x * x for x in d)
        t = 0.0 if dd == 0 else max(0.0, min(1.0, sum((p[i] - a[i]) * d[i]
                                                      for i in range(3)) / dd))
        dist = math.dist(p, [a[i] + t * d[i] for i in range(3)])
        if dist < best:
            best, best_k = dist, k
    return best_k


def main(args=None):
    rclpy.init(args=args)
    try:
        node = PlannerNode()
    except ValueError as exc:  # invalid parameters at start-up (params file, -p)
        print(f'planner: invalid configuration: {exc}', flush=True)
        rclpy.try_shutdown()
        raise SystemExit(1)
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
