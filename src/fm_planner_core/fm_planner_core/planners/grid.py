"""Grid baselines of the paper: A* (id ``astar``) and greedy descent (id ``greedy``).

The grid
    The paper plans on a 50 x 50 grid over x in [-3, 3], y in [-8, 8] and calls the
    cells 0.12 m; 16 m / 50 cells is 0.32 m, so its cells must be 0.12 m x 0.32 m,
    which is what ``cells=50`` (the default) gives here. ``cell_size`` [m] instead
    asks for square cells (the count per axis is rounded so cells tile the bounds).
    The grid covers ``problem.bounds``; the paper's bounds are the default.

Occupancy
    A cell is blocked when its centre is closer than ``sqrt(r^2 + (L/2)^2)`` to an
    obstacle zone of radius r (the clearance; see :mod:`.planar`), L being the longest
    move (cell width or height; the cell diagonal when 8-connected). By Stewart's
    theorem every point of a move of length L between two such centres is at least r
    from the obstacle, so every grid path (and its collinear compression) passes the
    shared collision checker. With the default grid and 0.7 m clearance the
    inflation is 0.718 m (4-connected) / 0.738 m (8-connected).

Ends
    The exact start and goal are joined to nearby free cell centres (their own cell,
    else the 3 x 3, else the 5 x 5 neighbourhood) by straight segments that pass the
    checker; those links are part of the search (cost = their length).
"""

from __future__ import annotations

import heapq
import math

import numpy as np

from ..params import ParamSpec
from ..planning import (Deadline, ErrorCode, Planner, PlanningError, PlanningProblem,
                        PlanResult)
from .planar import PlanarWorld, compress_collinear


class Grid:
    """A regular grid over the bounds (x index i, y index j), with occupancy.

    Args:
        problem: supplies bounds, obstacles and clearance.
        cells: cells per axis (int or (nx, ny)); ignored when ``cell_size`` is given.
        cell_size: square cell edge [m] (rounded so the cells tile the bounds).
        connectivity: 4 or 8 (sets the occupancy inflation, see the module docstring).
    """

    def __init__(self, problem: PlanningProblem, cells=50, cell_size: float | None = None,
                 connectivity: int = 4):
        b = problem.bounds
        w, h = b.xmax - b.xmin, b.ymax - b.ymin
        if cell_size is not None:
            if not (math.isfinite(cell_size) and cell_size > 0.0):
                raise ValueError(f'cell_size must be > 0, got {cell_size}')
            nx, ny = max(1, round(w / cell_size)), max(1, round(h / cell_size))
        else:
            nx, ny = (cells, cells) if isinstance(cells, int) else cells
        if nx < 1 or ny < 1 or nx * ny > 4_000_000:
            raise ValueError(f'grid of {nx} x {ny} cells is not supported')
        self.nx, self.ny = int(nx), int(ny)
        self.dx, self.dy = w / self.nx, h / self.ny
        self.x0, self.y0 = b.xmin, b.ymin
        self.world = PlanarWorld(problem)
        longest = math.hypot(self.dx, self.dy) if connectivity == 8 else max(self.dx, self.dy)
        self.inflate = 0.5 * longest
        xs = self.x0 + (np.arange(self.nx) + 0.5) * self.dx
        ys = self.y0 + (np.arange(self.ny) + 0.5) * self.dy
        gx, gy = np.meshgrid(xs, ys, indexing='ij')
        self.centres = np.stack([gx.ravel(), gy.ravel()], axis=1)   # flat index i * ny + j
        self.free = self.world.points_free(self.centres, self.inflate)

    def flat(self, i: int, j: int) -> int:
        return i * self.ny + j

    def ij(self, k: int) -> tuple[int, int]:
        return divmod(int(k), self.ny)

    def cell_of(self, p) -> tuple[int, int]:
        i = min(max(int((p[0] - self.x0) / self.dx), 0), self.nx - 1)
        j = min(max(int((p[1] - self.y0) / self.dy), 0), self.ny - 1)
        return i, j

    def links(self, p, what: str) -> dict[int, float]:
        """Free cells joined to point ``p`` by a free segment -> link length [m]."""
        p2 = np.asarray(p[:2], dtype=float)
        ci, cj = self.cell_of(p2)
        for r in (0, 1, 2):
            cand = [self.flat(i, j)
                    for i in range(max(ci - r, 0), min(ci + r, self.nx - 1) + 1)
                    for j in range(max(cj - r, 0), min(cj + r, self.ny - 1) + 1)]
            cand = [k for k in cand if self.free[k]]
            if not cand:
                continue
            c = self.centres[cand]
            ok = self.world.segments_free(np.repeat(p2[None, :], len(cand), axis=0), c)
            found = {k: float(np.linalg.norm(self.centres[k] - p2))
                     for k, good in zip(cand, ok) if good}
            if found:
                return found
        raise PlanningError(ErrorCode.NO_VALID_PATH,
                            f'{what} {tuple(round(v, 3) for v in p)} cannot be joined to a '
                            f'free grid cell ({self.nx} x {self.ny} cells of '
                            f'{self.dx:.3f} x {self.dy:.3f} m)')

    def trivial(self, problem: PlanningProblem) -> list | None:
        """[start, goal] when both lie within one cell of each other in free sight."""
        a, b = problem.start, problem.goal
        if math.dist(a[:2], b[:2]) <= max(self.dx, self.dy) and self.world.segment_free(a, b):
            return self.world.lift([a[:2], b[:2]], a, b)
        return None

    def neighbours(self, k: int, connectivity: int):
        """(flat index, step length [m]) of the free neighbours of cell ``k``."""
        i, j = self.ij(k)
        moves = ((1, 0), (-1, 0), (0, 1), (0, -1))
        if connectivity == 8:
            moves += ((1, 1), (1, -1), (-1, 1), (-1, -1))
        for di, dj in moves:
            a, b = i + di, j + dj
            if 0 <= a < self.nx and 0 <= b < self.ny:
                n = a * self.ny + b
                if self.free[n]:
                    yield n, math.hypot(di * self.dx, dj * self.dy)


