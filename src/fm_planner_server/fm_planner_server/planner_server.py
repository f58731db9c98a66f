"""The planner server node (``ros2 run fm_planner_server planner``), nav2-style.

A thin adapter: it declares parameters (its own table and every installed backend's
schema as ``<planner_id>.<name>``), converts messages and hands everything to
:class:`fm_planner_core.server.PlannerCore`, which plans on one worker thread with
latest-wins inputs and decides replans with
:class:`fm_planner_core.replanning.ReplanPolicy`. Backends are plugins (entry-point
group ``fm_planner.planners``).

Topics (relative names):
    sub ``obstacles`` (fm_planner_msgs/ObstacleArray, reliable): the latest set, used
        by ``use_latest_obstacles`` and for replanning.
    sub ``goal_pose`` (PoseStamped, reliable; RViz "2D Goal Pose"): plan from the
        latest ``vehicle/pose`` and publish ``planned_path``; replan it when newer
        obstacles invalidate the rest of the path.
    sub ``vehicle/pose`` (PoseStamped, sensor-data QoS).
    sub ``executor/state`` (fm_planner_msgs/ExecutorState): a flight that ended
        (LANDED, ABORTED, LINK_LOST, ERROR) ends replanning for its goal; a safety hold
        (HOLDING with a hold_reason) that lasts ``replan_on_hold_after`` while this
        server believes its path is flown makes it replan.
    pub ``planned_path`` (nav_msgs/Path, transient-local, reliable, depth 1): every
        successful plan (service and replanner); an empty path means "no safe path:
        hold".
    pub ``planner/busy`` (std_msgs/Bool, transient-local, reliable, depth 1): True while
        the worker plans or assesses, False when it has nothing left; a lockstep
        simulator (``vehicle --lockstep``) holds its clock meanwhile.
    pub ``planner/obstacles_seen`` (std_msgs/Header, reliable): the stamp of an
        ``obstacles`` message once the planner has dealt with it: at once when the set
        was no news, else when the worker has assessed it (and replanned if it had to;
        a later message's stamp answers for earlier ones). A lockstep simulator with the
        camera holds its clock until the planner has seen a frame's obstacles. Its
        ``frame_id`` is the stamp of the newest path published
        (:func:`fm_planner_ros.lockstep.path_mark`).
    pub ``plan_report`` (fm_planner_msgs/PlanReport, transient-local, reliable, depth
        10): who did what, with every ``planned_path`` (planner, fallback, decoding, raw
        validity of the backend's own answer, repairs, model id and weights sha256).
Service ``plan_path`` (fm_planner_msgs/srv/PlanPath): answered by the worker (first
come, first served), in its own callback group so it never blocks the subscriptions.
Service ``~/reset`` (std_srvs/Trigger): start afresh for a new trial, keeping the loaded
backends (:meth:`fm_planner_core.server.PlannerCore.reset`; a benchmark keeps one planner
process per worker, so an LM loads once); answered once the worker has done it.
"""

from __future__ import annotations

import concurrent.futures
import threading
import time

from fm_planner_core.planning import ErrorCode, PlanResult, available_planners
from fm_planner_core.server import (SERVER_PARAMS, BackendCache, PlannerCore, ServerConfig,
                                    backend_schemas)
from fm_planner_msgs.msg import ExecutorState, ObstacleArray
from fm_planner_msgs.srv import PlanPath
from fm_planner_msgs.msg import PlanReport
from fm_planner_ros.conversions import (ConversionError, check_frame, obstacles_from_msg,
                                        path_to_msg, pose_to_point, report_to_msg,
                                        stamp_ns)
from fm_planner_ros.node import (FmpNode, events_executor_from_env, forward_python_logging,
                                 run_node)
from fm_planner_ros.lockstep import path_mark
from fm_planner_ros.params import NodeParameters
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from std_msgs.msg import Bool, Header
from std_srvs.srv import Trigger
from rclpy.task import Future as RclFuture
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL,
                     history=HistoryPolicy.KEEP_LAST)
