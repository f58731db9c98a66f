"""The one planner interface: problem in, checked result (or typed failure) out.

Every backend (classical grid/sampling planners, the exact visibility planner, LLM
and VLM backends) implements :class:`Planner`. Backends are plugins chosen by a string
id, like nav2's planner plugins: each is a Python entry point in the group
:data:`ENTRY_POINT_GROUP` (``id = module:Class`` in its package's ``setup.py``), so core
names no backend of another package, a third-party package can add one without
editing this repository, and heavy dependencies (torch, HTTP clients) load only when
that backend is created. Each backend class declares its parameters next to its code
(:attr:`Planner.param_schema`, :class:`~fm_planner_core.params.ParamSpec`).

:func:`run_planner` is the only way callers should plan: it validates the request,
runs the backend under a hard deadline (an overrunning backend is abandoned), catches
backend exceptions and re-checks every returned path with the shared
:class:`~fm_planner_core.geometry.CollisionChecker`.
"""

from __future__ import annotations

import enum
import functools
import math
import threading
import time
from dataclasses import dataclass, field, replace
from importlib import metadata
from typing import Any, Callable, Sequence

from .geometry import (Bounds, Box, CollisionChecker, DEFAULT_BOUNDS_CLEARANCE,
                       DEFAULT_CLEARANCE, interpolate, is_finite_point, path_length)
from .params import ParamSpec

#: Entry-point group of planner backends (``id = module:Class``).
ENTRY_POINT_GROUP = 'fm_planner.planners'
#: An abandoned backend's answer arrives at most this late [s] (thread hand-over only).
DEADLINE_SLACK = 0.05

Waypoint = tuple[float, float, float]


class ErrorCode(enum.IntEnum):
    """Failure codes; values match ``fm_planner_msgs/srv/PlanPath`` ERROR_* constants."""

    NONE = 0
    INVALID_REQUEST = 1
    START_IN_COLLISION = 2
    GOAL_IN_COLLISION = 3
    OUT_OF_BOUNDS = 4
    NO_VALID_PATH = 5
    TIMEOUT = 6
    BACKEND_UNAVAILABLE = 7
    UNKNOWN_PLANNER = 8


class PlanningError(Exception):
    """A typed planning failure. Backends raise it; :func:`run_planner` converts it."""

    def __init__(self, code: ErrorCode, message: str, raw_output: str = ''):
        super().__init__(message)
        self.code = ErrorCode(code)
        self.message = message
        self.raw_output = raw_output


@dataclass(frozen=True)
class PlanningProblem:
    """A planning query in the map frame (ENU) [m].

    Attributes:
        start, goal: (x, y, z) [m].
        obstacles: box obstacles.
        bounds: workspace bounds.
        clearance: required surface (or centre, see ``mode``) clearance [m].
        mode: ``"surface"`` or ``"center"`` (see geometry).
        step: interpolation step of the refined path [m] (paper: 0.5).
        bounds_clearance: how far [m] the vehicle centre must stay inside every face of
            ``bounds`` (see :class:`~fm_planner_core.geometry.CollisionChecker`).
    """

    start: Waypoint
    goal: Waypoint
    obstacles: tuple[Box, ...] = ()
    bounds: Bounds = field(default_factory=Bounds)
    clearance: float = DEFAULT_CLEARANCE
    mode: str = 'surface'
    step: float = 0.5
    bounds_clearance: float = DEFAULT_BOUNDS_CLEARANCE

    def __post_init__(self):
        object.__setattr__(self, 'obstacles', tuple(self.obstacles))
        object.__setattr__(self, 'start', _as_tuple(self.start))
        object.__setattr__(self, 'goal', _as_tuple(self.goal))

    def checker(self) -> CollisionChecker:
        return CollisionChecker(self.obstacles, self.bounds, self.clearance, self.mode,
                                self.bounds_clearance)

    def with_(self, **kw) -> 'PlanningProblem':
        return replace(self, **kw)


def _as_tuple(p) -> tuple:
    try:
        return tuple(float(v) for v in p)
    except (TypeError, ValueError):
        return (math.nan, math.nan, math.nan)