def _check_connectivity(connectivity) -> int:
    c = int(connectivity)
    if c not in (4, 8):
        raise ValueError(f'connectivity must be 4 or 8, got {connectivity}')
    return c


class AStarPlanner(Planner):
    """Grid A*, as the paper specifies: 50 x 50 cells, 4-connected, Manhattan heuristic.

    Parameters (keyword arguments):
        cells (int, default 50): cells per axis (paper: 50).
        cell_size (float [m], default 0 = use ``cells``): square cells instead.
        connectivity (4 or 8, default 4): 8 uses the octile heuristic.

    Edge cost is the metric step length (cell width, height or diagonal). The
    heuristic is the Manhattan (octile) grid distance to the goal cells plus their
    link to the exact goal, which is admissible and consistent, so the result is the
    shortest grid path. Collinear cells are compressed to the corner waypoints.
    """

    id = 'astar'
    param_schema = (
        ParamSpec('cells', 50, 'grid cells per axis over the bounds (paper: 50)', 2, 2000),
        ParamSpec('cell_size', 0.0, 'square cell edge [m]; 0 = use cells', 0.0, 5.0),
        ParamSpec('connectivity', 4, '4 (paper, Manhattan heuristic) or 8 (octile)',
                  choices=(4, 8)),
    )

    def __init__(self, cells: int = 50, cell_size: float = 0.0,
                 connectivity: int = 4, **params):
        super().__init__(cells=cells, cell_size=cell_size, connectivity=connectivity, **params)
        self.cells = int(cells)
        self.cell_size = None if cell_size in (None, 0, 0.0) else float(cell_size)
        self.connectivity = _check_connectivity(connectivity)
        if self.cells < 2:
            raise ValueError(f'cells must be >= 2, got {cells}')

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        grid = Grid(problem, self.cells, self.cell_size, self.connectivity)
        deadline.check('A* grid')
        direct = grid.trivial(problem)
        if direct is not None:
            return PlanResult(waypoints=direct, planner_id=self.id, info={'trivial': True})
        start_links = grid.links(problem.start, 'start')
        goal_links = grid.links(problem.goal, 'goal')
        # Heuristic per cell: grid distance to a goal cell + its link (min over links).
        ci, cj = np.divmod(np.arange(grid.nx * grid.ny), grid.ny)
        h = np.full(grid.nx * grid.ny, np.inf)
        for k, link in goal_links.items():
            gi, gj = grid.ij(k)
            di, dj = np.abs(ci - gi), np.abs(cj - gj)
            if self.connectivity == 8:
                m = np.minimum(di, dj)
                d = m * math.hypot(grid.dx, grid.dy) + (di - m) * grid.dx + (dj - m) * grid.dy
            else:
                d = di * grid.dx + dj * grid.dy
            h = np.minimum(h, d + link)
        h = h.tolist()
        GOAL = -1
        g = {}
        prev: dict[int, int] = {}
        heap = []
        for k, link in start_links.items():
            g[k] = link
            prev[k] = -2
            heapq.heappush(heap, (link + h[k], link, k))
        closed = set()
        pops = 0
        found = None
        while heap:
            f, gk, k = heapq.heappop(heap)
            if k == GOAL:
                found = gk
                break
            if k in closed:
                continue
            closed.add(k)
            pops += 1
            if pops % 512 == 0:
                deadline.check('A* search')
            if k in goal_links:
                total = gk + goal_links[k]
                if total < g.get(GOAL, math.inf):
                    g[GOAL] = total
                    prev[GOAL] = k
                    heapq.heappush(heap, (total, total, GOAL))
            for n, step in grid.neighbours(k, self.connectivity):
                ng = gk + step
                if ng < g.get(n, math.inf) - 1e-12:
                    g[n] = ng
                    prev[n] = k
                    heapq.heappush(heap, (ng + h[n], ng, n))
        if found is None:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'A* found no path on the {grid.nx} x {grid.ny} grid')
        cells = []
        k = prev[GOAL]
        while k != -2:
            cells.append(k)
            k = prev[k]
        cells.reverse()
        pts = [problem.start[:2]] + [tuple(grid.centres[c]) for c in cells] + [problem.goal[:2]]
        wps = grid.world.lift(compress_collinear(pts), problem.start, problem.goal)
        return PlanResult(waypoints=wps, planner_id=self.id,
                          info={'grid': (grid.nx, grid.ny), 'cell': (grid.dx, grid.dy),
                                'expanded': pops, 'cells_on_path': len(cells),
                                'grid_cost': found})


