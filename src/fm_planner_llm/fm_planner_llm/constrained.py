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
the mask only removes words that would make it collide or turn back. The graph,
its segment tests and the cost-to-go are core's :mod:`fm_planner_core.corner_graph`,
the same as the exact ``visibility`` planner's (the planar clearance zones of
:class:`~fm_planner_core.planners.planar.PlanarWorld`, with per-altitude radii,
conservative over the altitude change), computed once per query for every pair of
corners; this module adds only the dialect's node numbering and the progress and
corner-budget rules. The decoded answer is then checked again with the shared 3D collision
checker like any other answer. :class:`DialectConstraint` is the mask of
``llm_local``; :func:`visible_grammar` is the same rule as a llama.cpp GBNF grammar
for ``llm_openai``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fm_planner_core import corner_graph
from fm_planner_core.corner_graph import EPSILON, inflated_vertices
from fm_planner_core.planners.planar import PlanarWorld
from fm_planner_core.planning import Deadline, PlanningProblem

from .tokenizer import MAX_VERTICES

#: Node index of the start in :class:`CornerGraph`; corners follow, the goal is last.
START = 0
#: "No limit" for the number of corners an answer may still name.
UNBOUNDED = 1 << 30
#: A corner counts as progress when it is this much closer to the goal [m].
PROGRESS_EPS = 1e-6


@dataclass
class CornerGraph(corner_graph.CornerGraph):
    """The core corner graph in the dialect's numbering, for one dialect-framed problem.

    Nodes: 0 = start, ``1 + 8 i + j`` = corner ``o<i> v<j>`` (every obstacle of the
    framed problem, its octagon at the problem's clearance: the points the parser
    decodes those words to), N - 1 = goal. ``free``, ``visible`` and ``lengths`` are
    those of :class:`fm_planner_core.corner_graph.CornerGraph` (the per-altitude zones
    of :class:`~fm_planner_core.planners.planar.PlanarWorld`).

    Attributes:
        n_obstacles: obstacles of the framed problem (answer indices refer to them).
    """

    n_obstacles: int = 0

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
        pts = [tuple(problem.start[:2])]
        for box in problem.obstacles:
            pts += inflated_vertices(box, problem.clearance + EPSILON, 1, problem.mode)
        pts.append(tuple(problem.goal[:2]))
        # Start and goal are the request's (validated there).
        return super().build(PlanarWorld(problem), pts, always_free=(START, len(pts) - 1),
                             deadline=deadline, chunk=chunk,
                             n_obstacles=len(problem.obstacles))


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
        self._adj = graph.visible  # only free nodes see anything
        # The start is never a waypoint: nothing routes through it.
        self.cost_to_go = graph.cost_to_go(graph.goal, no_through=(START,))
        self.hops = self._hops()

    def _hops(self) -> np.ndarray:
        """Fewest corners to the goal along progressing routes, per node (inf = none)."""
        g = self.graph
        cost = self.cost_to_go
        hops = np.full(len(g.free), np.inf)
        hops[g.goal] = 0.0
        for u in np.argsort(cost):
            if u == g.goal or not np.isfinite(cost[u]):
                continue
            nxt = self._adj[u] & (cost < cost[u] - PROGRESS_EPS)
            nxt[START] = False
            if np.any(nxt):
                hops[u] = 1.0 + float(np.min(hops[nxt]))
        return hops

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
