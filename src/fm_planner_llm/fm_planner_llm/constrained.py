"""The decoding masks of the small model's dialect, one per mode (pure Python).

An answer is ``W (o<i> v<j>)* G``. The decoder (``llm_local``'s logit mask, the
llama.cpp grammar of ``llm_openai``, and the model-free baselines ``corner_random`` /
``corner_argmin``) asks :class:`DialectConstraint` which words may come next and
forbids the others. Three modes, named for what the mask knows (:data:`DECODINGS`):

* ``syntax``: the grammar only. After ``W`` or a corner comes an existing ``o<i>`` or
  ``G``; after ``o<i>`` any ``v<j>``; at most :data:`MAX_CORNERS` corners. The mask
  knows the number of obstacles, nothing of the geometry: the model alone chooses
  where to go, and whether its answer collides is its own doing.
* ``collision``: the syntax, and a corner ``o<i> v<j>`` may follow only if it lies in
  free space, the straight segment from the current corner (or the start) to it is
  free, and the answer has not named it before; ``G`` only if the segment to the goal
  is free. The mask knows the visibility graph of the corners and the corners the
  answer visited (:class:`DecodeState`), **nothing about distance to the goal**: the
  model chooses the route (which side, which order, when to head for the goal), and an
  answer can still walk into a dead end (no free, unvisited corner and no goal in
  sight), where it ends without ``G`` and fails.
* ``guided``: the collision rule, and a corner must also be *closer to the goal* than
  the current one in shortest free path length (exact cost-to-go over the visibility
  graph, Dijkstra from the goal) and the goal must stay reachable within the corners the
  answer has left (fewest corners along such progressing routes). The mask then knows
  the shortest-path distances: every allowed word leads to the goal, and any policy,
  even a uniform random one, finds a collision-free path whenever the corners hold one;
  the model only breaks ties between progressing routes (``corner_random`` and
  ``corner_argmin`` measure how much that is worth).

``visible`` (the former name of ``guided``) and ``grammar`` (of ``syntax``) are
accepted with a deprecation warning (:func:`resolve_decoding`).

The graph, its segment tests and the cost-to-go are core's
:mod:`fm_planner_core.corner_graph`, the same as the exact ``visibility`` planner's (the
planar clearance zones of :class:`~fm_planner_core.planners.planar.PlanarWorld`, with
per-altitude radii, conservative over the altitude change), computed once per query for
every pair of corners; this module adds the dialect's node numbering and the rules of
the modes. Every decoded answer is checked again with the shared 3D collision checker
like any other answer. :func:`gbnf_grammar` writes the same rule as a llama.cpp GBNF
grammar for ``llm_openai`` (except the no-repeat memory of ``collision``, see there).
"""

from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from fm_planner_core import corner_graph
from fm_planner_core.corner_graph import EPSILON, inflated_vertices
from fm_planner_core.planners.planar import PlanarWorld
from fm_planner_core.planning import Deadline, PlanningProblem

from .tokenizer import MAX_OBSTACLES, MAX_VERTICES

log = logging.getLogger('fm_planner_llm.constrained')

#: Decoding modes, from the least to the most the mask knows (see the module docstring).
DECODINGS = ('syntax', 'collision', 'guided')
#: The mode in which the model chooses the route (the backends' and the mission's default).
DEFAULT_DECODING = 'collision'
#: Deprecated names of modes, still accepted (with a warning).
DECODING_ALIASES = {'visible': 'guided', 'grammar': 'syntax'}
#: What a ``decoding`` parameter may say: the modes and their deprecated names.
DECODING_CHOICES = DECODINGS + tuple(DECODING_ALIASES)
#: Node index of the start in :class:`CornerGraph`; corners follow, the goal is last.
START = 0
#: Most corners an answer may name (the small model's answers: ``W`` + 2 words each + ``G``).
MAX_CORNERS = 16
#: "No limit" for the number of corners an answer may still name.
UNBOUNDED = 1 << 30
#: A corner counts as progress when it is this much closer to the goal [m].
PROGRESS_EPS = 1e-6


def resolve_decoding(name: str) -> str:
    """The decoding mode ``name`` stands for; a deprecated alias warns (once per call site).

    Raises:
        ValueError: not a mode nor an alias.
    """
    name = str(name)
    if name in DECODINGS:
        return name
    if name in DECODING_ALIASES:
        mode = DECODING_ALIASES[name]
        msg = (f'decoding {name!r} is deprecated: it is {mode!r} (modes: '
               f'{", ".join(DECODINGS)}; see fm_planner_llm.constrained)')
        warnings.warn(msg, DeprecationWarning, stacklevel=3)
        log.warning(msg)  # DeprecationWarning is hidden by default; a node's log is not
        return mode
    raise ValueError(f'decoding must be one of {list(DECODINGS)} (or a deprecated alias '
                     f'{list(DECODING_ALIASES)}), got {name!r}')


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
    """Where one answer stands: the node it reached and the corner nodes it named.

    (``guided`` needs only ``at``: progress already rules out naming a corner twice;
    ``collision`` forbids the ``visited`` ones.)
    """

    at: int = START
    visited: set[int] = field(default_factory=set)

    def step_corner(self, i: int, j: int) -> None:
        self.at = CornerGraph.node(i, j)
        self.visited.add(self.at)


