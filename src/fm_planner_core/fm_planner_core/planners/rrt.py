"""RRT baseline of the paper (id ``rrt``).

As the paper specifies: samples uniform in the free space of the workspace, steer
from the nearest tree node by delta = one grid cell, stop as soon as a new node lies
within epsilon = two cells of the goal and the straight segment to the goal is free.
"One cell" is the paper's 0.12 m (the x-size of its 50 x 50 grid cells over
x in [-3, 3]); ``step`` and ``goal_tolerance`` override delta and epsilon [m].
The search is planar (plane of the start, z linear along the path, see
:mod:`.planar`), seeded (``seed``) and bounded by ``max_iterations`` and the deadline.
The raw tree branch is returned (no smoothing), as in the paper.
"""

from __future__ import annotations

import numpy as np

from ..params import ParamSpec
from ..planning import (Deadline, ErrorCode, Planner, PlanningError, PlanningProblem,
                        PlanResult)
from .planar import PlanarWorld, compress_collinear

#: The paper's grid cell [m]: 6 m / 50 cells.
PAPER_CELL = 0.12


class RRTPlanner(Planner):
    """Rapidly-exploring random tree, uniform sampling, no goal bias by default.

    Parameters (keyword arguments):
        step (float [m], default 0.12): delta, one paper cell.
        goal_tolerance (float [m], default 0.24): epsilon, two cells.
        max_iterations (int, default 20000): samples drawn before NO_VALID_PATH.
        seed (int, default 0): RNG seed; each plan() call restarts it.
        goal_bias (float in [0, 1), default 0.0): probability of sampling the goal
            (0 = the paper's uniform sampling).
    """

    id = 'rrt'
    param_schema = (
        ParamSpec('step', 0.12, 'steering step delta [m] (paper: one 0.12 m cell)', 0.001, 10.0),
        ParamSpec('goal_tolerance', 0.24, 'goal radius epsilon [m] (paper: two cells)',
                  0.001, 10.0),
        ParamSpec('max_iterations', 20000, 'samples before giving up', 1, 10_000_000),
        ParamSpec('seed', 0, 'sampling seed', 0, 2 ** 31 - 1),
        ParamSpec('goal_bias', 0.0, 'probability of sampling the goal (paper: 0)', 0.0, 0.99),
    )

    def __init__(self, step: float = PAPER_CELL, goal_tolerance: float = 2 * PAPER_CELL,
                 max_iterations: int = 20000, seed: int = 0, goal_bias: float = 0.0,
                 **params):
        super().__init__(step=step, goal_tolerance=goal_tolerance,
                         max_iterations=max_iterations, seed=seed, goal_bias=goal_bias,
                         **params)
        self.step = float(step)
        self.goal_tolerance = float(goal_tolerance)
        self.max_iterations = int(max_iterations)
        self.seed = int(seed)
        self.goal_bias = float(goal_bias)
        if not self.step > 0.0:
            raise ValueError(f'step must be > 0, got {step}')
        if not self.goal_tolerance > 0.0:
            raise ValueError(f'goal_tolerance must be > 0, got {goal_tolerance}')
        if self.max_iterations < 1:
            raise ValueError(f'max_iterations must be >= 1, got {max_iterations}')
        if not 0.0 <= self.goal_bias < 1.0:
            raise ValueError(f'goal_bias must be in [0, 1), got {goal_bias}')

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        rng = np.random.default_rng(self.seed)
        world = PlanarWorld(problem)
        x0, x1, y0, y1 = world.bounds
        start = np.asarray(problem.start[:2], dtype=float)
        goal = np.asarray(problem.goal[:2], dtype=float)
        cap = self.max_iterations + 1
        nodes = np.empty((cap, 2))
        parent = np.empty(cap, dtype=int)
        nodes[0], parent[0] = start, -1
        n = 1
        # Uniform samples in free space: draw in batches, keep the free ones.
        pool = np.empty((0, 2))
        found = -1
        if np.linalg.norm(start - goal) <= self.goal_tolerance and \
                world.segment_free(start, goal):
            found = 0
        it = 0
        while found < 0 and it < self.max_iterations:
            if it % 256 == 0:
                deadline.check('RRT')
            it += 1
            if self.goal_bias > 0.0 and rng.random() < self.goal_bias:
                sample = goal
            else:
                if len(pool) == 0:
                    cand = np.column_stack([rng.uniform(x0, x1, 512), rng.uniform(y0, y1, 512)])
                    pool = cand[world.points_free(cand)]
                    if len(pool) == 0:
                        continue
                sample, pool = pool[0], pool[1:]
            d = nodes[:n] - sample
            near = int(np.argmin(np.einsum('ij,ij->i', d, d)))
            vec = sample - nodes[near]
            dist = float(np.hypot(*vec))
            if dist < 1e-12:
                continue
            new = sample if dist <= self.step else nodes[near] + vec * (self.step / dist)
            if not world.segment_free(nodes[near], new):
                continue
            nodes[n], parent[n] = new, near
            n += 1
            if np.linalg.norm(new - goal) <= self.goal_tolerance and \
                    world.segment_free(new, goal):
                found = n - 1
        if found < 0:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'RRT did not reach the goal in {self.max_iterations} '
                                f'iterations ({n} nodes)')
        branch = []
        k = found
        while k >= 0:
            branch.append(tuple(nodes[k]))
            k = parent[k]
        branch.reverse()
        pts = compress_collinear(branch + [tuple(goal)])
        if len(pts) < 2:  # start == goal
            pts = [tuple(start), tuple(goal)]
        return PlanResult(waypoints=world.lift(pts, problem.start, problem.goal),
                          planner_id=self.id,
                          info={'iterations': it, 'nodes': n})