@dataclass
class PlanResult:
    """What a planner returns.

    ``waypoints`` are the sparse points as the backend produced them (LLM output after
    parsing, before refinement); ``path`` is the refined, interpolated, checked path.
    On failure ``path`` is empty and ``error`` says why.
    """

    path: list[Waypoint] = field(default_factory=list)
    waypoints: list[Waypoint] = field(default_factory=list)
    error: ErrorCode = ErrorCode.NONE
    message: str = ''
    planner_id: str = ''
    fallback_used: bool = False
    planning_time: float = 0.0
    raw_output: str = ''
    info: dict[str, Any] = field(default_factory=dict)
    #: Who did what (filled by :func:`run_planner`).
    report: 'PlanReport | None' = None

    @property
    def ok(self) -> bool:
        return self.error == ErrorCode.NONE and len(self.path) >= 2

    @property
    def length(self) -> float:
        return path_length(self.path)


@dataclass
class PlanReport:
    """Attribution of one plan: what the backend did, and what the refiner or a fallback did.

    Attributes mirror ``fm_planner_msgs/msg/PlanReport`` (see there). ``raw_valid`` is
    judged here, identically for every backend: the backend's own waypoints, with the
    start and goal added where missing, unrepaired, through the shared checker.
    """

    planner_requested: str = ''
    planner_used: str = ''
    fallback_used: bool = False
    decoding: str = 'none'
    raw_valid: bool = False
    repaired: bool = False
    shortcut_applied: bool = False
    candidates: int = 0
    chosen: int = -1
    model_id: str = ''
    model_sha256: str = ''
    planning_time: float = 0.0
    error: ErrorCode = ErrorCode.NONE
    message: str = ''
    raw_length: float = 0.0
    path_length: float = 0.0


def with_endpoints(problem: 'PlanningProblem', pts) -> list[Waypoint]:
    """``pts`` with the exact start/goal added where they are missing (nothing moved)."""
    pts = [tuple(float(v) for v in p) for p in pts]
    if not pts or math.dist(pts[0], problem.start) > 1e-9:
        pts.insert(0, tuple(problem.start))
    if math.dist(pts[-1], problem.goal) > 1e-9:
        pts.append(tuple(problem.goal))
    return pts


def attribute(result: 'PlanResult', problem: 'PlanningProblem', requested: str,
              backend: 'Planner | None' = None) -> PlanReport:
    """The :class:`PlanReport` of a finished result (see :func:`run_planner`)."""
    info = result.info
    raw = [w for w in result.waypoints if len(w) == 3]
    raw_pts = with_endpoints(problem, raw) if raw else []
    try:
        raw_ok = bool(raw_pts) and problem.checker().path_free(raw_pts)
    except (TypeError, ValueError):
        raw_ok = False
    repaired = bool(info.get('repaired', False))
    shortcut = bool(info.get('shortcut', False))
    if result.ok and raw_ok and not repaired and not shortcut and 'shortcut' not in info:
        # A valid answer whose returned corners are fewer than its own: shortcuts.
        sparse = with_endpoints(problem, info.get('refined_waypoints', raw))
        shortcut = len(sparse) < len(raw_pts)
    return PlanReport(
        planner_requested=requested, planner_used=result.planner_id,
        fallback_used=bool(result.fallback_used),
        decoding=str(info.get('decoding', 'none')), raw_valid=raw_ok,
        repaired=repaired or (result.ok and not raw_ok),
        shortcut_applied=shortcut,
        candidates=int(info.get('samples', 1 if raw else 0)),
        chosen=int(info.get('chosen', 0 if result.ok else -1)),
        model_id=str(getattr(backend, 'model_id', '') or ''),
        model_sha256=str(getattr(backend, 'model_sha256', '') or ''),
        planning_time=float(result.planning_time), error=result.error,
        message=result.message, raw_length=path_length(raw_pts) if raw_pts else 0.0,
        path_length=result.length)


