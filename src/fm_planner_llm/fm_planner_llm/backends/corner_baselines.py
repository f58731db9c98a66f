"""Model-free baselines of the small model: ``corner_random`` and ``corner_argmin``.

They answer in the small model's dialect under the same decoding mask
(:class:`~fm_planner_llm.constrained.DialectConstraint`, any mode), word by word
(:func:`~fm_planner_llm.constrained.walk`), and their answers go through the same
parser, checker, refiner and selection (:func:`~fm_planner_llm.sampling.select`) as
``llm_local``'s, so their numbers are comparable with the model's: whatever a baseline
achieves in a mode is what the mask (plus the refiner) achieves without any model.

* ``corner_random``: every word uniformly among the allowed ones (``samples`` answers,
  seeded per query with ``seed``).
* ``corner_argmin``: the allowed word that minimises segment length + exact cost-to-go
  (shortest free path over the corner graph, Dijkstra from the goal: what ``guided``'s
  mask knows) [m]; ``G`` wins ties. Under ``guided`` and ``collision`` that is the
  exact shortest path among the corners; under ``syntax`` (the mask allows segments
  through obstacles) it is the straight line ``W G``.
"""

from __future__ import annotations

import random
import time

from fm_planner_core.params import ParamSpec
from fm_planner_core.planning import (Deadline, ErrorCode, Planner, PlanningError,
                                      PlanningProblem, PlanResult)

from ..constrained import (DECODING_CHOICES, DEFAULT_DECODING, MAX_CORNERS, CornerGraph,
                           DecodeState, DialectConstraint, resolve_decoding, walk)
from ..parser import parse_dialect
from ..prompt import dialect_frame
from ..sampling import dialect_result, select
from ..tokenizer import MAX_OBSTACLES

_SCHEMA = (
    ParamSpec('decoding', DEFAULT_DECODING, "the mask (fm_planner_llm.constrained): "
              "'syntax', 'collision' or 'guided' (as llm_local's)", choices=DECODING_CHOICES),
    ParamSpec('seed', 0, 'RNG seed, re-applied per query (reproducible plans)', 0,
              2 ** 31 - 1),
    ParamSpec('samples', 4, 'answers per query (the shortest valid wins, as llm_local)', 1,
              64),
)


class _CornerBaseline(Planner):
    """A dialect answerer without a model: :meth:`choose` picks each word."""

    param_schema = _SCHEMA
    needs_cost = False

    def __init__(self, decoding: str = DEFAULT_DECODING, seed: int = 0, samples: int = 4,
                 **params):
        super().__init__(decoding=decoding, seed=seed, samples=samples, **params)
        self.decoding = resolve_decoding(decoding)
        if int(samples) < 1:
            raise ValueError(f'samples must be >= 1, got {samples}')
        self.samples = int(samples)
        self.seed = int(seed)
        self.model_id = self.id  # attribution: no weights, the policy's name
        self.model_sha256 = ''

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        t0 = time.monotonic()
        frame = dialect_frame(problem)
        if len(frame.problem.obstacles) > MAX_OBSTACLES:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'the dialect names at most {MAX_OBSTACLES} obstacles, got '
                                f'{len(frame.problem.obstacles)}')
        c = DialectConstraint.for_problem(frame.problem, self.decoding, deadline,
                                          graph=self.needs_cost)
        if not c.solvable(MAX_CORNERS):
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                'no collision-free route through the corners of the '
                                'clearance zones: the goal is walled off at this '
                                'clearance', 'W')
        rng = random.Random(self.seed)
        texts = []
        for _ in range(self.samples):
            deadline.check(self.id)
            texts.append(walk(c, lambda state, obstacle, slots, words:
                              self.choose(c, state, obstacle, slots, words, rng)))
        sel = select(problem, texts, parse=lambda t: parse_dialect(t, problem))
        return dialect_result(self.id, problem, texts, sel, self.decoding, t0,
                              format='dialect')

    def choose(self, c: DialectConstraint, state: DecodeState, obstacle: int | None,
               slots: int, words: list[str], rng: random.Random) -> str:
        """One of ``words`` (see :func:`~fm_planner_llm.constrained.walk`)."""
        raise NotImplementedError


class CornerRandomPlanner(_CornerBaseline):
    """``corner_random``: uniform choice among the words the mask allows."""

    id = 'corner_random'

    def choose(self, c, state, obstacle, slots, words, rng):
        return rng.choice(words)


class CornerArgminPlanner(_CornerBaseline):
    """``corner_argmin``: the allowed word of least segment + cost-to-go [m]; deterministic,
    so all ``samples`` answers are the same (evaluated once)."""

    id = 'corner_argmin'
    needs_cost = True

    def choose(self, c, state, obstacle, slots, words, rng):
        g = c.graph

        def cost(node: int) -> float:
            return float(g.lengths[state.at, node] + c.cost_to_go[node])

        def word_cost(w: str) -> float:
            if w == 'G':
                return cost(g.goal)
            if obstacle is not None:  # v<j> after o<i>
                return cost(CornerGraph.node(obstacle, int(w[1:])))
            i = int(w[1:])  # o<i>: its best allowed corner
            return min(cost(CornerGraph.node(i, j)) for j in c.vertices(state, i, slots))

        # min() keeps the first of equal costs: G (listed last) is moved first to win ties.
        return min(sorted(words, key=lambda w: w != 'G'), key=word_cost)
