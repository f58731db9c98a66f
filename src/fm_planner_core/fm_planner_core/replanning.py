"""The replanning policy of the planner server (pure Python, injected clock, no rclpy).

Given the path being flown, the vehicle position, the latest obstacle set and the
time, :class:`ReplanPolicy` decides what the planner server does next:

* ``KEEP``: the rest of the path (from the vehicle onwards) is still clear;
* ``REPLAN_NOW``: newer obstacles invalidate it, plan again at once;
* ``REPLAN_LATER``: invalidated, but the last replan was less than
  ``replan_min_interval`` ago (rate limit against detection jitter); ``due`` says when.
  A violation within ``urgent_distance`` of path ahead only waits ``urgent_interval``:
  waiting longer would mean flying on towards the obstacle (the executor's own safety
  monitor brakes meanwhile, whatever the planner does);
* ``GOAL_REACHED`` / ``GOAL_ABANDONED``: stop planning for this goal.

When a plan from the vehicle fails because the vehicle is already inside a late-seen
obstacle's margin (``START_IN_COLLISION``), :meth:`ReplanPolicy.recovery` says how to
go on, in this order: ``ESCAPE`` (back out along the shortest straight heading that
restores the clearance without getting closer, then plan from there), plan with the
clearance the vehicle still has (``REDUCED``, never below ``min_replan_clearance``),
else ``HOLD``: publish an empty path (the executor holds) and retry every
``replan_min_interval``.

All times are seconds of the injected clock (monotonic wall time in the node, or a
synthetic timeline in tests).
"""

from __future__ import annotations

import enum
import math
import time
from dataclasses import dataclass, field, replace
from typing import Callable, Sequence

from .escape import escape_point
from .geometry import (DEFAULT_BOUNDS_CLEARANCE, Bounds, Box, CollisionChecker, Violation,
                       path_length)

Point = tuple[float, float, float]


class Action(enum.Enum):
    KEEP = 'keep'
    REPLAN_NOW = 'replan_now'
    REPLAN_LATER = 'replan_later'
    ESCAPE = 'escape'
    REDUCED = 'reduced'
    HOLD = 'hold'
    GOAL_REACHED = 'goal_reached'
    GOAL_ABANDONED = 'goal_abandoned'


@dataclass(frozen=True)
class Decision:
    """What to do; ``reason`` is for the log, ``due`` [s] for REPLAN_LATER, ``point``
    for ESCAPE (where to back out to), ``clearance`` [m] for REDUCED."""

    action: Action
    reason: str = ''
    due: float = 0.0
    point: Point | None = None
    clearance: float = 0.0


@dataclass(frozen=True)
class ReplanConfig:
    """Parameters of the policy (the planner server fills them from its parameters).

    Attributes:
        clearance: required clearance [m] (see ``mode``).
        mode: ``'surface'`` or ``'center'``.
        bounds: the workspace.
        replan_tolerance: the path counts as invalid only when it passes closer than
            ``clearance - replan_tolerance`` [m] (jitter of a few cm must not replan).
        replan_min_interval: minimum time between two replans [s].
        urgent_distance: violations closer than this along the path [m] ...
        urgent_interval: ... wait at most this long [s].
        goal_tolerance: horizontal distance to the goal [m] at which it is reached.
        min_replan_clearance: the lowest clearance a REDUCED replan may use [m].
        escape_distance: the longest ESCAPE leg [m] (0 = never escape).
        bounds_clearance: how far the vehicle centre keeps inside every face [m].
    """

    clearance: float = 0.7
    mode: str = 'surface'
    bounds: Bounds = field(default_factory=Bounds)
    replan_tolerance: float = 0.1
    replan_min_interval: float = 1.0
    urgent_distance: float = 2.5
    urgent_interval: float = 0.2
    goal_tolerance: float = 0.3
    min_replan_clearance: float = 0.35
    escape_distance: float = 2.0
    bounds_clearance: float = DEFAULT_BOUNDS_CLEARANCE


def closest_segment(path: Sequence[Sequence[float]], p: Sequence[float]) -> int:
    """Index k of the path segment (k, k+1) closest to point ``p`` (0 for < 2 points)."""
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


def remaining_violation(path: Sequence[Point], vehicle: Point, obstacles: Sequence[Box],
                        config: ReplanConfig) -> tuple[Violation, float] | None:
    """First violation of the path still ahead (vehicle -> rest), and its distance
    along the path from the vehicle [m]; None when it is clear.

    Inside the margin (escaping, or an obstacle seen late) the leg from the vehicle to
    the next path point is fine as long as it never gets closer than the vehicle is
    now; the rest of the path must have the full clearance (minus the tolerance). The
    envelope likewise: a vehicle nearer a face than the bounds clearance (taking off
    from the floor, landing) may fly its leg as long as it gets no nearer to a face.
    """
    if len(path) < 2:
        return None
    k = closest_segment(path, vehicle)
    rest = [tuple(p) for p in path[k + 1:]]
    clearance = max(0.0, config.clearance - config.replan_tolerance)
    checker = CollisionChecker(obstacles, config.bounds, clearance, config.mode,
                               config.bounds_clearance)
    have = CollisionChecker(obstacles, config.bounds, 0.0,
                            config.mode).point_clearance(vehicle)
    face = math.inf if config.bounds is None else config.bounds.margin(vehicle)
    if (have < clearance or face < checker.bounds_clearance) and rest:
        leg = CollisionChecker(obstacles, config.bounds,
                               clearance if have >= clearance else max(0.0, have - 0.01),
                               config.mode,
                               min(checker.bounds_clearance, max(0.0, face - 0.01)))
        bad = leg.first_violation([tuple(vehicle), rest[0]])
        if bad is None:
            bad = checker.first_violation(rest)
            bad = None if bad is None else replace(bad, segment=bad.segment + 1)
    else:
        bad = checker.first_violation([tuple(vehicle)] + rest)
    if bad is None:
        return None
    ahead = path_length([tuple(vehicle)] + rest[:bad.segment])
    return bad, ahead