REPORTS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL,
                     history=HistoryPolicy.KEEP_LAST)
RELIABLE = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)


class PlannerServer(FmpNode):
    """See the module docstring."""

    def __init__(self, **kwargs):
        # The kept planner of a benchmark worker is set through its parameter services.
        super().__init__('planner', parameter_services=True, **kwargs)
        # The backends' own warnings and errors (e.g. a server that rejected the grammar).
        self._unforward_logging = forward_python_logging(self.get_logger())
        schemas = backend_schemas(available_planners())
        self.params = NodeParameters(self, SERVER_PARAMS, prefixed=schemas,
                                     validator=ServerConfig.from_values,
                                     on_change=self._on_config)
        config: ServerConfig = self.params.config
        self.backends = BackendCache(self.params.prefixed)
        # Latched: a simulator that starts later still learns whether planning goes on.
        self.busy_pub = self.create_publisher(Bool, 'planner/busy', LATCHED)
        self.seen_pub = self.create_publisher(Header, 'planner/obstacles_seen', RELIABLE)
        sim_time = bool(self.get_parameter('use_sim_time').value)
        self.core = PlannerCore(
            config, self.backends, self._publish, self._log, self._publish_report,
            # Replanning intervals in sim time when the simulation runs faster than life.
            clock=self._sim_now if sim_time else time.monotonic,
            busy=lambda b: self.busy_pub.publish(Bool(data=bool(b))),
            obstacles_seen=self._ack_obstacles)
        self.busy_pub.publish(Bool(data=False))
        # Load models before any subscription exists: a goal that arrives while torch
        # is still importing would otherwise wait unseen.
        if config.preload_backends:
            for pid in dict.fromkeys(filter(None, (config.default_planner,
                                                   config.fallback_planner))):
                try:
                    self.backends.get(pid)
                except Exception as exc:  # noqa: BLE001 - reported again on every query
                    self.get_logger().error(f'backend {pid!r} unavailable: {exc}')
        self._pub_lock = threading.Lock()   # the worker publishes; a reset replaces them
        self._make_outputs()
        # On rclpy's EventsExecutor (FMP_EXECUTOR=events, lockstep missions), which does
        # not await coroutines, the services wait for the core on the spinning thread
        # instead: the inputs wait meanwhile (a lockstep mission resets the planner
        # between trials and flies goals, not plan_path calls).
        self._blocking = events_executor_from_env()
        wrap = _blocking_service if self._blocking else (lambda handler: handler)
        self.srv = self.create_service(PlanPath, 'plan_path', wrap(self._on_plan_path),
                                       callback_group=MutuallyExclusiveCallbackGroup())
        self.reset_srv = self.create_service(Trigger, '~/reset', wrap(self._on_reset),
                                             callback_group=MutuallyExclusiveCallbackGroup())
        # Needed on one thread too: rclpy holds a callback's group until its coroutine
        # returns, so the awaiting plan_path (its own group) must not share one with the
        # inputs or the parameter services (the node's default group).
        inputs = MutuallyExclusiveCallbackGroup()
        self.create_subscription(ObstacleArray, 'obstacles', self._on_obstacles, RELIABLE,
                                 callback_group=inputs)
        self.create_subscription(PoseStamped, 'goal_pose', self._on_goal, RELIABLE,
                                 callback_group=inputs)
        self.create_subscription(PoseStamped, 'vehicle/pose', self._on_pose,
                                 qos_profile_sensor_data, callback_group=inputs)
        self.create_subscription(ExecutorState, 'executor/state', self._on_executor_state,
                                 RELIABLE, callback_group=inputs)
        self.core.start()
        c = config
        self.get_logger().info(
            f'planner ready: default {c.default_planner!r}, enabled {list(c.planners)}, '
            f'fallback {c.fallback_planner or "none"}, clearance {c.clearance:.2f} m '
            f'({c.clearance_mode}), step {c.interpolation_step:.2f} m, timeout '
            f'{c.timeout:.1f} s, frame {c.frame_id!r}')

    def _make_outputs(self) -> None:
        #: Stamp [ns] of the newest path published on these outputs (None: none yet).
        self._path_ns: int | None = None
        self.path_pub = self.create_publisher(Path, 'planned_path', LATCHED)
        self.report_pub = self.create_publisher(PlanReport, 'plan_report', REPORTS)

    def _sim_now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_config(self, config: ServerConfig, changed: set[str]) -> None:
        self.core.set_config(config)
        for pid in {n.split('.', 1)[0] for n in changed if '.' in n}:
            self.backends.invalidate(pid)   # rebuilt lazily with the new parameters

    def _log(self, level: str, text: str) -> None:
        # rclpy fixes a call site's severity: one call site per level.
        if level == 'error':
            self.get_logger().error(text)
        elif level == 'warning':
            self.get_logger().warning(text)
        else:
            self.get_logger().info(text)

    def _publish(self, res: PlanResult | None, why: str) -> Path:
        msg = path_to_msg(res.path if res is not None else [], self.core.config.frame_id,
                          self.get_clock().now().to_msg())
        with self._pub_lock:
            self.path_pub.publish(msg)
            self._path_ns = stamp_ns(msg.header.stamp)
        return msg

    def _ack_obstacles(self, stamp) -> None:
        """``planner/obstacles_seen``: the set stamped ``stamp`` is dealt with, and (its
        mark) the stamp of the newest path published, which a lockstep simulator then
        waits for the executor to take even if the path has not reached it yet."""
        with self._pub_lock:
            mark = path_mark(self._path_ns)
        self.seen_pub.publish(Header(stamp=stamp, frame_id=mark))

    def _publish_report(self, report, trigger: str) -> PlanReport:
        msg = report_to_msg(report, trigger, self.core.config.frame_id,
                            self.get_clock().now().to_msg())
        with self._pub_lock:
            self.report_pub.publish(msg)
        return msg

    # -- inputs: convert and hand over (never plan here) ----------------------------------
    def _on_obstacles(self, msg: ObstacleArray) -> None:
        try:
            boxes = obstacles_from_msg(msg, self.core.config.frame_id)
        except ConversionError as exc:
            self.get_logger().error(f'obstacles ignored: {exc}')
            self._ack_obstacles(msg.header.stamp)    # dealt with: ignored
            return
        self.core.on_obstacles(boxes, msg.header.stamp)

    def _on_goal(self, msg: PoseStamped) -> None:
        try:
            check_frame(msg.header.frame_id, self.core.config.frame_id, 'goal_pose')
        except ConversionError as exc:
            self.get_logger().error(f'goal_pose ignored: {exc}')
            return
        self.core.on_goal(pose_to_point(msg))

    def _on_pose(self, msg: PoseStamped) -> None:
        if msg.header.frame_id in ('', self.core.config.frame_id):
            self.core.on_pose(pose_to_point(msg))

    def _on_executor_state(self, msg: ExecutorState) -> None:
        self.core.on_executor_state(msg.state_name, msg.hold_reason)

    # -- service ----------------------------------------------------------------------------
    def _answer(self, pending: concurrent.futures.Future):
        """The core's answer as an rclpy future the service callback awaits: the node
        spins single-threaded (rclpy's multi-threaded executor cost this node 4 of its 6
        CPU seconds in a lockstep mission, waking for every /clock and pose), and a
        waiting coroutine leaves the inputs flowing meanwhile. With blocking services
        (see __init__), an awaitable that waits for the answer where it is awaited."""
        if self._blocking:
            return _Waited(pending)
        fut = RclFuture(executor=self.executor)
        fut.add_done_callback(lambda _f: None)   # set_result then wakes the executor

        def done(cf: concurrent.futures.Future) -> None:     # on the core's thread
            try:
                fut.set_result(cf.result())
            except BaseException as exc:  # noqa: BLE001 - handed to the awaiting callback
                fut.set_exception(exc)
        pending.add_done_callback(done)
        return fut

    async def _on_reset(self, request: Trigger.Request, response: Trigger.Response):
        text = await self._answer(self.core.reset())
        # New writers: the latched path and reports of the last trial must not reach the
        # next trial's executor (it would fly the old path) or its mission runner.
        with self._pub_lock:
            old = (self.path_pub, self.report_pub)
            self._make_outputs()
        for pub in old:
            self.destroy_publisher(pub)
        response.success, response.message = True, text + '; planned_path and plan_report ' \
            'start without history'
        return response

    async def _on_plan_path(self, request: PlanPath.Request, response: PlanPath.Response):
        config = self.core.config
        stamp = self.get_clock().now().to_msg()
        try:
            check_frame(request.start.header.frame_id, config.frame_id, 'start')
            check_frame(request.goal.header.frame_id, config.frame_id, 'goal')
            if request.use_latest_obstacles:
                obstacles = self.core.latest_obstacles()
                if obstacles is None:
                    raise ConversionError('use_latest_obstacles is set but nothing has been '
                                          'received on obstacles yet')
            else:
                obstacles = obstacles_from_msg(request.obstacles, config.frame_id)
        except ConversionError as exc:
            res = PlanResult(error=ErrorCode.INVALID_REQUEST, message=str(exc),
                             planner_id=request.planner_id or config.default_planner)
            self.get_logger().warning(f'plan_path: planner={res.planner_id} '
                                      f'code=INVALID_REQUEST ({exc})')
        else:
            res = await self._answer(self.core.request(
                pose_to_point(request.start), pose_to_point(request.goal), obstacles,
                request.planner_id))
        response.error_code = int(res.error)
        response.error_msg = res.message
        response.planner_used = res.planner_id
        response.fallback_used = bool(res.fallback_used)
        response.planning_time = float(res.planning_time)
        response.raw_output = res.raw_output
        response.waypoints = path_to_msg(res.waypoints, config.frame_id, stamp)
        if res.report is not None:
            response.report = report_to_msg(res.report, 'plan_path', config.frame_id, stamp)
        if res.ok:
            response.path = self._publish(res, 'plan_path')
            with self._pub_lock:
                self.report_pub.publish(response.report)
            response.path_length = float(res.length)
        else:
            response.path = path_to_msg([], config.frame_id, stamp)
            response.path_length = 0.0
        return response

    def destroy_node(self):
        self.core.stop()
        self._unforward_logging()
        super().destroy_node()


class _Waited:
    """Awaiting it waits for a concurrent future on the awaiting thread and gives its
    result without suspending the coroutine (see :func:`_blocking_service`)."""

    def __init__(self, pending: concurrent.futures.Future):
        self.pending = pending

    def __await__(self):
        return self.pending.result()
        yield  # unreachable: makes this a generator, as __await__ must return an iterator


def _blocking_service(handler):
    """A plain service callback that runs the coroutine ``handler`` to its end at once
    (its awaits are :class:`_Waited`, which never suspend)."""
    def call(request, response):
        coro = handler(request, response)
        try:
            coro.send(None)
        except StopIteration as done:
            return done.value
        coro.close()
        raise RuntimeError(f'{handler.__name__} suspended on an awaitable that is not '
                           f'_Waited')
    return call


def main(args=None) -> int:
    # Single-threaded: every callback is quick (plans run on the core's thread; the
    # service awaits them). An abandoned backend query may still be computing when the
    # node stops.
    return run_node(PlannerServer, 'planner', args=args, threads=1, abandon_busy_threads=True)


if __name__ == '__main__':
    raise SystemExit(main())
