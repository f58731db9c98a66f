"""The planner server's logic without ROS: configuration, backend cache, one worker thread.

:class:`PlannerCore` is what ``fm_planner_server/planner`` adapts to ROS. Inputs
arrive from any thread and never block (latest wins: a newer goal, pose or obstacle
set replaces one the worker has not taken yet); all planning runs on **one worker
thread**, which serves, in this order: ``plan_path`` requests (first come, first
served; the caller waits on a future), a new goal, new obstacles (the
:class:`~fm_planner_core.replanning.ReplanPolicy` decides whether the path being
flown must be replanned) and deferred replans. Results leave through the
``publish`` callback: a checked path, or ``None`` for "no safe path: hold".

A replan's result is checked once more against the obstacles that arrived while it
was being planned; a path they invalidate is never published (the worker plans
again at once with the newer set).
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import math
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from .geometry import DEFAULT_BOUNDS_CLEARANCE, Bounds, Box
from .params import ParamSpec
from .planning import (ErrorCode, Planner, PlanningError, PlanningProblem, PlanResult,
                       available_planners, create_planner, param_schema, run_planner)
from .replanning import Action, Decision, ReplanConfig, ReplanPolicy, remaining_violation

Point = tuple[float, float, float]

CLASSICAL = ['astar', 'rrt', 'greedy', 'visibility']
MODES = ('surface', 'center')

#: The planner server's own parameters (backends add ``<planner_id>.<name>``).
SERVER_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('default_planner', 'astar',
              'backend used when a request leaves planner_id empty and for goal_pose'),
    ParamSpec('fallback_planner', '', "backend tried when the chosen one fails ('' = none)"),
    ParamSpec('planners', CLASSICAL, 'enabled backend ids (installed plugins, entry-point '
              'group fm_planner.planners); others are refused'),
    ParamSpec('clearance', 0.7, 'required distance [m] from obstacle surfaces (surface mode) '
              'or centres (center mode) to the vehicle centre, vehicle radius included',
              0.0, 5.0),
    ParamSpec('clearance_mode', 'surface',
              "'surface' (from box faces, default) or 'center' (paper rule)", choices=MODES),
    ParamSpec('interpolation_step', 0.5, 'spacing of the refined path [m] (paper: 0.5)',
              0.01, 5.0),
    ParamSpec('timeout', 10.0, 'hard planning deadline per request [s]: an overrunning '
              'backend is abandoned (the fallback gets its own)', 0.001, 600.0),
    ParamSpec('bounds.x', [-3.0, 3.0], 'workspace x range [m]', length=2),
    ParamSpec('bounds.y', [-8.0, 8.0], 'workspace y range [m]', length=2),
    ParamSpec('bounds.z', [0.0, 3.0], 'workspace z range [m]', length=2),
    ParamSpec('bounds_clearance', DEFAULT_BOUNDS_CLEARANCE, 'how far the vehicle centre '
              'stays inside every face of the bounds (floor, ceiling, walls) [m]: the body '
              'radius', 0.0, 2.0),
    ParamSpec('frame_id', 'map', 'planning frame; requests and obstacles must be in it '
              '(or empty)', read_only=True),
    ParamSpec('replan_on_obstacles', True,
              'replan the current goal when new obstacles invalidate its path'),
    ParamSpec('replan_min_interval', 1.0, 'minimum time between two replans [s]', 0.0, 60.0),
    ParamSpec('retry_backoff_max', 16.0, 'a plan that keeps failing with the same goal and '
              'obstacles is retried after replan_min_interval, then twice as long after each '
              'further failure, up to this [s] (a sampling planner that finds no path spends '
              'its whole time budget on every try)', 0.0, 600.0),
    ParamSpec('goal_tolerance', 0.3, 'horizontal distance to the goal [m] below which the '
              'goal counts as reached (stops replanning)', 0.0, 10.0),
    ParamSpec('replan_tolerance', 0.1, 'new obstacles invalidate the current path only when '
              'it passes closer than clearance - replan_tolerance [m] (detection jitter of a '
              'few cm must not trigger endless replans)', 0.0, 2.0),
    ParamSpec('min_replan_clearance', 0.35, 'a replan whose start (the vehicle) is already '
              'inside the clearance zone of a newly seen obstacle plans with the clearance it '
              'still has, down to this [m]; below it the replan fails', 0.0, 5.0),
    ParamSpec('escape_distance', 2.0, 'a vehicle inside the clearance zone of a newly seen '
              'obstacle first backs out along the shortest heading that restores the '
              'clearance without getting closer, at most this far [m] (0 = never), then '
              'replans from there', 0.0, 10.0),
    ParamSpec('preload_backends', True, 'create the default and fallback backends at '
              'start-up (model loading takes seconds: not on the first query)',
              read_only=True),
    ParamSpec('replan_on_hold_after', 1.0, 'the executor holding with a safety reason '
              '(a stop or a rejected path) while this server believes its last path is '
              'being flown: replan after the hold has lasted this long [s], and again after '
              'as long each time (0 = never). The two ends check paths with their own '
              'inputs (obstacles a moment apart, the join from where the vehicle is now): '
              'without this a hold the planner does not see lasts until max_hold_time',
              0.0, 60.0),
    ParamSpec('plan_at_goal_altitude', True, 'goal_pose/replans: plan from the vehicle x, y '
              'at the goal altitude (the paper flies at a fixed altitude; the executor '
              'climbs there first)'),
)


@dataclass(frozen=True)
class ServerConfig:
    """Validated server configuration (a snapshot; replaced whole on parameter changes)."""

    default_planner: str
    fallback_planner: str
    planners: tuple[str, ...]
    clearance: float
    clearance_mode: str
    interpolation_step: float
    timeout: float
    bounds: Bounds
    bounds_clearance: float
    frame_id: str
    replan_on_obstacles: bool
    replan_min_interval: float
    retry_backoff_max: float
    goal_tolerance: float
    replan_tolerance: float
    min_replan_clearance: float
    escape_distance: float
    preload_backends: bool
    plan_at_goal_altitude: bool
    replan_on_hold_after: float

    @classmethod
    def from_values(cls, v: dict[str, Any]) -> 'ServerConfig':
        """Build and validate; ValueError with a readable reason on bad values."""
        planners = tuple(str(p) for p in v['planners'])
        known = available_planners()
        unknown = [p for p in planners if p not in known]
        if unknown:
            raise ValueError(f'planners: unknown id(s) {unknown}; installed: {known}')
        if not planners:
            raise ValueError('planners: enable at least one backend')
        if v['default_planner'] not in planners:
            raise ValueError(f'default_planner {v["default_planner"]!r} is not in planners '
                             f'{list(planners)}')
        fb = str(v['fallback_planner'])
        if fb and fb not in planners:
            raise ValueError(f'fallback_planner {fb!r} is not in planners {list(planners)}')
        ranges = []
        for axis in 'xyz':
            r = [float(a) for a in v[f'bounds.{axis}']]
            if len(r) != 2 or not all(math.isfinite(a) for a in r) or r[0] > r[1]:
                raise ValueError(f'bounds.{axis} must be [min, max] with min <= max, got {r}')
            ranges += r
        if ranges[0] == ranges[1] or ranges[2] == ranges[3]:
            raise ValueError('bounds.x and bounds.y must not be empty')
        names = {f.name for f in dataclasses.fields(cls)} - {'planners', 'bounds',
                                                             'fallback_planner'}
        return cls(planners=planners, fallback_planner=fb, bounds=Bounds(*ranges),
                   **{n: v[n] for n in names})

    def problem(self, start, goal, obstacles, clearance: float | None = None
                ) -> PlanningProblem:
        return PlanningProblem(start, goal, tuple(obstacles), self.bounds,
                               self.clearance if clearance is None else clearance,
                               self.clearance_mode, self.interpolation_step,
                               self.bounds_clearance)

    def replan_config(self) -> ReplanConfig:
        return ReplanConfig(clearance=self.clearance, mode=self.clearance_mode,
                            bounds=self.bounds, replan_tolerance=self.replan_tolerance,
                            replan_min_interval=self.replan_min_interval,
                            goal_tolerance=self.goal_tolerance,
                            min_replan_clearance=self.min_replan_clearance,
                            escape_distance=self.escape_distance,
                            bounds_clearance=self.bounds_clearance)


def backend_schemas(planner_ids: Sequence[str]) -> dict[str, tuple[ParamSpec, ...]]:
    """``planner_id -> schema`` of every id that loads (others are reported on use)."""
    out = {}
    for pid in planner_ids:
        try:
            out[pid] = param_schema(pid)
        except PlanningError:
            out[pid] = ()
    return out


class BackendCache:
    """Backends by id, created once on first use (or preload), with their parameters.

    ``params_for(pid)`` returns the constructor keywords. Creation may take seconds
    (models) and runs outside the cache lock, but under a per-id lock, so two threads
    asking for the same backend load it once.
    """

    def __init__(self, params_for: Callable[[str], dict[str, Any]]):
        self._params_for = params_for
        self._lock = threading.Lock()
        self._backends: dict[str, Planner] = {}
        self._loading: dict[str, threading.Lock] = {}
        self.loads = 0   # backends created so far (tests: no double load)

    def get(self, pid: str) -> Planner:
        with self._lock:
            backend = self._backends.get(pid)
            if backend is not None:
                return backend
            gate = self._loading.setdefault(pid, threading.Lock())
        with gate:
            with self._lock:
                backend = self._backends.get(pid)
            if backend is None:
                backend = create_planner(pid, **self._params_for(pid))
                with self._lock:
                    self._backends[pid] = backend
                    self.loads += 1
        return backend

    def invalidate(self, pid: str) -> None:
        """Drop ``pid``: the next use creates it with its current parameters."""
        with self._lock:
            self._backends.pop(pid, None)


@dataclass
class _Request:
    start: Point
    goal: Point
    obstacles: list[Box] | None     # None = use the latest
    planner_id: str
    future: concurrent.futures.Future


#: Executor states that end a flight: after one of them (once the vehicle flew for the
#: goal), the goal is abandoned and never replanned (values of ExecutorState).
TERMINAL_STATES = frozenset({'LANDED', 'ABORTED', 'LINK_LOST', 'ERROR'})
FLYING_STATES = frozenset({'TAKEOFF', 'FOLLOWING', 'HOLDING', 'LANDING'})


class PlannerCore:
    """See the module docstring.

    Args:
        config: the validated configuration.
        backends: the backend cache.
        publish: called on the worker thread with a result to publish as
            ``planned_path`` (``None``: publish an empty path, the vehicle holds).
        report: called with the :class:`~fm_planner_core.planning.PlanReport` of every
            published plan (and of the failed plan behind a hold) and its trigger.
        log: ``log(level, text)`` with level ``'info' | 'warning' | 'error'``.
        clock: monotonic time [s] (injectable for tests).
        busy: called with True when the worker starts work and with False when it has
            none left (a lockstep simulator stops its clock in between).
        obstacles_seen: called with the stamp given to :meth:`on_obstacles` once that
            set is dealt with: at once when it was no news, else after the worker
            assessed it (and replanned, if it had to); a later set's stamp answers for
            the ones before it. A lockstep simulator with the camera waits for it.
    """

    def __init__(self, config: ServerConfig, backends: BackendCache,
                 publish: Callable[[PlanResult | None, str], None],
                 log: Callable[[str, str], None] = lambda level, text: None,
                 report: Callable[[Any, str], None] = lambda report, trigger: None,
                 clock: Callable[[], float] = time.monotonic,
                 busy: Callable[[bool], None] = lambda busy: None,
                 obstacles_seen: Callable[[Any], None] = lambda stamp: None):
        self.config = config
        self._busy_cb = busy
        self._busy = False
        self._seen_cb = obstacles_seen
        self.backends = backends
        self._publish = publish
        self._report = report
        self._log = log
        self._clock = clock
        self._cond = threading.Condition()
        self._requests: list[_Request] = []
        self._resets: list[concurrent.futures.Future] = []
        self._await_obstacles = False   # since a reset: goals wait for an obstacle set
        self._obstacles_version = 0
        self._forget_trial()
        self._stop = False
        self._thread = threading.Thread(target=self._run, name='planner-worker', daemon=True)

    # -- inputs (any thread, never block on planning) --------------------------------------
    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        with self._cond:
            self._stop = True
            self._cond.notify_all()
        self._thread.join(timeout)

    def set_config(self, config: ServerConfig) -> None:
        with self._cond:
            self.config = config
            self.policy.config = config.replan_config()
            self._cond.notify_all()

    def on_pose(self, p: Point) -> None:
        if all(math.isfinite(v) for v in p):
            with self._cond:
                first = self._vehicle is None
                self._vehicle = tuple(p)
                if first:
                    self._cond.notify_all()

    def on_obstacles(self, boxes: Sequence[Box], stamp: Any = None) -> bool:
        """A new obstacle set (``stamp``: what ``obstacles_seen`` answers with); True
        when it is news. News makes the core busy at once (not only when the worker
        wakes): a lockstep clock must stop before this call returns, not a few ticks
        later."""
        boxes = list(boxes)
        ack = None
        with self._cond:
            if stamp is not None:
                self._obstacles_stamp = stamp
            news = boxes != self._obstacles
            if not news:
                # The same set again (a latched map re-sent for late joiners, 1 Hz from
                # the simulator) is no news: nothing to assess. Each assessment is a busy
                # episode that holds a lockstep clock for a DDS round trip (2.0 s of a
                # 5 s RRT flight waited for this planner). Seen now, unless the set it
                # repeats still waits for the worker (whose ack then answers for both).
                if stamp is not None and self._assessed_version == self._obstacles_version:
                    ack = self._acked_stamp = stamp
            else:
                self._obstacles = boxes
                self._obstacles_version += 1
                self._set_busy(True)
                self._cond.notify_all()
        if ack is not None:
            self._seen_cb(ack)
        return news

    def latest_obstacles(self) -> list[Box] | None:
        with self._cond:
            return None if self._obstacles is None else list(self._obstacles)

    def on_goal(self, goal: Point) -> None:
        with self._cond:
            self._new_goal = tuple(goal)
            waiting = self._vehicle is None
            blind = self._await_obstacles and self._obstacles is None
            self._cond.notify_all()
        if waiting:
            # Nodes start together: keep the goal and plan on the first vehicle pose.
            self._log('warning', 'goal_pose: no vehicle/pose received yet; planning as soon '
                      'as one arrives')
        if blind:
            self._log('warning', 'goal_pose: no obstacles received since the reset; planning '
                      'as soon as they arrive')

    def on_executor_state(self, state_name: str, hold_reason: str = '') -> None:
        """The executor's state name and, while it holds, why (ExecutorState.hold_reason)."""
        with self._cond:
            self._executor_state = state_name
            if state_name in FLYING_STATES and self.policy.goal is not None:
                self._flying_seen = True
            reason = hold_reason if state_name == 'HOLDING' else ''
            if not reason:
                self._hold_since = None
            elif self._hold_since is None or reason != self._hold_reason:
                self._hold_since = self._clock()
            self._hold_reason = reason
            self._cond.notify_all()

    def request(self, start: Point, goal: Point, obstacles: Sequence[Box] | None,
                planner_id: str = '') -> concurrent.futures.Future:
        """A plan_path request; the future's result is a :class:`PlanResult`."""
        fut: concurrent.futures.Future = concurrent.futures.Future()
        with self._cond:
            self._requests.append(_Request(tuple(start), tuple(goal),
                                           None if obstacles is None else list(obstacles),
                                           planner_id, fut))
            self._cond.notify_all()
        return fut

    def reset(self) -> concurrent.futures.Future:
        """Start afresh, as a newly started server would, keeping the loaded backends: a
        benchmark flies its next trial with the same process (an LM takes seconds to
        load). Forgets the goal, the obstacles, the vehicle pose, the executor's state and
        the replanning memory (the node also replaces its latched outputs); until an
        obstacle set arrives, a goal waits (never planned in an empty map). Runs on the
        worker between two jobs, so no plan of before the reset is published after it;
        the future's result is a one-line summary."""
        fut: concurrent.futures.Future = concurrent.futures.Future()
        with self._cond:
            self._resets.append(fut)
            self._cond.notify_all()
        return fut

    def _forget_trial(self) -> None:
        """The state of one trial (goal, world, flight, replanning), as at start-up: set
        by the constructor and by a reset alike, so a reset forgets all of it."""
        self.policy = ReplanPolicy(self.config.replan_config(), self._clock)
        self._new_goal: Point | None = None
        self._vehicle: Point | None = None
        self._obstacles: list[Box] | None = None
        self._obstacles_stamp: Any = None    # of the newest set (on_obstacles' stamp)
        self._acked_stamp: Any = None        # the newest stamp given to obstacles_seen
        self._assessed_version = self._obstacles_version
        self._executor_state = ''
        self._flying_seen = False
        self._hold_reason = ''         # the executor's safety hold ('' = none)
        self._hold_since: float | None = None   # since when that hold is seen [s]
        self._due_at = math.inf        # when a deferred replan becomes due [s]
        self._last_deferred = ''       # reason of the deferral last logged (log it once)
        # Consecutive failed plans for this goal and obstacle set (the retry backoff).
        self._failures = 0
        self._failed_version = -1

    def _reset(self, futures: list[concurrent.futures.Future]) -> None:
        with self._cond:
            self._forget_trial()
            self._await_obstacles = True
        text = (f'reset: goal, obstacles, vehicle pose and replanning state cleared; '
                f'{self.backends.loads} backend load(s) so far kept')
        self._log('info', text)
        for fut in futures:
            if fut.set_running_or_notify_cancel():
                fut.set_result(text)

    # -- planning ----------------------------------------------------------------------------
    def plan(self, start, goal, obstacles, planner_id: str, config: ServerConfig,
             clearance: float | None = None) -> PlanResult:
        """One query through :func:`run_planner`; never raises."""
        pid = planner_id or config.default_planner
        t0 = time.monotonic()
        try:
            if pid not in config.planners:
                raise PlanningError(ErrorCode.UNKNOWN_PLANNER,
                                    f'planner {pid!r} is not enabled; enabled: '
                                    f'{list(config.planners)}')
            planner = self.backends.get(pid)
            fb_id = config.fallback_planner if config.fallback_planner != pid else ''
            fallback = self.backends.get(fb_id) if fb_id else None
            return run_planner(planner, config.problem(start, goal, obstacles, clearance),
                               config.timeout, fallback,
                               on_log=lambda text: self._log('warning', text))
        except PlanningError as exc:
            return PlanResult(error=exc.code, message=exc.message, planner_id=pid,
                              planning_time=time.monotonic() - t0)
        except Exception as exc:  # noqa: BLE001 - the server must stay up
            return PlanResult(error=ErrorCode.NO_VALID_PATH, planner_id=pid,
                              message=f'internal error: {type(exc).__name__}: {exc}',
                              planning_time=time.monotonic() - t0)

    def _logged(self, why: str, res: PlanResult) -> PlanResult:
        line = (f'{why}: planner={res.planner_id} code={res.error.name} '
                f'length={res.length:.2f} m time={res.planning_time:.3f} s'
                f'{" fallback" if res.fallback_used else ""}')
        self._log('info' if res.ok else 'warning', line if res.ok else f'{line} ({res.message})')
        return res

    def _plan_goal(self, vehicle: Point, goal: Point, obstacles: list[Box],
                   config: ServerConfig, why: str) -> PlanResult:
        """Plan for the goal from the vehicle, with the recoveries of the policy."""
        start = (vehicle[0], vehicle[1], goal[2]) if config.plan_at_goal_altitude \
            else tuple(vehicle)
        res = self._logged(why, self.plan(start, goal, obstacles, '', config))
        tried: list[Action] = []
        while res.error == ErrorCode.START_IN_COLLISION:
            step = self.policy.recovery(start, obstacles, tried)
            tried.append(step.action)
            if step.action == Action.ESCAPE:
                self._log('warning', f'vehicle inside the clearance margin: {step.reason}, '
                          f'to ({step.point[0]:.2f}, {step.point[1]:.2f}) before the new path')
                esc = self._logged(f'{why} (escape)',
                                   self.plan(step.point, goal, obstacles, '', config))
                if esc.ok:
                    res = dataclasses.replace(
                        esc, path=[tuple(start)] + list(esc.path),
                        waypoints=[tuple(start)] + list(esc.waypoints),
                        info={**esc.info, 'escape': step.point})
            elif step.action == Action.REDUCED:
                self._log('warning', f'{why}: {step.reason}; replanning with clearance '
                          f'{step.clearance:.2f} m')
                res = self._logged(f'{why} (reduced)', self.plan(
                    start, goal, obstacles, '', config, clearance=step.clearance))
            else:
                break
        return res

    # -- the worker --------------------------------------------------------------------------
    def _run(self) -> None:
        while True:
            with self._cond:
                while not self._stop and not self._work_ready():
                    self._cond.wait(timeout=self._wait_time())
                if self._stop:
                    return
                job = self._take()
                self._set_busy(True)
            try:
                job()
            except Exception as exc:  # noqa: BLE001 - log, never let the worker die
                self._log('error', f'planner worker: {type(exc).__name__}: {exc}')
            ack = None
            with self._cond:
                # The newest obstacle set is dealt with (the job assessed it): its stamp
                # is seen. One that came meanwhile waits for the next job.
                if (self._assessed_version == self._obstacles_version
                        and self._obstacles_stamp is not None
                        and self._obstacles_stamp != self._acked_stamp):
                    ack = self._acked_stamp = self._obstacles_stamp
                # Under the lock: news that came meanwhile set busy, and must not be
                # answered by a "not busy" from here.
                if not self._work_ready():
                    self._set_busy(False)
            if ack is not None:
                self._seen_cb(ack)

    def _set_busy(self, busy: bool) -> None:
        if busy != self._busy:
            self._busy = busy
            try:
                self._busy_cb(busy)
            except Exception as exc:  # noqa: BLE001 - a publisher must not stop planning
                self._log('error', f'planner busy callback: {type(exc).__name__}: {exc}')

    def _work_ready(self) -> bool:
        return bool(self._requests) or bool(self._resets) or self._goal_ready() \
            or self._obstacles_version != self._assessed_version \
            or self._due() or self._goal_ended() or self._hold_due()

    def _goal_ready(self) -> bool:
        """A new goal can be planned: the vehicle pose is known and, after a reset, an
        obstacle set has arrived (a new trial's world: planning it from an empty map
        because the obstacles' publisher was discovered a moment after the goal's would
        send a path the executor must refuse)."""
        return self._new_goal is not None and self._vehicle is not None \
            and not (self._await_obstacles and self._obstacles is None)

    def _due(self) -> bool:
        return bool(self.policy.pending) and self.policy.goal is not None \
            and self._clock() >= self._due_at

    def _hold_due_at(self) -> float:
        """When the executor's hold makes a replan due [s] (inf: it does not): the hold
        has lasted replan_on_hold_after, this server has a path it believes is flown (its
        own HOLD, an empty path, is already retried), and no replan is pending."""
        after = self.config.replan_on_hold_after
        if after <= 0.0 or self._hold_since is None or self.policy.goal is None \
                or not self.policy.path or self.policy.pending:
            return math.inf
        return max(self._hold_since + after,
                   self.policy.last_replan + self.config.replan_min_interval)

    def _hold_due(self) -> bool:
        return self._clock() >= self._hold_due_at()

    def _wait_time(self) -> float:
        due = min(self._due_at if self.policy.pending else math.inf, self._hold_due_at())
        if math.isfinite(due):
            return min(0.5, max(0.005, due - self._clock()))
        return 0.5

    def _goal_ended(self) -> bool:
        return self.policy.goal is not None and self._flying_seen \
            and self._executor_state in TERMINAL_STATES

    def _take(self) -> Callable[[], None]:
        """The next job (called with the condition held): snapshots its inputs."""
        config = self.config
        if self._resets:
            futures, self._resets = self._resets, []
            return lambda: self._reset(futures)
        if self._requests:
            req = self._requests.pop(0)
            obstacles = req.obstacles if req.obstacles is not None else (self._obstacles or [])
            return lambda: self._serve(req, obstacles, config)
        if self._goal_ended():
            state = self._executor_state
            self._flying_seen = False
            return lambda: self._end_goal(f'executor {state}: the flight ended')
        vehicle = self._vehicle
        obstacles = list(self._obstacles or [])
        version = self._obstacles_version
        if self._new_goal is None and self._hold_due():
            # Seen again only after another replan_on_hold_after: one replan per period.
            reason, self._hold_since = self._hold_reason, self._clock()
            self._assessed_version = version
            return lambda: self._replan_for_hold(vehicle, obstacles, version, config, reason)
        if self._new_goal is not None and self._new_goal == self.policy.goal \
                and self.policy.pending and not self.policy.path:
            # A goal with no path yet, resent while its retry is pending (a mission that
            # cannot tell whether its goal arrived resends until a path comes): the retry
            # serves it. Starting the goal afresh would reset the retry, so a planner
            # slower than the resend period would never retry, never hold, never say "no
            # safe path". (A goal resent while it has a path still means: plan again.)
            self._new_goal = None
        if self._goal_ready():
            goal, self._new_goal = self._new_goal, None
            self._flying_seen = False
            self._assessed_version = version
            known = self._obstacles is not None
            return lambda: self._start_goal(goal, vehicle, obstacles, known, version, config)
        self._assessed_version = version
        return lambda: self._assess(vehicle, obstacles, version, config)

    def _serve(self, req: _Request, obstacles, config: ServerConfig) -> None:
        if req.future.set_running_or_notify_cancel():
            res = self._logged('plan_path', self.plan(req.start, req.goal, obstacles,
                                                      req.planner_id, config))
            req.future.set_result(res)

    def _end_goal(self, reason: str) -> None:
        if self.policy.goal is not None:
            self._log('info', f'goal finished ({reason}); no more replanning')
        self.policy.clear_goal()

    def _start_goal(self, goal, vehicle, obstacles, known: bool, version: int,
                    config: ServerConfig) -> None:
        if not known:
            self._log('warning', 'goal_pose: no obstacles received yet; planning in an '
                      'empty map')
        self.policy.set_goal(goal)
        self._failures, self._failed_version = 0, -1
        self._plan_and_publish(vehicle, obstacles, version, config, 'goal_pose', replan=False)

    def _assess(self, vehicle, obstacles, version: int, config: ServerConfig) -> None:
        if self.policy.goal is None or not config.replan_on_obstacles:
            return
        vehicle = self._planning_start(vehicle, config)
        d = self.policy.assess(vehicle, obstacles)
        if d.action == Action.REPLAN_LATER:
            self._due_at = d.due
        if d.action in (Action.GOAL_REACHED, Action.GOAL_ABANDONED):
            self._end_goal(d.reason)
        elif d.action == Action.REPLAN_LATER and not self._was_deferred(d):
            self._log('info', f'replan deferred {d.due - self._clock():.2f} s '
                      f'(replan_min_interval): {d.reason}')
        elif d.action == Action.REPLAN_NOW:
            self._log('info', f'replanning: {d.reason}')
            self._plan_and_publish(vehicle, obstacles, version, config, 'replan', replan=True)

    def _planning_start(self, vehicle, config: ServerConfig):
        """Where replans start: the vehicle, at the goal's altitude with
        plan_at_goal_altitude (plans fly there and the executor climbs there first; on the
        ground PX4's z estimate may read below the floor, -0.6 m seen, which must not
        look like a path leaving the workspace)."""
        if vehicle is not None and config.plan_at_goal_altitude:
            return (vehicle[0], vehicle[1], self.policy.goal[2])
        return vehicle

    def _replan_for_hold(self, vehicle, obstacles, version: int, config: ServerConfig,
                         reason: str) -> None:
        if self.policy.goal is None or vehicle is None:
            return
        vehicle = self._planning_start(vehicle, config)
        status = self.policy.goal_status(vehicle)
        if status is not None:
            self._end_goal(status.reason)
            return
        self._log('info', f'replanning: the executor holds ({reason})')
        self._plan_and_publish(vehicle, obstacles, version, config, 'replan', replan=True)

    def _was_deferred(self, d: Decision) -> bool:
        seen = self._last_deferred == d.reason
        self._last_deferred = d.reason
        return seen

    def _plan_and_publish(self, vehicle, obstacles, version: int, config: ServerConfig,
                          why: str, replan: bool) -> None:
        goal = self.policy.goal
        for _ in range(3):
            res = self._plan_goal(vehicle, goal, obstacles, config, why)
            with self._cond:
                newer = self._obstacles_version != version
                if newer:
                    obstacles, version = list(self._obstacles or []), self._obstacles_version
                    vehicle = self._vehicle or vehicle
                if self.policy.goal != goal or self._new_goal not in (None, goal):
                    # Superseded by another goal while planning: the worker takes it. The
                    # same goal resent meanwhile (a mission that cannot tell whether its
                    # first one arrived) does not discard this plan: a slow planner would
                    # otherwise be restarted by every resend and never answer.
                    return
            if not (res.ok and newer):
                break
            # Obstacles arrived while this was planned: never publish a path they block.
            hit = remaining_violation(res.path, vehicle, obstacles, self.policy.config)
            if hit is None:
                break
            self._log('warning', f'{why}: the new path is blocked by obstacles seen while it '
                      f'was planned ({hit[0]}); planning again')
            why = 'replan'
        else:
            res = dataclasses.replace(res, error=ErrorCode.NO_VALID_PATH, path=[],
                                      message='obstacles kept changing while planning')
        with self._cond:
            self._assessed_version = version
        decision = self.policy.plan_done(res.ok, res.path, replan)
        if res.ok or version != self._failed_version:
            self._failures = 0          # news (a path, other obstacles): try at once again
        if not res.ok:
            self._failures += 1
            self._failed_version = version
        if self.policy.pending:
            self._due_at = self.policy.last_replan + self.retry_wait(config)
        if res.ok:
            with self._cond:
                # A hold reported from now on is a hold for this path, not the last one.
                self._hold_since = None if self._hold_since is None else self._clock()
            self._publish(res, why)
        elif decision.action == Action.HOLD:
            self._log('error', f'replan failed ({res.error.name}: {res.message}); publishing '
                      'an empty path: the vehicle holds')
            self._publish(None, why)
        else:
            # A failed first plan (retried) or a retry that failed again: no empty path
            # (nothing to hold for yet, or the vehicle already holds).
            self._log('warning', f'{why} failed ({res.error.name}: {res.message}); '
                      'retrying')
        # Every attempt has its report (a timeout, "no route" too): attribution counts all.
        self._send_report(res, why)

    def retry_wait(self, config: ServerConfig) -> float:
        """How long [s] after a failed plan the next try comes: replan_min_interval after
        the first failure, doubled after each further one with the same goal and
        obstacles, at most retry_backoff_max (never below replan_min_interval)."""
        base = config.replan_min_interval
        wait = base * 2.0 ** max(self._failures - 1, 0)
        return max(base, min(wait, config.retry_backoff_max))

    def _send_report(self, res: PlanResult, trigger: str) -> None:
        if res.report is not None:
            self._report(res.report, trigger)