class DialectConstraint:
    """Which dialect words may come next, in one decoding ``mode`` (module docstring).

    Args:
        graph: the framed problem's corner graph; ``None`` only for ``syntax`` (which
            does not look at the geometry), then ``n_obstacles`` is required.
        mode: one of :data:`DECODINGS` (or a deprecated alias).
        n_obstacles: obstacles of the framed problem (default: the graph's).

    ``guided``: besides the free segment to it, a corner must be closer to the goal
    than the corner the answer stands on, in shortest free path length. Every shortest
    path satisfies this at every step, so the best route is always allowed, as are all
    routes that never turn back; no answer can wander in circles; and it must reach the
    goal within the corners the answer has left. An answer then fails only when the
    problem itself has no path among the corners.
    """

    def __init__(self, graph: CornerGraph | None, mode: str = 'guided',
                 n_obstacles: int | None = None):
        self.mode = resolve_decoding(mode)
        if graph is None and self.mode != 'syntax':
            raise ValueError(f'decoding {self.mode!r} needs the corner graph')
        self.graph = graph
        self.n_obstacles = graph.n_obstacles if n_obstacles is None else int(n_obstacles)
        n = self.n_obstacles
        self._corners = 1 + MAX_VERTICES * np.arange(n)[:, None] + np.arange(MAX_VERTICES)
        self._cost: np.ndarray | None = None
        self._hops: np.ndarray | None = None

    @classmethod
    def for_problem(cls, problem: PlanningProblem, mode: str,
                    deadline: Deadline | None = None, graph: bool = False
                    ) -> 'DialectConstraint':
        """The mask of ``problem`` (already in the dialect frame); the corner graph is
        built only when the mode needs it or ``graph`` asks for it."""
        mode = resolve_decoding(mode)
        if mode == 'syntax' and not graph:
            return cls(None, mode, n_obstacles=len(problem.obstacles))
        return cls(CornerGraph.build(problem, deadline), mode)

    # -- what the guided mask knows (also the baselines' oracle) -----------------------
    @property
    def cost_to_go(self) -> np.ndarray:
        """Shortest free path length to the goal per node [m] (inf = none)."""
        if self._cost is None:
            # The start is never a waypoint: nothing routes through it.
            self._cost = self.graph.cost_to_go(self.graph.goal, no_through=(START,))
        return self._cost

    @property
    def hops(self) -> np.ndarray:
        """Fewest corners to the goal along progressing routes, per node (inf = none)."""
        if self._hops is None:
            g = self.graph
            cost = self.cost_to_go
            hops = np.full(len(g.free), np.inf)
            hops[g.goal] = 0.0
            for u in np.argsort(cost):
                if u == g.goal or not np.isfinite(cost[u]):
                    continue
                nxt = g.visible[u] & (cost < cost[u] - PROGRESS_EPS)
                nxt[START] = False
                if np.any(nxt):
                    hops[u] = 1.0 + float(np.min(hops[nxt]))
            self._hops = hops
        return self._hops

    # -- the mask --------------------------------------------------------------------
    def _allowed_corners(self, state: DecodeState, slots: int) -> np.ndarray:
        """(n_obstacles, 8) corners allowed next; ``slots`` = corners the answer may still name."""
        if slots < 1 or self.n_obstacles == 0:
            return np.zeros(self._corners.shape, dtype=bool)
        if self.mode == 'syntax':
            return np.ones(self._corners.shape, dtype=bool)
        c = self._corners
        ok = self.graph.visible[state.at, c]  # only free nodes see anything
        if self.mode == 'collision':
            if state.visited:
                ok = ok & ~np.isin(c, list(state.visited))
            return ok
        return ok & (self.cost_to_go[c] < self.cost_to_go[state.at] - PROGRESS_EPS) \
            & (self.hops[c] <= slots)

    def vertices(self, state: DecodeState, i: int, slots: int = UNBOUNDED) -> list[int]:
        """Allowed ``v<j>`` after ``o<i>`` from ``state``."""
        return [int(j) for j in np.flatnonzero(self._allowed_corners(state, slots)[i])]

    def obstacles(self, state: DecodeState, slots: int = UNBOUNDED) -> list[int]:
        """Allowed ``o<i>`` from ``state`` (those with at least one allowed corner)."""
        return [int(i) for i in
                np.flatnonzero(self._allowed_corners(state, slots).any(axis=1))]

    def goal_allowed(self, state: DecodeState) -> bool:
        if self.mode == 'syntax':
            return True
        return bool(self.graph.visible[state.at, self.graph.goal])

    def allowed_words(self, state: DecodeState, obstacle: int | None,
                      slots: int = UNBOUNDED) -> list[str]:
        """The words allowed next: ``v<j>`` after ``o<i>`` (``obstacle`` = i), else
        ``o<i>`` and ``G``. Empty = a dead end (the answer ends there, without ``G``)."""
        if obstacle is not None:
            return [f'v{j}' for j in self.vertices(state, obstacle, slots)]
        words = [f'o{i}' for i in self.obstacles(state, slots)]
        return words + (['G'] if self.goal_allowed(state) else [])

    def solvable(self, slots: int = UNBOUNDED) -> bool:
        """Whether some answer of at most ``slots`` corners allowed by the mask reaches
        the goal from the start (``syntax``: always; ``collision``: fewest corners over
        the visibility graph; ``guided``: along progressing routes)."""
        if self.mode == 'syntax':
            return True
        start = DecodeState()
        if self.goal_allowed(start):
            return True
        if self.mode == 'guided':
            return bool(self.obstacles(start, slots))
        return bool(self._fewest_corners() <= slots)

    def _fewest_corners(self) -> float:
        """Corners on the route with the fewest of them, start to goal (BFS; inf = none)."""
        g = self.graph
        seen = np.zeros(len(g.free), dtype=bool)
        seen[START] = True
        frontier, depth = np.array([START]), 0
        while frontier.size:
            if g.visible[frontier, g.goal].any():
                return float(depth)
            nxt = g.visible[frontier].any(axis=0) & ~seen
            nxt[g.goal] = False
            seen |= nxt
            frontier, depth = np.flatnonzero(nxt), depth + 1
        return float('inf')