class Deadline:
    """Wall-clock budget [s] that backends poll (monotonic clock)."""

    def __init__(self, seconds: float):
        self.seconds = float(seconds)
        self._t0 = time.monotonic()
        self._end = self._t0 + self.seconds

    def remaining(self) -> float:
        return self._end - time.monotonic()

    def expired(self) -> bool:
        return time.monotonic() >= self._end

    def elapsed(self) -> float:
        return time.monotonic() - self._t0

    def check(self, what: str = 'planning') -> None:
        """Raise TIMEOUT once the budget is spent."""
        if self.expired():
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'{what} exceeded its {self.seconds:.3f} s deadline')


class Planner:
    """Base class of every backend.

    Subclasses implement :meth:`plan` and return sparse waypoints from start to goal
    (a :class:`PlanResult` with ``waypoints`` set, ``path`` may be left empty), or
    raise :class:`PlanningError`. Refinement (interpolation) and the final collision
    check are done by :func:`run_planner`, identically for all backends.
    """

    #: String id used in YAML and in PlanPath.planner_id.
    id: str = ''
    #: The constructor's keyword parameters (declared by the planner server as
    #: ``<id>.<name>``); every constructor keyword a deployment may set is listed here.
    param_schema: tuple[ParamSpec, ...] = ()

    def __init__(self, **params):
        self.params = dict(params)

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        raise NotImplementedError


#: Parameters the planner server adds to every backend (``<id>.<name>``); handled by
#: :func:`create_planner`, not passed to the backend's constructor.
COMMON_BACKEND_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('delay', 0.0, 'latency injected before every answer [s] (benchmarks and '
              'tests of slow planners: 0 = none); counts against the deadline', 0.0, 600.0),
)


@functools.lru_cache(maxsize=1)
def _entry_points() -> dict[str, metadata.EntryPoint]:
    return {ep.name: ep for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)}


def planner_registry(refresh: bool = False) -> dict[str, str]:
    """id -> ``module:Class`` of every installed backend (from the entry points)."""
    if refresh:
        _entry_points.cache_clear()
    return {name: ep.value for name, ep in _entry_points().items()}


def available_planners() -> list[str]:
    return sorted(_entry_points())


def planner_class(planner_id: str) -> type[Planner]:
    """The backend class registered as ``planner_id``; typed errors as :func:`create_planner`."""
    ep = _entry_points().get(planner_id)
    if ep is None:
        raise PlanningError(ErrorCode.UNKNOWN_PLANNER,
                            f'unknown planner {planner_id!r}; known: '
                            f'{", ".join(available_planners())}')
    try:
        cls = ep.load()
    except (ImportError, AttributeError) as exc:
        raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                            f'planner {planner_id!r} is unavailable: {exc}') from exc
    if not (isinstance(cls, type) and issubclass(cls, Planner)):
        raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                            f'entry point {planner_id!r} = {ep.value} is not a Planner')
    return cls


def param_schema(planner_id: str) -> tuple[ParamSpec, ...]:
    """Every parameter of backend ``planner_id``: its own schema plus the common ones."""
    return tuple(planner_class(planner_id).param_schema) + COMMON_BACKEND_PARAMS


def create_planner(planner_id: str, **params) -> Planner:
    """Instantiate a backend by id; typed errors for unknown ids and missing deps.

    ``params`` may include the common parameters (:data:`COMMON_BACKEND_PARAMS`):
    ``delay > 0`` wraps the backend in a :class:`DelayedPlanner`.
    """
    cls = planner_class(planner_id)
    delay = float(params.pop('delay', 0.0) or 0.0)
    try:
        planner = cls(**params)
    except PlanningError:
        raise
    except Exception as exc:  # a backend that cannot start (missing model, bad params)
        raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                            f'planner {planner_id!r} failed to initialise: {exc}') from exc
    return DelayedPlanner(planner, delay) if delay > 0.0 else planner


class DelayedPlanner(Planner):
    """A backend that answers ``delay`` [s] late (latency injection: a 3 s or 10 s
    "thinking" planner for safety benchmarks, with the real backend's answers)."""

    def __init__(self, inner: Planner, delay: float):
        super().__init__(delay=delay)
        self.inner = inner
        self.id = inner.id
        self.delay = float(delay)

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        time.sleep(self.delay)
        return self.inner.plan(problem, deadline)


