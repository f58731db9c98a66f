"""Ground-truth judgement of a flight: collisions, arrival, flown length, clearance (pure).

Works in the map frame (ENU) with the scenario's true boxes and the shared
:class:`fm_planner_core.geometry.CollisionChecker` distances. The vehicle body is a
sphere of ``vehicle_radius`` around its centre: it *collides* when a box surface is
closer than the radius (or, with ``bounds_are_walls``, when its centre leaves the
workspace), and it *arrives* when its centre comes within ``arrival_tolerance`` of the
goal after take-off. A collision is final and overrides an earlier arrival.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, Mapping, Optional, Sequence

from fm_planner_core.geometry import Bounds, Box, CollisionChecker


class Outcome(IntEnum):
    """fm_planner_msgs/MissionReport.RESULT_*."""

    IN_PROGRESS = 0
    ARRIVED = 1
    COLLISION = 2
    TIMEOUT = 3


# Looked up once: an enum member's attribute access costs ~0.1 us, at 250 Hz per sample.
_IN_PROGRESS, _COLLISION = Outcome.IN_PROGRESS, Outcome.COLLISION


@dataclass(frozen=True)
class Report:
    """The judgement so far; numbers are frozen at the moment of a final result.

    Attributes:
        result: the outcome.
        detail: human-readable description.
        elapsed: time since take-off [s].
        path_length: flown length since take-off [m].
        min_clearance: smallest body-to-obstacle distance so far [m] (inf: no obstacles).
        obstacle_id: the obstacle hit (collision only).
        position: vehicle centre at the event (map, ENU) [m].
    """

    result: Outcome = Outcome.IN_PROGRESS
    detail: str = ''
    elapsed: float = 0.0
    path_length: float = 0.0
    min_clearance: float = math.inf
    obstacle_id: str = ''
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def log_line(self) -> str:
        """One line for the log: what benchmarks grep for."""
        x, y, z = self.position
        if self.result == Outcome.COLLISION:
            what = self.obstacle_id or 'the workspace boundary'
            return (f'SIM REPORT: COLLISION with {what} at ({x:.2f}, {y:.2f}, {z:.2f}) '
                    f't={self.elapsed:.2f} pl={self.path_length:.2f} '
                    f'min_clearance={self.min_clearance:.3f}')
        return (f'SIM REPORT: {self.result.name} t={self.elapsed:.2f} pl={self.path_length:.2f} '
                f'min_clearance={self.min_clearance:.3f} at ({x:.2f}, {y:.2f}, {z:.2f})')


class GroundTruth:
    """Judges a flight from the true vehicle position, sample by sample.

    Args:
        obstacles: the scenario's true boxes (map frame).
        goal: goal position (map) [m], or None for no arrival detection.
        bounds: workspace; used only when ``bounds_are_walls``.
        vehicle_radius: body radius [m] (QAV250: 0.2 m incl. propellers).
        arrival_tolerance: arrival distance to the goal [m].
        arrival_mode: ``"xy"`` (horizontal distance) or ``"xyz"``.
        bounds_are_walls: leaving ``bounds`` (by more than ``bounds_tolerance``) counts
            as a collision.
        liftoff_height: height [m] above which the vehicle counts as airborne.
        timeout: TIMEOUT when not arrived this long after take-off [s] (0 = never).
    """

    TRACE_PERIOD = 0.05   #: [s] sim time between samples of :attr:`trace`

    #: The simulator config's ``ground_truth`` keys (config/sim.yaml) and their types.
    CONFIG_KEYS = {'vehicle_radius': float, 'arrival_tolerance': float, 'arrival_mode': str,
                   'bounds_are_walls': bool, 'bounds_tolerance': float, 'timeout': float}

    def __init__(self, obstacles: Sequence[Box], goal: Optional[Sequence[float]] = None,
                 bounds: Optional[Bounds] = None, vehicle_radius: float = 0.2,
                 arrival_tolerance: float = 0.3, arrival_mode: str = 'xy',
                 bounds_are_walls: bool = True, bounds_tolerance: float = 0.1,
                 liftoff_height: float = 0.05, timeout: float = 0.0):
        if not (math.isfinite(vehicle_radius) and vehicle_radius >= 0.0):
            raise ValueError(f'vehicle_radius must be >= 0, got {vehicle_radius}')
        if not (math.isfinite(arrival_tolerance) and arrival_tolerance > 0.0):
            raise ValueError(f'arrival_tolerance must be > 0, got {arrival_tolerance}')
        if arrival_mode not in ('xy', 'xyz'):
            raise ValueError(f"arrival_mode must be 'xy' or 'xyz', got {arrival_mode!r}")
        self.obstacles = tuple(obstacles)
        self.checker = CollisionChecker(self.obstacles, bounds=None, clearance=vehicle_radius)
        self.goal = None if goal is None else tuple(float(v) for v in goal)
        self.bounds = bounds
        self.radius = float(vehicle_radius)
        self.tol = float(arrival_tolerance)
        self.mode = arrival_mode
        self.walls = bool(bounds_are_walls) and bounds is not None
        self.bounds_tol = float(bounds_tolerance)
        self.liftoff_height = float(liftoff_height)
        if not (math.isfinite(timeout) and timeout >= 0.0):
            raise ValueError(f'timeout must be >= 0, got {timeout}')
        self.timeout = float(timeout)
        self.takeoff_time: Optional[float] = None
        self.length = 0.0
        self.min_clearance = math.inf
        self._last: Optional[tuple[float, float, float]] = None
        # Skipping exact distances (see update): the nearest-box distance [m] at the
        # sample ``_near_at``, and ``_wall_slack`` [m] how far inside the bounds (plus
        # their tolerance) ``_wall_at`` lay; None: compute at the next sample.
        self._near_at: Optional[tuple[float, float, float]] = None
        self._near_d = 0.0
        self._wall_at: Optional[tuple[float, float, float]] = None
        self._wall_slack = 0.0
        self._report = Report()
        self.now = 0.0
        #: The true trajectory, one ``(t [s], x, y, z [m, map ENU])`` per
        #: :attr:`TRACE_PERIOD` of sim time: what a judge compares flights by (an
        #: observer's subscription drops samples under load; this never does).
        self.trace: list[tuple[float, float, float, float]] = []

    @classmethod
    def from_config(cls, section: Mapping[str, Any], scenario,
                    bounds: Optional[Bounds] = None, **overrides) -> 'GroundTruth':
        """The judge of ``scenario`` (a :class:`fm_planner_core.scenarios.Scenario`: its
        true boxes, goal and bounds) with the settings of a simulator config's
        ``ground_truth`` ``section`` (:data:`CONFIG_KEYS`). ``bounds`` replaces the
        scenario's; ``overrides`` (constructor keywords, e.g. ``arrival_tolerance``)
        replace the section's values."""
        kw = {k: conv(section[k]) for k, conv in cls.CONFIG_KEYS.items()}
        kw.update(overrides)
        return cls(scenario.obstacles, scenario.goal,
                   scenario.bounds if bounds is None else bounds, **kw)

    @property
    def report(self) -> Report:
        """The current report (live numbers while in progress)."""
        if self._report.result != Outcome.IN_PROGRESS:
            return self._report
        return Report(Outcome.IN_PROGRESS, 'flying' if self.takeoff_time is not None
                      else 'waiting for take-off', self.elapsed, self.length,
                      self.min_clearance, '', self._last or (0.0, 0.0, 0.0))

    @property
    def elapsed(self) -> float:
        return 0.0 if self.takeoff_time is None else self.now - self.takeoff_time

    #: [m] margin for rounding in the lower bounds of :meth:`update` (their terms are
    #: below 1e3 m and exact to ~1e-13 m): a sample closer to a decision than this is
    #: decided exactly.
    SKIP_MARGIN = 1e-9

    def update(self, t: float, pos_enu: Sequence[float]) -> Optional[Report]:
        """Take one sample at sim time ``t`` [s]; returns the report when the result changes.

        The nearest-box distance and the bounds test are the judge's cost at 250 Hz, and
        most samples cannot change their outcome: a distance changes by at most how far
        the vehicle moved, so while the last exact distance minus the distance moved
        since keeps the clearance above zero and above :attr:`min_clearance` (after
        take-off; only a collision counts before), the exact distance is not needed;
        likewise the bounds while the vehicle is provably inside. ``min_clearance``, the
        collision sample and its report are exactly those of computing every sample.
        """
        p = (float(pos_enu[0]), float(pos_enu[1]), float(pos_enu[2]))
        self.now = t
        trace = self.trace
        if not trace or t - trace[-1][0] >= self.TRACE_PERIOD - 1e-9:
            trace.append((t, *p))
        takeoff_time, last = self.takeoff_time, self._last
        if takeoff_time is None and p[2] > self.liftoff_height:
            self.takeoff_time = takeoff_time = t
            last = p
        if takeoff_time is not None and last is not None:
            self.length += math.dist(p, last)
        self._last = p
        near_at = self._near_at
        if near_at is not None:
            # Lower bound of the clearance [m] from the last exact distance.
            lb = self._near_d - math.dist(p, near_at) - self.radius - self.SKIP_MARGIN
            if not (lb > 0.0 and (takeoff_time is None or lb > self.min_clearance)):
                near_at = None  # (also where lb is nan)
        if near_at is None:
            i, d = self.checker.nearest(p)
            self._near_at, self._near_d = p, d
            clearance = d - self.radius
            if i >= 0 and (takeoff_time is not None or clearance < 0.0):
                self.min_clearance = min(self.min_clearance, clearance)
        else:
            clearance = math.inf  # not needed: provably >= 0 and no new minimum
        result = self._report.result
        if result == _COLLISION:
            return None
        if clearance < 0.0:
            oid = self.obstacles[i].id or f'#{i}'
            self._report = Report(Outcome.COLLISION,
                                  f'body touched obstacle {oid} (penetration '
                                  f'{-clearance:.3f} m)', self.elapsed, self.length,
                                  self.min_clearance, oid, p)
            return self._report
        if self.walls and not self._inside_bounds(p):
            self._report = Report(Outcome.COLLISION, 'left the workspace bounds', self.elapsed,
                                  self.length, self.min_clearance, '', p)
            return self._report
        if result == _IN_PROGRESS and self.goal is not None and takeoff_time is not None:
            g = self.goal
            dist = (math.hypot(p[0] - g[0], p[1] - g[1]) if self.mode == 'xy'
                    else math.dist(p, g))
            if dist <= self.tol:
                self._report = Report(Outcome.ARRIVED, f'within {dist:.2f} m of the goal',
                                      self.elapsed, self.length, self.min_clearance, '', p)
                return self._report
        if (result == _IN_PROGRESS and self.timeout > 0.0
                and takeoff_time is not None and self.elapsed >= self.timeout):
            self._report = Report(Outcome.TIMEOUT, f'not arrived {self.timeout:.1f} s after '
                                  'take-off', self.elapsed, self.length, self.min_clearance,
                                  '', p)
            return self._report
        return None

    def _inside_bounds(self, p: tuple[float, float, float]) -> bool:
        """``bounds.contains(p, tol=bounds_tolerance)``, asked only when the slack
        [m] measured at an earlier sample, less the distance moved since, does not
        prove it."""
        at = self._wall_at
        if at is not None and self._wall_slack - math.dist(p, at) > self.SKIP_MARGIN:
            return True
        inside = self.bounds.contains(p, tol=self.bounds_tol)
        if inside:
            self._wall_at, self._wall_slack = p, self.bounds.margin(p) + self.bounds_tol
        else:
            self._wall_at = None
        return inside
