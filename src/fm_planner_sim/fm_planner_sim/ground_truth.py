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

    def update(self, t: float, pos_enu: Sequence[float]) -> Optional[Report]:
        """Take one sample at sim time ``t`` [s]; returns the report when the result changes."""
        p = (float(pos_enu[0]), float(pos_enu[1]), float(pos_enu[2]))
        self.now = t
        if not self.trace or t - self.trace[-1][0] >= self.TRACE_PERIOD - 1e-9:
            self.trace.append((t, *p))
        if self.takeoff_time is None and p[2] > self.liftoff_height:
            self.takeoff_time = t
            self._last = p
        if self.takeoff_time is not None and self._last is not None:
            self.length += math.dist(p, self._last)
        self._last = p
        i, d = self.checker.nearest(p)
        clearance = d - self.radius
        if i >= 0 and (self.takeoff_time is not None or clearance < 0.0):
            self.min_clearance = min(self.min_clearance, clearance)
        result = self._report.result
        if result == Outcome.COLLISION:
            return None
        if clearance < 0.0:
            oid = self.obstacles[i].id or f'#{i}'
            self._report = Report(Outcome.COLLISION,
                                  f'body touched obstacle {oid} (penetration '
                                  f'{-clearance:.3f} m)', self.elapsed, self.length,
                                  self.min_clearance, oid, p)
            return self._report
        if self.walls and not self.bounds.contains(p, tol=self.bounds_tol):
            self._report = Report(Outcome.COLLISION, 'left the workspace bounds', self.elapsed,
                                  self.length, self.min_clearance, '', p)
            return self._report
        if (result == Outcome.IN_PROGRESS and self.goal is not None
                and self.takeoff_time is not None):
            g = self.goal
            dist = (math.hypot(p[0] - g[0], p[1] - g[1]) if self.mode == 'xy'
                    else math.dist(p, g))
            if dist <= self.tol:
                self._report = Report(Outcome.ARRIVED, f'within {dist:.2f} m of the goal',
                                      self.elapsed, self.length, self.min_clearance, '', p)
                return self._report
        if (result == Outcome.IN_PROGRESS and self.timeout > 0.0
                and self.takeoff_time is not None and self.elapsed >= self.timeout):
            self._report = Report(Outcome.TIMEOUT, f'not arrived {self.timeout:.1f} s after '
                                  'take-off', self.elapsed, self.length, self.min_clearance,
                                  '', p)
            return self._report
        return None