def validate_problem(problem: PlanningProblem) -> None:
    """Raise the matching :class:`PlanningError` for a malformed or infeasible query."""
    if not (is_finite_point(problem.start) and is_finite_point(problem.goal)):
        raise PlanningError(ErrorCode.INVALID_REQUEST,
                            f'start {problem.start} and goal {problem.goal} must be finite 3D points')
    if not (math.isfinite(problem.step) and problem.step > 0.0):
        raise PlanningError(ErrorCode.INVALID_REQUEST,
                            f'interpolation step must be > 0, got {problem.step}')
    if not (math.isfinite(problem.clearance) and problem.clearance >= 0.0):
        raise PlanningError(ErrorCode.INVALID_REQUEST,
                            f'clearance must be >= 0, got {problem.clearance}')
    if not (math.isfinite(problem.bounds_clearance) and problem.bounds_clearance >= 0.0):
        raise PlanningError(ErrorCode.INVALID_REQUEST,
                            f'bounds_clearance must be >= 0, got {problem.bounds_clearance}')
    checker = problem.checker()
    for name, p in (('start', problem.start), ('goal', problem.goal)):
        if not checker.in_bounds(p):
            raise PlanningError(ErrorCode.OUT_OF_BOUNDS,
                                f'{name} {tuple(round(v, 3) for v in p)} is outside the '
                                f'workspace {problem.bounds.to_dict()} or nearer a face than '
                                f'the bounds clearance {problem.bounds_clearance:.2f} m')
    for name, code, p in (('start', ErrorCode.START_IN_COLLISION, problem.start),
                          ('goal', ErrorCode.GOAL_IN_COLLISION, problem.goal)):
        box = checker.blocking_obstacle(p)
        if box is not None:
            raise PlanningError(code, f'{name} {tuple(round(v, 3) for v in p)} is within '
                                f'{problem.clearance:.2f} m of obstacle {box.id!r}')


def finalize_path(problem: PlanningProblem, waypoints: Sequence[Sequence[float]],
                  checker: CollisionChecker | None = None) -> list[Waypoint]:
    """Pin ends, interpolate at ``problem.step`` and check; raise NO_VALID_PATH if unsafe.

    This is the last gate before a path leaves the planner, used for every backend.
    """
    checker = checker or problem.checker()
    pts = [tuple(float(v) for v in p) for p in waypoints]
    if len(pts) < 2:
        raise PlanningError(ErrorCode.NO_VALID_PATH, 'a path needs at least two points')
    if max(_dist(pts[0], problem.start), _dist(pts[-1], problem.goal)) > 1e-6:
        raise PlanningError(ErrorCode.NO_VALID_PATH,
                            'path does not start at the start and end at the goal')
    violation = checker.first_violation(pts)
    if violation is not None:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'path rejected: {violation}')
    dense = interpolate(pts, problem.step)
    if len(dense) < 2:  # start == goal: keep the trivial two-point path
        dense = [pts[0], pts[-1]]
    violation = checker.first_violation(dense)  # cheap, and guards rounding
    if violation is not None:
        raise PlanningError(ErrorCode.NO_VALID_PATH, f'refined path rejected: {violation}')
    return dense


def _dist(a, b) -> float:
    return math.dist(a, b)


def run_planner(planner: Planner, problem: PlanningProblem, timeout: float,
                fallback: Planner | None = None,
                on_log: Callable[[str], None] | None = None) -> PlanResult:
    """Validate, plan within ``timeout`` [s], refine and re-check; never raises.

    When the primary backend fails (any code except request errors) and a fallback is
    given, the fallback plans with the remaining budget plus its own ``timeout``; the
    result then carries ``fallback_used=True`` and the fallback's id, and keeps the
    primary's ``raw_output`` and failure message in ``info``.
    """
    t0 = time.monotonic()
    log = on_log or (lambda _msg: None)
    if not (math.isfinite(timeout) and timeout > 0.0):
        return PlanResult(error=ErrorCode.INVALID_REQUEST, planner_id=planner.id,
                          message=f'deadline must be > 0 s, got {timeout}')
    try:
        validate_problem(problem)
    except PlanningError as exc:
        res = PlanResult(error=exc.code, message=exc.message, planner_id=planner.id,
                         planning_time=time.monotonic() - t0)
        res.report = attribute(res, problem, planner.id, planner)
        return res
    result = _run_one(planner, problem, timeout)
    if not result.ok and fallback is not None:
        log(f'planner {planner.id!r} failed ({result.error.name}: {result.message}); '
            f'falling back to {fallback.id!r}')
        fb = _run_one(fallback, problem, timeout)
        fb.fallback_used = True
        fb.raw_output = result.raw_output
        fb.info['primary_error'] = result.error.name
        fb.info['primary_message'] = result.message
        fb.info['primary_waypoints'] = result.waypoints
        if not fb.ok:
            fb.message = f'{result.message}; fallback {fallback.id!r}: {fb.message}'
        result = fb
    result.planning_time = time.monotonic() - t0
    used = fallback if result.fallback_used else planner
    result.report = attribute(result, problem, planner.id,
                              getattr(used, 'inner', used))
    return result


