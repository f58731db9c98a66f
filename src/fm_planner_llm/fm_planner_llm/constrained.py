"""Collision-aware constrained decoding for the small model's dialect (pure Python).

The dialect's grammar mask only guarantees that an answer *parses*. This module
adds geometry: given where an answer stands (the corner it has reached), it says
which next words keep the answer collision-free and heading for the goal, so the
decoder can forbid the others, exactly as a grammar forbids ill-formed words:

* ``o<i> v<j>`` is allowed when that corner lies in free space (inside the bounds,
  outside every clearance zone), the straight segment from the current corner to it
  is free, it is closer to the goal than the current corner in shortest free path
  length (*progress*: no loops, and every shortest path qualifies), and the goal is
  reachable from it within the corners the answer may still name;
* ``o<i>`` is allowed when at least one of its corners is;
* ``G`` is allowed when the segment from the current corner to the goal is free.

The model still chooses the route (which side of which obstacle, in which order);
the mask only removes words that would make it collide or turn back. Segment tests
are those of the exact ``visibility`` planner
(:class:`~fm_planner_core.planners.planar.PlanarWorld`: the planar clearance zones,
conservative over the altitude change), computed once per query for every pair of
corners; the decoded answer is then checked again with the shared 3D collision
checker like any other answer. :class:`DialectConstraint` is the mask of
``llm_local``; :func:`visible_grammar` is the same rule as a llama.cpp GBNF grammar
for ``llm_openai``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fm_planner_core.planners.planar import PlanarWorld
from fm_planner_core.planners.visibility import EPSILON, inflated_vertices
from fm_planner_core.planning import Deadline, PlanningProblem

from .tokenizer import MAX_VERTICES

#: Node index of the start in :class:`CornerGraph`; corners follow, the goal is last.
START = 0
#: "No limit" for the number of corners an answer may still name.
UNBOUNDED = 1 << 30
#: A corner counts as progress when it is this much closer to the goal [m].
PROGRESS_EPS = 1e-6


@dataclass
class CornerGraph:
    """Free corners and their pairwise visibility for one (dialect-framed) problem.

    Attributes:
        n_obstacles: obstacles of the framed problem (answer indices refer to them).
        free: (N,) node lies in free space; node 0 = start, 1 + 8 i + j = corner
            ``o<i> v<j>``, N - 1 = goal.
        visible: (N, N) symmetric: the straight segment between two nodes is free.
        lengths: (N, N) planar distances between nodes [m].
    """

    n_obstacles: int
    free: np.ndarray
    visible: np.ndarray
    lengths: np.ndarray

    @property
    def goal(self) -> int:
        return len(self.free) - 1

    @staticmethod
    def node(i: int, j: int) -> int:
        """Node index of corner ``o<i> v<j>``."""
        return 1 + MAX_VERTICES * int(i) + int(j)

    @classmethod
    def build(cls, problem: PlanningProblem, deadline: Deadline | None = None,
              chunk: int = 4096) -> 'CornerGraph':
        """All corners of ``problem`` (already in the dialect frame) and their visibility."""
        world = PlanarWorld(problem)
        pts = [np.asarray(problem.start[:2], dtype=float)]
        for box in problem.obstacles:
            verts = inflated_vertices(box, problem.clearance + EPSILON, 1, problem.mode)
            pts += [np.asarray(v, dtype=float) for v in verts]
        pts.append(np.asarray(problem.goal[:2], dtype=float))
        pts = np.asarray(pts)
        n = len(pts)
        free = world.points_free(pts)
        free[0] = free[-1] = True  # start and goal are the request's (validated there)
        visible = np.zeros((n, n), dtype=bool)
        iu, ju = np.triu_indices(n, k=1)
        both = free[iu] & free[ju]
        iu, ju = iu[both], ju[both]
        for s in range(0, len(iu), chunk):
            if deadline is not None:
                deadline.check('corner visibility')
            a, b = iu[s:s + chunk], ju[s:s + chunk]
            visible[a, b] = world.segments_free(pts[a], pts[b])
        visible |= visible.T
        lengths = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
        return cls(len(problem.obstacles), free, visible, lengths)


@dataclass
class DecodeState:
    """Where one answer stands: the node it reached. (No memory of the corners it named
    is needed: progress towards the goal already rules out naming one twice.)"""

    at: int = START

    def step_corner(self, i: int, j: int) -> None:
        self.at = CornerGraph.node(i, j)


class DialectConstraint:
    """Which dialect words keep an answer collision-free, making progress, and able to finish.

    Besides the free segment to it, a corner must be *closer to the goal* than the
    corner the answer stands on, in shortest free path length (cost-to-go over the
    visibility graph, Dijkstra from the goal). Every shortest path satisfies this at
    every step, so the best route is always allowed, as are all routes that never
    turn back; and no answer can wander in circles. It must also reach the goal
    within the corners the answer has left (fewest corners along such progressing
    routes). An answer then fails only when the problem itself has no path among the
    corners.
    """

    def __init__(self, graph: CornerGraph):
        self.graph = graph
        n = graph.n_obstacles
        self._corners = 1 + MAX_VERTICES * np.arange(n)[:, None] + np.arange(MAX_VERTICES)
        self._adj = graph.visible & graph.free[:, None] & graph.free[None, :]
        self.cost_to_go, self.hops = self._progress_graph()

    def _progress_graph(self) -> tuple[np.ndarray, np.ndarray]:
        """(cost-to-go [m], fewest corners to the goal along progressing routes) per node."""
        g = self.graph
        n = len(g.free)
        pts_d = self.graph.lengths
        cost = np.full(n, np.inf)
        cost[g.goal] = 0.0
        done = np.zeros(n, dtype=bool)
        usable = g.free.copy()
        for _ in range(n):
            cand = np.where(done | ~np.isfinite(cost), np.inf, cost)
            u = int(np.argmin(cand))
            if not np.isfinite(cand[u]):
                break
            done[u] = True
            if u == START:
                continue  # the start is never a waypoint: nothing routes through it
            nb = self._adj[u] & usable & ~done
            cost[nb] = np.minimum(cost[nb], cost[u] + pts_d[u, nb])
        hops = np.full(n, np.inf)
        hops[g.goal] = 0.0
        for u in np.argsort(cost):
            if u == g.goal or not np.isfinite(cost[u]):
                continue
            nxt = self._adj[u] & (cost < cost[u] - PROGRESS_EPS)
            nxt[START] = False
            if np.any(nxt):
                hops[u] = 1.0 + float(np.min(hops[nxt]))
        return cost, hops

    def _allowed_corners(self, state: DecodeState, slots: int) -> np.ndarray:
        """(n_obstacles, 8) corners allowed next; ``slots`` = corners the answer may still name."""
        if slots < 1 or self.graph.n_obstacles == 0:
            return np.zeros(self._corners.shape, dtype=bool)
        c = self._corners
        return (self._adj[state.at, c] & (self.cost_to_go[c] < self.cost_to_go[state.at]
                                          - PROGRESS_EPS) & (self.hops[c] <= slots))

    def vertices(self, state: DecodeState, i: int, slots: int = UNBOUNDED) -> list[int]:
        """Allowed ``v<j>`` after ``o<i>`` from ``state``."""
        return [int(j) for j in np.flatnonzero(self._allowed_corners(state, slots)[i])]

    def obstacles(self, state: DecodeState, slots: int = UNBOUNDED) -> list[int]:
        """Allowed ``o<i>`` from ``state`` (those with at least one allowed corner)."""
        return [int(i) for i in
                np.flatnonzero(self._allowed_corners(state, slots).any(axis=1))]

    def goal_allowed(self, state: DecodeState) -> bool:
        return bool(self.graph.visible[state.at, self.graph.goal])

    def solvable(self, slots: int = UNBOUNDED) -> bool:
        """Whether any answer of at most ``slots`` corners reaches the goal from the start."""
        start = DecodeState()
        return self.goal_allowed(start) or bool(self.obstacles(start, slots))


def visible_grammar(c: DialectConstraint) -> str:
    """GBNF grammar (llama.cpp ``grammar``) of the collision-aware dialect answers.

    The same rule as :class:`DialectConstraint`, as a grammar: one rule per corner an
    answer can reach, allowing ``G`` when the goal is in sight and every free corner in
    sight that is closer to the goal (cost-to-go). Progress makes the language finite
    (no corner twice), so no memory is needed; only the corner budget is not encoded
    (the server's ``max_tokens`` bounds it). Callers check
    :meth:`DialectConstraint.solvable` first: the rule of a start that cannot reach the
    goal is just ``G`` (an answer the checker then rejects).
    """
    graph = c.graph
    state = DecodeState()
    rules: dict[int, str] = {}
    todo = [START]
    while todo:
        a = todo.pop()
        if a in rules:
            continue
        state.at = a
        alts = ['" G"'] if c.goal_allowed(state) else []
        ok = c._allowed_corners(state, UNBOUNDED)
        for i in range(graph.n_obstacles):
            js = [int(j) for j in np.flatnonzero(ok[i])]
            if js:
                alts.append(f'" o{i}" (' + ' | '.join(
                    f'" v{j}" n{CornerGraph.node(i, j)}' for j in js) + ')')
                todo += [CornerGraph.node(i, j) for j in js]
        rules[a] = ' | '.join(alts) if alts else '" G"'
    lines = [f'root ::= " W" n{START}']
    lines += [f'n{a} ::= {body}' for a, body in sorted(rules.items())]
    return '\n'.join(lines) + '\n'
