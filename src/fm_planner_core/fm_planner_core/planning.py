"""The one planner interface: problem in, checked result (or typed failure) out.

Every backend (classical grid/sampling planners, the exact visibility planner, LLM
and VLM backends) implements :class:`Planner`. Backends are selected by a string id
through :func:`create_planner`, like nav2's planner plugins; the registry maps ids to
``module:Class`` strings so that heavy dependencies (torch, transformers, HTTP
clients) are imported only when that backend is chosen.

:func:`run_planner` is the only way callers should plan: it validates the request,
enforces the deadline, catches backend exceptions and re-checks every returned path
with the shared :class:`~fm_planner_core.geometry.CollisionChecker`.
"""

from __future__ import annotations

import enum
import importlib
import math
import time
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Mapping, Sequence

from .geometry import (Bounds, Box, CollisionChecker, DEFAULT_CLEARANCE, interpolate,
                       is_finite_point, path_length)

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
    """

    start: Waypoint
    goal: Waypoint
    obstacles: tuple[Box, ...] = ()
    bounds: Bounds = field(default_factory=Bounds)
    clearance: float = DEFAULT_CLEARANCE
    mode: str = 'surface'
    step: float = 0.5

    def __post_init__(self):
        object.__setattr__(self, 'obstacles', tuple(self.obstacles))
        object.__setattr__(self, 'start', _as_tuple(self.start))
        object.__setattr__(self, 'goal', _as_tuple(self.goal))

    def checker(self) -> CollisionChecker:
        return CollisionChecker(self.obstacles, self.bounds, self.clearance, self.mode)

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

    @property
    def ok(self) -> bool:
        return self.error == ErrorCode.NONE and len(self.path) >= 2

    @property
    def length(self) -> float:
        return path_length(self.path)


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

    def __init__(self, **params):
        self.params = dict(params)

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        raise NotImplementedError


#: id -> "module:Class". Backends of other packages are added here by name so that
#: their modules (and heavy dependencies) load only on first use.
PLANNER_REGISTRY: dict[str, str] = {
    'astar': 'fm_planner_core.planners.grid:AStarPlanner',
    'rrt': 'fm_planner_core.planners.rrt:RRTPlanner',
    'greedy': 'fm_planner_core.planners.grid:GreedyPlanner',
    'visibility': 'fm_planner_core.planners.visibility:VisibilityPlanner',
    'llm_local': 'fm_planner_llm.backends.local:LocalLLMPlanner',
    'llm_openai': 'fm_planner_llm.backends.openai_backend:OpenAIPlanner',
    'vlm_openai': 'fm_planner_llm.backends.openai_backend:VLMPlanner',
}


def available_planners() -> list[str]:
    return sorted(PLANNER_REGISTRY)


def create_planner(planner_id: str, **params) -> Planner:
    """Instantiate a backend by id; typed errors for unknown ids and missing deps."""
    spec = PLANNER_REGISTRY.get(planner_id)
    if spec is None:
        raise PlanningError(ErrorCode.UNKNOWN_PLANNER,
                            f'unknown planner {planner_id!r}; known: '
                            f'{", ".join(available_planners())}')
    module_name, _, cls_name = spec.partition(':')
    try:
        cls = getattr(importlib.import_module(module_name), cls_name)
    except (ImportError, AttributeError) as exc:
        raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                            f'planner {planner_id!r} is unavailable: {exc}') from exc
    try:
        return cls(**params)
    except PlanningError:
        raise
    except Exception as exc:  # a backend that cannot start (missing model, bad params)
        raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                            f'planner {planner_id!r} failed to initialise: {exc}') from exc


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
    checker = problem.checker()
    for name, p in (('start', problem.start), ('goal', problem.goal)):
        if not checker.in_bounds(p):
            raise PlanningError(ErrorCode.OUT_OF_BOUNDS,
                                f'{name} {tuple(round(v, 3) for v in p)} is outside the '
                                f'workspace {problem.bounds.to_dict()}')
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
        return PlanResult(error=exc.code, message=exc.message, planner_id=planner.id,
                          planning_time=time.monotonic() - t0)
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
    return result


def _run_one(planner: Planner, problem: PlanningProblem, timeout: float) -> PlanResult:
    deadline = Deadline(timeout)
    checker = problem.checker()
    raw = ''
    waypoints: list = []
    try:
        res = planner.plan(problem, deadline)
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


def problem_from_dict(d: Mapping[str, Any], **overrides) -> PlanningProblem:
    """Build a problem from a scenario-style mapping (start, goal, obstacles, bounds)."""
    from .geometry import boxes_from_iterable
    kw = dict(start=tuple(d['start']), goal=tuple(d['goal']),
              obstacles=tuple(boxes_from_iterable(d.get('obstacles', ()))),
              bounds=Bounds.from_dict(d['bounds']) if 'bounds' in d else Bounds())
    for key in ('clearance', 'mode', 'step'):
        if key in d:
            kw[key] = d[key]
    kw.update(overrides)
    return PlanningProblem(**kw)
