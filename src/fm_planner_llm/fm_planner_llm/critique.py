"""Critique and revise (LLM-Modulo): the shared checker's first violation, told back to the model.

When an answer collides, :func:`critique` asks the shared collision checker
(:meth:`fm_planner_core.geometry.CollisionChecker.first_violation`, the one checker
of the project) where the answer first breaks the rules: which segment, which
obstacle, and by how much the clearance is missed. The backends hand that back to
the model as a follow-up and let it answer again, at most ``critique_rounds`` times:

* chat models (``llm_openai``): :func:`critique_message`, a follow-up user message
  (template ``templates/critique.txt``) after the model's own answer;
* the small dialect model (``llm_local``): :func:`revision_prompt`, the prompt, the
  previous answer and the critique in dialect words, then ``>``; the model was
  trained on such revision records (``train --stream-revision-fraction``, built by
  :func:`revision_record`)::

      S ... o3 x y d > W o1 v2 G o1 v2 G o3 0.4 >      (then the new answer: W ... G)
      |--- problem --| |- answer -| |segment| |obstacle, missed by [m]|

  The segment is named by its two ends (``S``, ``G`` or a corner ``o<i> v<j>``);
  the obstacle by its index in the prompt; the depth is the clearance minus the
  segment's distance to the obstacle, on the 0.1 m grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from fm_planner_core.planning import PlanningProblem

from .prompt import DialectFrame, format_point, load_template
from .tokenizer import format_coord


@dataclass(frozen=True)
class Critique:
    """Where an answer first breaks the rules (from the shared checker).

    Attributes:
        kind: 'collision', 'out_of_bounds' or 'non_finite' (the checker's kinds).
        segment: index of the offending segment (0 = start to the first waypoint) or,
            for 'out_of_bounds' / 'non_finite', of the offending point.
        waypoints: the checked polyline (start and goal included) [m].
        obstacle: index of the obstacle in ``problem.obstacles`` (collision), else -1.
        obstacle_id: its id ('' when none).
        distance: the segment's distance to the obstacle (surface or centre, per the
            problem's mode) [m]; NaN unless collision.
        clearance: the required distance [m].
    """

    kind: str
    segment: int
    waypoints: tuple
    obstacle: int = -1
    obstacle_id: str = ''
    distance: float = float('nan')
    clearance: float = 0.0

    @property
    def depth(self) -> float:
        """How far [m] the clearance is missed (collision), else NaN."""
        return self.clearance - self.distance if self.kind == 'collision' else math.nan


def critique(problem: PlanningProblem, waypoints: Sequence, checker=None) -> Critique | None:
    """The first violation of ``waypoints`` (start..goal) in ``problem``, or None if free."""
    checker = checker or problem.checker()
    pts = tuple(tuple(float(v) for v in p) for p in waypoints)
    v = checker.first_violation(pts)
    if v is None:
        return None
    return Critique(v.kind, v.segment, pts, v.obstacle_index, v.obstacle_id or '',
                    v.distance, float(problem.clearance))


def critique_message(problem: PlanningProblem, c: Critique) -> str:
    """The follow-up user message of a chat model after a colliding answer."""
    if c.kind == 'collision':
        o = problem.obstacles[c.obstacle]
        a, b = c.waypoints[c.segment], c.waypoints[c.segment + 1]
        detail = load_template('critique_collision').format(
            segment=c.segment + 1, a=format_point(a), b=format_point(b),
            obstacle=o.id or f'o{c.obstacle + 1}', center=format_point(o.center),
            size=format_point(o.size), distance=f'{c.distance:.2f}',
            clearance=f'{c.clearance:.2f}', depth=f'{c.depth:.2f}')
    elif c.kind == 'out_of_bounds':
        detail = load_template('critique_bounds').format(
            point=c.segment + 1, p=format_point(c.waypoints[c.segment]))
    else:
        detail = load_template('critique_bounds').format(point=c.segment + 1, p='(not finite)')
    return load_template('critique').format(detail=detail)


# -- small-model dialect ----------------------------------------------------------------

def _point_words(answer_pairs: Sequence[tuple[int, int]], k: int) -> list[str]:
    """Dialect words of point ``k`` of [start, corners..., goal]."""
    if k == 0:
        return ['S']
    if k == len(answer_pairs) + 1:
        return ['G']
    i, j = answer_pairs[k - 1]
    return [f'o{i}', f'v{j}']


def answer_pairs(answer: str) -> list[tuple[int, int]]:
    """(obstacle, vertex) pairs of a dialect answer ``W o<i> v<j> ... G``."""
    w = answer.split()
    w = w[w.index('W') + 1:] if 'W' in w else w
    out = []
    for a, b in zip(w[0::2], w[1::2]):
        if not (a.startswith('o') and b.startswith('v')):
            break
        out.append((int(a[1:]), int(b[1:])))
    return out


def dialect_critique(frame: DialectFrame, answer: str, c: Critique) -> str | None:
    """The critique words ``<from> <to> o<k> <depth>`` of a colliding dialect answer.

    ``c`` is the critique of the answer's waypoints in the *original* problem (the
    obstacle index is mapped to the prompt's canonical order here). None when the
    violation is no collision (the dialect has no words for the bounds).
    """
    if c.kind != 'collision' or c.obstacle < 0:
        return None
    pairs = answer_pairs(answer)
    canonical = frame.order.index(c.obstacle)
    words = (_point_words(pairs, c.segment) + _point_words(pairs, c.segment + 1)
             + [f'o{canonical}', format_coord(max(0.0, c.depth))])
    return ' '.join(words)


def revision_prompt(prompt: str, answer: str, critique_words: str) -> str:
    """``<prompt> <answer> <critique> >``: what the dialect model revises from."""
    return f'{prompt} {answer.strip()} {critique_words} >'


def revision_record(frame: DialectFrame, problem: PlanningProblem, prompt: str,
                    wrong: str, label: str) -> dict | None:
    """A training record: revise the colliding dialect answer ``wrong`` to ``label``.

    None when ``wrong`` does not collide (nothing to critique).
    """
    from .parser import parse_dialect
    parsed = parse_dialect(wrong, problem)
    if not parsed.ok:
        return None
    c = critique(problem, parsed.waypoints)
    if c is None:
        return None
    words = dialect_critique(frame, wrong, c)
    if words is None:
        return None
    return {'prompt': revision_prompt(prompt, wrong, words), 'completion': label}