class ReplanPolicy:
    """Keeps the goal, the path being flown and the replan timing; decides (see module)."""

    def __init__(self, config: ReplanConfig, clock: Callable[[], float] = time.monotonic):
        self.config = config
        self.clock = clock
        self.goal: Point | None = None
        self.path: list[Point] = []
        self.last_replan = -math.inf
        self.pending = ''          # reason of a deferred replan ('' = none)
        self.holding = False       # an empty path was published for this goal

    # -- goal and path bookkeeping -------------------------------------------------------
    def set_goal(self, goal: Point) -> None:
        self.goal, self.path, self.pending, self.holding = tuple(goal), [], '', False

    def clear_goal(self) -> None:
        self.goal, self.path, self.pending, self.holding = None, [], '', False

    def plan_done(self, ok: bool, path: Sequence[Point], replan: bool) -> Decision:
        """Record a finished plan for the goal; HOLD (once) after a failed replan."""
        self.last_replan = self.clock()
        if ok:
            self.path, self.holding, self.pending = [tuple(p) for p in path], False, ''
            return Decision(Action.KEEP, 'new path')
        if not replan:
            # Nothing was published for this goal yet: try again (obstacle estimates
            # improve), without a hold (the vehicle is not flying a path for it).
            self.pending = 'retry: no path for the goal yet'
            return Decision(Action.KEEP, 'no path for the new goal')
        # The path being flown is known to be unsafe and there is no new one: the
        # vehicle must hold (an empty path), and the planner keeps trying.
        self.path = []
        self.pending = 'retry after a failed replan'
        if self.holding:
            return Decision(Action.KEEP, 'still holding')
        self.holding = True
        return Decision(Action.HOLD, 'replan failed: no safe path')

    # -- decisions -------------------------------------------------------------------------
    def goal_status(self, vehicle: Point | None) -> Decision | None:
        """GOAL_REACHED when the vehicle is within goal_tolerance of the goal, horizontally
        (plans fly at the goal's altitude; a landed vehicle at the goal has arrived)."""
        if self.goal is None:
            return Decision(Action.GOAL_ABANDONED, 'no goal')
        if vehicle is not None and math.dist(vehicle[:2], self.goal[:2]) \
                <= self.config.goal_tolerance:
            return Decision(Action.GOAL_REACHED, 'vehicle at the goal')
        return None

    def assess(self, vehicle: Point | None, obstacles: Sequence[Box]) -> Decision:
        """After new obstacles (or a pose): keep the path, or when to replan."""
        status = self.goal_status(vehicle)
        if status is not None:
            return status
        if vehicle is None:
            return Decision(Action.KEEP, 'no vehicle pose yet')
        if not self.path:
            if self.pending:
                return self._rate_limited(self.pending, urgent=False)
            return Decision(Action.KEEP, 'no path')
        hit = remaining_violation(self.path, vehicle, obstacles, self.config)
        if hit is None:
            self.pending = ''
            return Decision(Action.KEEP, 'path clear')
        violation, ahead = hit
        reason = f'new obstacles invalidate the current path ({violation})'
        return self._rate_limited(reason, urgent=ahead <= self.config.urgent_distance)

    def poll(self, vehicle: Point | None) -> Decision:
        """Timer: a deferred replan that has become due."""
        status = self.goal_status(vehicle)
        if status is not None:
            return status
        if not self.pending:
            return Decision(Action.KEEP, 'nothing pending')
        return self._rate_limited(self.pending, urgent=False)

    def _rate_limited(self, reason: str, urgent: bool) -> Decision:
        interval = self.config.replan_min_interval
        if urgent:  # still bounded, so detection jitter cannot replan at camera rate
            interval = min(interval, self.config.urgent_interval)
        due = self.last_replan + interval
        if self.clock() < due:
            self.pending = reason
            return Decision(Action.REPLAN_LATER, reason, due=due)
        self.pending = ''
        return Decision(Action.REPLAN_NOW, reason)

    def recovery(self, start: Point, obstacles: Sequence[Box], tried: Sequence[Action] = ()
                 ) -> Decision:
        """After START_IN_COLLISION: the next thing to try (ESCAPE, REDUCED, HOLD).

        ``tried`` lists the recoveries that already failed for this start.
        """
        c = self.config
        if Action.ESCAPE not in tried and c.escape_distance > 0.0 and self.goal is not None:
            esc = escape_point(start, obstacles, c.clearance, c.bounds, c.mode, self.goal,
                               max_distance=c.escape_distance)
            if esc is not None and tuple(esc) != tuple(start):
                return Decision(Action.ESCAPE, f'escaping {math.dist(start, esc):.2f} m to '
                                'full clearance', point=tuple(float(v) for v in esc))
        if Action.REDUCED not in tried:
            have = CollisionChecker(obstacles, c.bounds, 0.0, c.mode).point_clearance(start) \
                - 0.02
            if have >= c.min_replan_clearance:
                return Decision(Action.REDUCED, f'vehicle is {have + 0.02:.2f} m from the '
                                'nearest obstacle', clearance=min(c.clearance, have))
        return Decision(Action.HOLD, 'no escape and no reduced-clearance plan')
