"""Collision-aware constrained decoding for the small model's dialect (pure Python).

The dialect's grammar mask only guarantees that an answer *parses*. This module
adds geometry: given the decoding state (the corner the answer has reached and the
corners it has already named), it says which next words keep the answer
collision-free, so the decoder can forbid the others, exactly as a grammar forbids
ill-formed words:

* ``o<i>`` is allowed when at least one corner ``v<j>`` of obstacle i is allowed;
* ``o<i> v<j>`` is allowed when that corner lies in free space (inside the bounds,
  outside every clearance zone), has not been named before (no loops), and the
  straight segment from the current corner to it is free;
* ``G`` is allowed when the segment from the current corner to the goal is free.

The model still chooses the route (which side of which obstacle, in which order);
the mask only removes words that would make it collide. Segment tests are those of
the exact ``visibility`` planner (:class:`~fm_planner_core.planners.planar.PlanarWorld`:
the planar clearance zones, conservative over the altitude change), computed once
per query for every pair of corners; the decoded answer is then checked again with
the shared 3D collision checker like any other answer. A state with no allowed word
is a dead end: the answer stops without ``G`` and counts as invalid.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fm_planner_core.planners.planar import PlanarWorld
from fm_planner_core.planners.visibility import EPSILON, inflated_vertices
from fm_planner_core.planning import Deadline, PlanningProblem

from .tokenizer import MAX_VERTICES

#: Node index of the start in :class:`CornerGraph`; corners follow, the goal is last.
START = 0
#: "No limit" for the number of corners an answer may still name.
UNBOUNDED = 1 << 30


@dataclass
class CornerGraph:
    """Free corners and their pairwise visibility for one (dialect-framed) problem.

    Attributes:
        n_obstacles: obstacles of the framed problem (answer indices refer to them).
        free: (N,) node lies in free space; node 0 = start, 1 + 8 i + j = corner
            ``o<i> v<j>``, N - 1 = goal.
        visible: (N, N) symmetric: the straight segment between two nodes is free.
    """

    n_obstacles: int
    free: np.ndarray
    visible: np.ndarray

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
        return cls(len(problem.obstacles), free, visible)


@dataclass
class DecodeState:
    """Where one answer stands: the node it reached and the corners it named."""

    at: int = START
    visited: set[int] = field(default_factory=set)

    def step_corner(self, i: int, j: int) -> None:
        node = CornerGraph.node(i, j)
        self.visited.add(node)
        self.at = node


class DialectConstraint:
    """Which dialect words keep an answer collision-free and able to finish.

    A corner is allowed only when, besides the free segment to it, the goal can still
    be reached from it through unvisited corners within the waypoints the answer has
    left (a breadth-first search over the visibility graph per step): the decoder
    then never walks into a dead end, and an answer fails only when the problem
    itself has no path among the corners.
    """

    def __init__(self, graph: CornerGraph):
        self.graph = graph
        n = graph.n_obstacles
        self._corners = 1 + MAX_VERTICES * np.arange(n)[:, None] + np.arange(MAX_VERTICES)
        self._adj = graph.visible & graph.free[:, None] & graph.free[None, :]
        self._cache: tuple | None = None

    def hops_to_goal(self, state: DecodeState) -> np.ndarray:
        """(N,) fewest segments from each node to the goal avoiding visited nodes (inf: none)."""
        key = (state.at, frozenset(state.visited))
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        n = len(self.graph.free)
        usable = self.graph.free.copy()
        usable[START] = False
        usable[list(state.visited)] = False
        hops = np.full(n, np.inf)
        frontier = np.zeros(n, dtype=bool)
        frontier[self.graph.goal] = True
        hops[self.graph.goal] = 0
        seen = frontier.copy()
        d = 0
        while frontier.any():
            d += 1
            nxt = self._adj[frontier].any(axis=0) & usable & ~seen
            hops[nxt] = d
            seen |= nxt
            frontier = nxt
        self._cache = (key, hops)
        return hops

    def _allowed_corners(self, state: DecodeState, slots: int) -> np.ndarray:
        """(n_obstacles, 8) corners allowed next; ``slots`` = corners the answer may still name."""
        if slots < 1 or self.graph.n_obstacles == 0:
            return np.zeros(self._corners.shape, dtype=bool)
        hops = self.hops_to_goal(state)
        ok = self._adj[state.at, self._corners] & (hops[self._corners] <= slots)
        for node in state.visited:
            i, j = divmod(node - 1, MAX_VERTICES)
            ok[i, j] = False
        return ok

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