def walk(constraint: DialectConstraint,
         choose: Callable[[DecodeState, int | None, int, list[str]], str],
         max_corners: int = MAX_CORNERS) -> str:
    """One answer decoded word by word under ``constraint``, as ``llm_local`` decodes.

    ``choose(state, obstacle, slots, words)`` picks one of the allowed ``words`` (never
    empty; ``obstacle``: i after ``o<i>``, else None; ``slots``: corners the answer may
    still name). A dead end ends the answer without ``G`` (the parser rejects it as
    truncated). Used by the model-free baselines (``corner_random``, ``corner_argmin``).
    """
    state = DecodeState()
    words = ['W']
    obstacle = None
    n_corners = 0
    while True:
        slots = max_corners - n_corners
        allowed = constraint.allowed_words(state, obstacle, slots)
        if not allowed:
            return ' '.join(words)
        w = choose(state, obstacle, slots, allowed)
        words.append(w)
        if w == 'G':
            return ' '.join(words)
        if obstacle is None:
            obstacle = int(w[1:])
        else:
            state.step_corner(obstacle, int(w[1:]))
            n_corners += 1
            obstacle = None


def gbnf_grammar(c: DialectConstraint) -> str:
    """GBNF grammar (llama.cpp ``grammar``) of the answers ``c`` allows.

    ``syntax``: ``W (o<i> v<j>){0,16} G`` over the existing obstacle indices. The
    geometric modes get one rule per corner an answer can reach, allowing ``G`` when
    the goal is in sight and every corner the mode allows from there. ``guided``:
    progress makes the language finite (no corner twice), so no memory is needed; only
    the corner budget is not encoded (the server's ``max_tokens`` bounds it).
    ``collision``: the grammar cannot remember the visited corners (that would take
    one rule per set of corners), so a served answer may name a corner again (a loop
    that stays collision-free; the refiner's shortcut removes it) and ``max_tokens``
    bounds its length. Callers check :meth:`DialectConstraint.solvable` first: the
    rule of a start that cannot reach the goal is just ``G`` (an answer the checker
    then rejects).
    """
    if c.mode == 'syntax':
        n = min(c.n_obstacles, MAX_OBSTACLES)  # the dialect has no word past o15
        if not n:
            return 'root ::= " W G"\n'
        lines = [f'root ::= " W" pair{{0,{MAX_CORNERS}}} " G"',
                 'pair ::= " " obs " " vtx',
                 'obs ::= ' + ' | '.join(f'"o{i}"' for i in range(n)),
                 'vtx ::= ' + ' | '.join(f'"v{j}"' for j in range(MAX_VERTICES))]
        return '\n'.join(lines) + '\n'
    state = DecodeState()
    rules: dict[int, str] = {}
    todo = [START]
    while todo:
        a = todo.pop()
        if a in rules:
            continue
        state.at = a  # no visited corners: the grammar has no memory
        alts = ['" G"'] if c.goal_allowed(state) else []
        ok = c._allowed_corners(state, UNBOUNDED)
        for i in range(c.n_obstacles):
            js = [int(j) for j in np.flatnonzero(ok[i])]
            if js:
                alts.append(f'" o{i}" (' + ' | '.join(
                    f'" v{j}" n{CornerGraph.node(i, j)}' for j in js) + ')')
                todo += [CornerGraph.node(i, j) for j in js]
        rules[a] = ' | '.join(alts) if alts else '" G"'
    lines = [f'root ::= " W" n{START}']
    lines += [f'n{a} ::= {body}' for a, body in sorted(rules.items())]
    return '\n'.join(lines) + '\n'