_BUSY_GUARD = threading.Lock()


def _busy_lock(planner: Planner) -> threading.Lock:
    """The lock a backend holds while it plans (also while an abandoned query runs on)."""
    with _BUSY_GUARD:
        lock = planner.__dict__.get('_fmp_busy')
        if lock is None:
            lock = planner.__dict__['_fmp_busy'] = threading.Lock()
        return lock


def _plan_with_deadline(planner: Planner, problem: PlanningProblem,
                        deadline: Deadline) -> PlanResult:
    """``planner.plan`` on its own thread, abandoned when it overruns the deadline.

    Backends poll the deadline where they can, but a model call, an HTTP read or a
    parser can block; the caller must still get ``TIMEOUT`` on time. An abandoned
    query keeps the backend busy until it returns, so the next query on the same
    backend waits for it (within its own deadline) instead of running concurrently.
    """
    lock = _busy_lock(planner)
    if not lock.acquire(timeout=max(0.0, deadline.remaining())):
        raise PlanningError(ErrorCode.TIMEOUT,
                            f'{planner.id} is still busy with an abandoned query; no '
                            f'answer within the {deadline.seconds:.3f} s deadline')
    box: dict[str, Any] = {}
    done = threading.Event()

    def work():
        try:
            box['result'] = planner.plan(problem, deadline)
        except BaseException as exc:  # noqa: BLE001 - re-raised in the caller
            box['error'] = exc
        finally:
            lock.release()
            done.set()

    threading.Thread(target=work, name=f'plan-{planner.id}', daemon=True).start()
    if not done.wait(max(0.0, deadline.remaining()) + DEADLINE_SLACK):
        raise PlanningError(ErrorCode.TIMEOUT,
                            f'{planner.id} did not answer within its {deadline.seconds:.3f} s '
                            'deadline (abandoned)')
    if 'error' in box:
        raise box['error']
    return box['result']


def _run_one(planner: Planner, problem: PlanningProblem, timeout: float) -> PlanResult:
    deadline = Deadline(timeout)
    checker = problem.checker()
    raw = ''
    waypoints: list = []
    try:
        res = _plan_with_deadline(planner, problem, deadline)
        raw = res.raw_output
        waypoints = list(res.waypoints or res.path)
        if deadline.expired():
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'{planner.id} exceeded its {timeout:.3f} s deadline')
        if res.error != ErrorCode.NONE:
            raise PlanningError(res.error, res.message, raw)
        dense = finalize_path(problem, res.path or res.waypoints, checker)
        res.path = dense
        res.waypoints = [tuple(map(float, w)) for w in waypoints]
        res.planner_id = res.planner_id or planner.id
        res.planning_time = deadline.elapsed()
        return res
    except PlanningError as exc:
        return PlanResult(error=exc.code, message=exc.message, planner_id=planner.id,
                          raw_output=exc.raw_output or raw, waypoints=waypoints,
                          planning_time=deadline.elapsed())
    except Exception as exc:  # a backend bug must not take the node down
        return PlanResult(error=ErrorCode.NO_VALID_PATH, planner_id=planner.id,
                          message=f'{planner.id} raised {type(exc).__name__}: {exc}',
                          raw_output=raw, planning_time=deadline.elapsed())