class GreedyPlanner(Planner):
    """Greedy 4-neighbour descent on the Euclidean distance to the goal (id ``greedy``).

    This is the baseline the paper calls "Q-learning": no value function is learnt;
    it is a greedy walk on the A* grid. Rule per step: move to the free, not yet
    visited 4-neighbour closest to the goal if it is closer than the current cell;
    if no neighbour reduces the distance, move to a random free unvisited neighbour
    (seeded; a random visited one when all are visited). The walk succeeds when it
    reaches a cell linked to the goal within ``max_steps`` (paper: K_max = 500)
    steps, else NO_VALID_PATH. Loops of the walk are cut from the returned path
    (``remove_loops``).

    Parameters (keyword arguments):
        cells, cell_size: the grid (as :class:`AStarPlanner`).
        max_steps (int, default 500): K_max.
        seed (int, default 0): seeds the random choices; each plan() call restarts it,
            so a planner instance is deterministic.
        remove_loops (bool, default True).
    """

    id = 'greedy'
    param_schema = (
        ParamSpec('cells', 50, 'grid cells per axis (paper: 50)', 2, 2000),
        ParamSpec('cell_size', 0.0, 'square cell edge [m]; 0 = use cells', 0.0, 5.0),
        ParamSpec('max_steps', 500, 'step budget K_max (paper: 500)', 1, 1_000_000),
        ParamSpec('seed', 0, 'seed of the random moves at local minima', 0, 2 ** 31 - 1),
    )

    def __init__(self, cells: int = 50, cell_size: float = 0.0,
                 max_steps: int = 500, seed: int = 0, remove_loops: bool = True, **params):
        super().__init__(cells=cells, cell_size=cell_size, max_steps=max_steps, seed=seed,
                         remove_loops=remove_loops, **params)
        self.cells = int(cells)
        self.cell_size = None if cell_size in (None, 0, 0.0) else float(cell_size)
        self.max_steps = int(max_steps)
        self.seed = int(seed)
        self.remove_loops = bool(remove_loops)
        if self.max_steps < 1:
            raise ValueError(f'max_steps must be >= 1, got {max_steps}')

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        rng = np.random.default_rng(self.seed)
        grid = Grid(problem, self.cells, self.cell_size, 4)
        direct = grid.trivial(problem)
        if direct is not None:
            return PlanResult(waypoints=direct, planner_id=self.id, info={'trivial': True})
        start_links = grid.links(problem.start, 'start')
        goal_links = grid.links(problem.goal, 'goal')
        goal = np.asarray(problem.goal[:2], dtype=float)
        dist = np.linalg.norm(grid.centres - goal, axis=1)
        cur = min(start_links, key=lambda k: (start_links[k], k))
        walk = [cur]
        visited = {cur}
        random_moves = 0
        for step in range(self.max_steps + 1):
            if cur in goal_links:
                break
            if step == self.max_steps:
                raise PlanningError(ErrorCode.NO_VALID_PATH,
                                    f'greedy descent did not reach the goal in '
                                    f'{self.max_steps} steps ({random_moves} random moves)')
            if step % 64 == 0:
                deadline.check('greedy descent')
            nbrs = [n for n, _ in grid.neighbours(cur, 4)]
            fresh = [n for n in nbrs if n not in visited]
            better = [n for n in fresh if dist[n] < dist[cur] - 1e-12]
            if better:
                cur = min(better, key=lambda n: (dist[n], n))
            elif fresh or nbrs:
                pool = fresh or nbrs
                cur = pool[int(rng.integers(len(pool)))]
                random_moves += 1
            else:
                raise PlanningError(ErrorCode.NO_VALID_PATH, 'greedy walk is boxed in')
            walk.append(cur)
            visited.add(cur)
        steps = len(walk) - 1
        if self.remove_loops:
            seen: dict[int, int] = {}
            out: list[int] = []
            for k in walk:
                if k in seen:
                    del out[seen[k] + 1:]
                    seen = {c: i for i, c in enumerate(out)}
                else:
                    seen[k] = len(out)
                    out.append(k)
            walk = out
        pts = [problem.start[:2]] + [tuple(grid.centres[c]) for c in walk] + [problem.goal[:2]]
        wps = grid.world.lift(compress_collinear(pts), problem.start, problem.goal)
        return PlanResult(waypoints=wps, planner_id=self.id,
                          info={'steps': steps, 'random_moves': random_moves,
                                'grid': (grid.nx, grid.ny)})
