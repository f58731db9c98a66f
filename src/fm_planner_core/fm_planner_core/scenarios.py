"""Scenario files (the paper's S1/S2/4-/5-obstacle and physical T1-T3) and a seeded generator.

A scenario is a YAML mapping::

    name: s1
    start: [x, y, z]          # [m], map frame (ENU)
    goal: [x, y, z]
    bounds: {x: [lo, hi], y: [lo, hi], z: [lo, hi]}
    obstacles:
      - {id: o1, center: [x, y, z], size: [sx, sy, sz]}
    paper: {...}              # the paper's reported numbers, for tables

``load_scenario`` accepts a shipped name (``s1``) or a path to a user's YAML file.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import yaml

from .geometry import Bounds, Box, CollisionChecker, DEFAULT_CLEARANCE, boxes_from_iterable
from .planning import PlanningProblem

SCENARIO_DIR = Path(__file__).with_name('scenarios')
#: Paper scenarios in the order of its tables.
PAPER_SCENARIOS = ('s1', 's2', 'obs4', 'obs5')
PHYSICAL_TASKS = ('t1', 't2', 't3')


@dataclass(frozen=True)
class Scenario:
    """Start, goal, obstacles and bounds of one planning/flight task [m]."""

    name: str
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    obstacles: tuple[Box, ...]
    bounds: Bounds = field(default_factory=Bounds)
    description: str = ''
    paper: dict = field(default_factory=dict)
    seed: int | None = None

    def problem(self, clearance: float = DEFAULT_CLEARANCE, mode: str = 'surface',
                step: float = 0.5) -> PlanningProblem:
        return PlanningProblem(self.start, self.goal, self.obstacles, self.bounds,
                               clearance=clearance, mode=mode, step=step)

    def to_dict(self) -> dict[str, Any]:
        d = {'name': self.name, 'description': self.description,
             'start': list(self.start), 'goal': list(self.goal),
             'bounds': self.bounds.to_dict(),
             'obstacles': [o.to_dict() for o in self.obstacles]}
        if self.paper:
            d['paper'] = dict(self.paper)
        if self.seed is not None:
            d['seed'] = self.seed
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> 'Scenario':
        for key in ('start', 'goal', 'obstacles'):
            if key not in d:
                raise ValueError(f'scenario lacks {key!r}')
        return cls(name=str(d.get('name', 'unnamed')),
                   start=tuple(float(v) for v in d['start']),
                   goal=tuple(float(v) for v in d['goal']),
                   obstacles=tuple(boxes_from_iterable(d['obstacles'])),
                   bounds=Bounds.from_dict(d.get('bounds', {})),
                   description=str(d.get('description', '')),
                   paper=dict(d.get('paper') or {}), seed=d.get('seed'))


def list_scenarios() -> list[str]:
    """Names of the shipped scenarios."""
    return sorted(p.stem for p in SCENARIO_DIR.glob('*.yaml'))


def load_scenario(name_or_path: str | os.PathLike) -> Scenario:
    """Load a shipped scenario by name or a YAML file by path."""
    p = Path(name_or_path)
    if not p.suffix:
        p = SCENARIO_DIR / f'{name_or_path}.yaml'
    if not p.is_file():
        raise FileNotFoundError(f'no scenario {name_or_path!r}; shipped: '
                                f'{", ".join(list_scenarios())}')
    with open(p, encoding='utf-8') as f:
        return Scenario.from_dict(yaml.safe_load(f))


def save_scenario(scenario: Scenario, path: str | os.PathLike) -> None:
    with open(path, 'w', encoding='utf-8') as f:
        yaml.safe_dump(scenario.to_dict(), f, sort_keys=False)


def random_scenario(seed: int, n_obstacles: int | Sequence[int] = (2, 8),
                    bounds: Bounds | None = None,
                    obstacle_size: float | tuple[float, float] = 1.0,
                    clearance: float = DEFAULT_CLEARANCE, altitude: float = 0.5,
                    min_start_goal: float = 8.0, max_tries: int = 1000) -> Scenario:
    """A seeded random scenario on the paper's workspace.

    Obstacles are ``obstacle_size`` cubes resting on the floor, placed without
    overlapping each other (they may block routes; feasibility of a *path* is the
    planners' business, not guaranteed here). Start and goal are drawn in free space
    (``clearance`` from every obstacle), at least ``min_start_goal`` [m] apart, with
    start in the upper and goal in the lower part of the workspace like the paper's.

    Args:
        seed: RNG seed; the same seed gives the same scenario.
        n_obstacles: a count or an inclusive (lo, hi) range.
        obstacle_size: cube edge [m], or a (lo, hi) range each cube's edge is drawn
            from (uniform; then the draws differ from the fixed-size ones).
    """
    rng = np.random.default_rng(seed)
    b = bounds or Bounds()
    if isinstance(n_obstacles, int):
        n = n_obstacles
    else:
        n = int(rng.integers(n_obstacles[0], n_obstacles[1] + 1))
    ranged = not isinstance(obstacle_size, (int, float))
    z = min(max(altitude, b.zmin), b.zmax)
    for _ in range(max_tries):
        boxes: list[Box] = []
        tries = 0
        while len(boxes) < n and tries < 200 * max(n, 1):
            tries += 1
            size = (round(float(rng.uniform(*obstacle_size)), 2) if ranged
                    else float(obstacle_size))
            half = 0.5 * size
            cx = rng.uniform(b.xmin + half, b.xmax - half)
            cy = rng.uniform(b.ymin + 2.0 + half, b.ymax - 2.0 - half)
            if any(abs(cx - o.center[0]) < half + 0.5 * o.size[0] + 0.2 and
                   abs(cy - o.center[1]) < half + 0.5 * o.size[1] + 0.2 for o in boxes):
                continue
            boxes.append(Box((round(cx, 2), round(cy, 2), half),
                             (size,) * 3, id=f'o{len(boxes) + 1}'))
        if len(boxes) < n:
            continue
        checker = CollisionChecker(boxes, b, clearance)
        ymid = 0.5 * (b.ymin + b.ymax)
        start = goal = None
        for _ in range(200):
            s = (round(rng.uniform(b.xmin + 0.3, b.xmax - 0.3), 2),
                 round(rng.uniform(ymid + 2.0, b.ymax - 0.5), 2), z)
            g = (round(rng.uniform(b.xmin + 0.3, b.xmax - 0.3), 2),
                 round(rng.uniform(b.ymin + 0.5, ymid - 2.0), 2), z)
            if (checker.point_free(s) and checker.point_free(g)
                    and math.dist(s, g) >= min_start_goal):
                start, goal = s, g
                break
        if start is None:
            continue
        return Scenario(name=f'random_{seed}', start=start, goal=goal,
                        obstacles=tuple(boxes), bounds=b, seed=seed,
                        description=f'seeded random scenario, {n} obstacles')
    raise RuntimeError(f'could not place {n} obstacles with free start/goal (seed {seed})')


#: Marks a scenario drawn by :func:`solvable_random_scenario` (in its description).
SOLVABLE_MARK = 'solvable: the visibility-graph planner found a path'


def admits_path(scenario: Scenario, clearance: float = DEFAULT_CLEARANCE,
                timeout: float = 10.0) -> bool:
    """Whether a collision-free path from start to goal exists at ``clearance`` [m].

    The visibility-graph planner is exact in the plane of the flight (the obstacles stand
    on the floor and are not flown over), so a failure means no planner can succeed.
    """
    from .planners.visibility import VisibilityPlanner   # planners import this module's kin
    from .planning import run_planner
    return run_planner(VisibilityPlanner(), scenario.problem(clearance), timeout).ok


def solvable_random_scenario(seed: int, max_skip: int = 1000,
                             clearance: float = DEFAULT_CLEARANCE, **kw) -> Scenario:
    """The first :func:`random_scenario` from ``seed`` upward that :func:`admits_path`.

    A benchmark scenario without any path measures only how long planners take to give
    up (every planner fails it alike), so benchmarks draw from this. Its ``seed`` is the
    one drawn, its description says how many seeds were skipped.

    Args:
        seed: the first seed tried.
        max_skip: how many unsolvable seeds in a row before giving up.
        clearance: the flight's clearance from box surfaces [m].
        **kw: passed to :func:`random_scenario`.
    """
    for s in range(seed, seed + max_skip + 1):
        sc = random_scenario(s, clearance=clearance, **kw)
        if admits_path(sc, clearance):
            skipped = f' (seeds {seed}..{s - 1} skipped: no path)' if s > seed else ''
            return dataclasses.replace(sc, description=f'{sc.description}; {SOLVABLE_MARK} '
                                       f'at clearance {clearance:g} m{skipped}')
    raise RuntimeError(f'no solvable scenario in seeds {seed}..{seed + max_skip}')
