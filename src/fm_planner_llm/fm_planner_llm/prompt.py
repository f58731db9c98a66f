"""Prompts: the paper's text prompt (JSON answers) and the small model's token dialect.

Generic chat models (Llama-3.1-8B-Instruct + LoRA, any OpenAI-compatible server) get
the paper's prompt: a role line, start P_s, goal P_g, the obstacle list (centres and
sizes), the workspace bounds, the clearance rule and an instruction to answer with
``{"waypoints": [[x, y, z], ...]}``; optional few-shot examples are solved by the
exact ``visibility`` planner on other scenarios. The wording lives in
``templates/*.txt`` (data files), not here.

Small-model dialect
-------------------
The shipped small planner model (``models/fmp-planner-small``) reads and writes a
compact token language in which every word is one token (see :mod:`.tokenizer`)::

    prompt:  S sx sy G gx gy C c o0 x0 y0 d0 o1 x1 y1 d1 ... >
    answer:  W o2 v5 o0 v1 G

Coordinates are quantized to 0.1 m; ``d<i>`` is obstacle i's signed distance from
the straight start-goal line (positive: left of the direction of travel). Obstacles are listed in a canonical order
(descending y, then ascending x, of their quantized centres) after the problem is
mirrored in y when the goal lies north of the start, so that the route always runs
"down" the list. The answer names the interior waypoints as corners of the
obstacles' clearance octagons, ``o<i> v<j>`` = vertex j of
:func:`fm_planner_core.corner_graph.inflated_vertices` (k = 1, counter-
clockwise from the (+x, -y) corner) of the i-th listed obstacle at the problem's
clearance; the model never does coordinate arithmetic. :func:`dialect_frame`
defines the frame, :func:`fm_planner_llm.parser.parse_dialect` decodes an answer.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Iterable, Sequence

from fm_planner_core.geometry import Bounds, Box
from fm_planner_core.planning import PlanningProblem

from .tokenizer import MAX_OBSTACLES, MAX_VERTICES, format_coord

TEMPLATE_DIR = Path(__file__).with_name('templates')
#: Decimal places of coordinates in JSON prompts and answers.
DIGITS = 2


@lru_cache(maxsize=None)
def load_template(name: str) -> str:
    """Text of ``templates/<name>.txt`` (trailing newline stripped)."""
    return (TEMPLATE_DIR / f'{name}.txt').read_text(encoding='utf-8').rstrip('\n')


def _num(v: float, digits: int = DIGITS) -> str:
    s = f'{round(float(v), digits):.{digits}f}'.rstrip('0')
    s = s + '0' if s.endswith('.') else s
    return '0.0' if s in ('-0.0', '-0') else s


def format_point(p: Sequence[float], digits: int = DIGITS) -> str:
    """``[x, y, z]`` with ``digits`` decimals at most [m]."""
    return '[' + ', '.join(_num(v, digits) for v in p) + ']'


def system_prompt() -> str:
    """The role line (system message)."""
    return load_template('system')


def user_prompt(problem: PlanningProblem) -> str:
    """The problem as the paper's prompt text (user message)."""
    obstacle_line = load_template('obstacle')
    lines = [obstacle_line.format(id=o.id or f'o{i + 1}', center=format_point(o.center),
                                  size=format_point(o.size))
             for i, o in enumerate(problem.obstacles)]
    b = problem.bounds
    clearance = _num(problem.clearance)
    reference = 'every obstacle centre' if problem.mode == 'center' else \
        'every obstacle surface'
    return load_template('user').format(
        start=format_point(problem.start), goal=format_point(problem.goal),
        xmin=_num(b.xmin), xmax=_num(b.xmax), ymin=_num(b.ymin), ymax=_num(b.ymax),
        zmin=_num(b.zmin), zmax=_num(b.zmax),
        obstacles='\n'.join(lines) if lines else '(none)', clearance=clearance,
        reference=reference)


def answer_json(waypoints: Iterable[Sequence[float]], digits: int = DIGITS) -> str:
    """The expected answer: ``{"waypoints": [[x, y, z], ...]}``."""
    return json.dumps({'waypoints': [[float(_num(v, digits)) for v in p] for p in waypoints]})


def build_messages(problem: PlanningProblem,
                   examples: Sequence[tuple[PlanningProblem, Sequence]] = ()) -> list[dict]:
    """Chat messages (system, [few-shot user/assistant pairs], user)."""
    msgs = [{'role': 'system', 'content': system_prompt()}]
    intro = load_template('few_shot_intro')
    for ex_problem, ex_waypoints in examples:
        msgs.append({'role': 'user', 'content': intro + '\n' + user_prompt(ex_problem)})
        msgs.append({'role': 'assistant', 'content': answer_json(ex_waypoints)})
    msgs.append({'role': 'user', 'content': user_prompt(problem)})
    return msgs


def chat_example(problem: PlanningProblem, waypoints: Sequence) -> dict:
    """One SFT record in the chat format TRL/Unsloth consume: ``{"messages": [...]}``."""
    msgs = build_messages(problem)
    msgs.append({'role': 'assistant', 'content': answer_json(waypoints)})
    return {'messages': msgs}


def few_shot_examples(n: int, clearance: float, seed: int = 900_000,
                      mode: str = 'surface') -> list[tuple[PlanningProblem, list]]:
    """``n`` solved examples (random scenarios, ``visibility`` labels) for few-shot prompts."""
    from fm_planner_core.planners.visibility import VisibilityPlanner
    from fm_planner_core.planning import Deadline, PlanningError
    from fm_planner_core.scenarios import random_scenario
    planner = VisibilityPlanner()
    out = []
    s = seed
    while len(out) < n:
        sc = random_scenario(s, n_obstacles=(2, 4), clearance=clearance)
        s += 1
        problem = sc.problem(clearance=clearance, mode=mode)
        try:
            res = planner.plan(problem, Deadline(5.0))
        except PlanningError:
            continue
        out.append((problem, res.waypoints))
    return out


# -- small-model dialect ----------------------------------------------------------------

@dataclass(frozen=True)
class DialectFrame:
    """The problem as the small model sees it.

    Attributes:
        problem: the problem mirrored in y when needed (``flip_y``) and with its
            obstacles in canonical order; answer indices refer to this problem.
        flip_y: whether y was negated (goal north of start).
        order: ``order[i]`` = index in the original problem of canonical obstacle i.
    """

    problem: PlanningProblem
    flip_y: bool
    order: tuple[int, ...]

    def to_original(self, p: Sequence[float]) -> tuple[float, float, float]:
        """A point of the frame back in the original problem's coordinates [m]."""
        x, y, z = (float(v) for v in p)
        return (x, -y, z) if self.flip_y else (x, y, z)


def _flip_box(b: Box) -> Box:
    c = b.center
    return Box((c[0], -c[1], c[2]), b.size, b.id, b.label, b.confidence)


def dialect_frame(problem: PlanningProblem) -> DialectFrame:
    """Mirror (when the goal is north of the start) and order obstacles canonically."""
    flip = problem.goal[1] > problem.start[1]
    obstacles = list(problem.obstacles)
    start, goal, b = problem.start, problem.goal, problem.bounds
    if flip:
        obstacles = [_flip_box(o) for o in obstacles]
        start = (start[0], -start[1], start[2])
        goal = (goal[0], -goal[1], goal[2])
        b = Bounds(b.xmin, b.xmax, -b.ymax, -b.ymin, b.zmin, b.zmax)
    order = sorted(range(len(obstacles)),
                   key=lambda i: (-float(format_coord(obstacles[i].center[1])),
                                  float(format_coord(obstacles[i].center[0])), i))
    framed = problem.with_(start=start, goal=goal, bounds=b,
                           obstacles=tuple(obstacles[i] for i in order))
    return DialectFrame(framed, flip, tuple(order))


def lateral_offset(start: Sequence[float], goal: Sequence[float],
                   point: Sequence[float]) -> float:
    """Signed planar distance [m] of ``point`` from the start-goal line (+ = left of travel)."""
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    n = math.hypot(dx, dy)
    if n < 1e-9:
        return math.hypot(point[0] - start[0], point[1] - start[1])
    return (dx * (point[1] - start[1]) - dy * (point[0] - start[0])) / n


#: Planar box size [m] the dialect assumes when it gives no extents (the paper's cubes).
DEFAULT_BOX_SIZE = '1.0'


def dialect_prompt(frame: DialectFrame, extents: bool = False) -> str:
    """``S sx sy G gx gy C c o0 x y d [w h] ... >`` for a framed problem.

    ``d`` is the obstacle centre's signed offset from the start-goal line
    (:func:`lateral_offset`), given so that the small model need not multiply.
    With ``extents`` (dialect version 2, ``"extents": true`` in the model's
    ``fmp.json``), a box whose planar size is not the 1 m default also gets its size
    ``w h`` (x, y) [m]; 1 m cubes read as in version 1.

    Raises ValueError when the problem has more obstacles than the dialect has
    index tokens (:data:`~fm_planner_llm.tokenizer.MAX_OBSTACLES`).
    """
    p = frame.problem
    if len(p.obstacles) > MAX_OBSTACLES:
        raise ValueError(f'the small-model dialect takes at most {MAX_OBSTACLES} '
                         f'obstacles, got {len(p.obstacles)}')
    words = ['S', format_coord(p.start[0]), format_coord(p.start[1]),
             'G', format_coord(p.goal[0]), format_coord(p.goal[1]),
             'C', format_coord(p.clearance)]
    for i, o in enumerate(p.obstacles):
        words += [f'o{i}', format_coord(o.center[0]), format_coord(o.center[1]),
                  format_coord(lateral_offset(p.start, p.goal, o.center))]
        if extents:
            size = [format_coord(o.size[0]), format_coord(o.size[1])]
            if size != [DEFAULT_BOX_SIZE] * 2:
                words += size
    words.append('>')
    return ' '.join(words)


def dialect_answer(vertex_ids: Iterable[Sequence[int]]) -> str:
    """``W o<i> v<j> ... G`` from (canonical obstacle index, vertex index) pairs."""
    words = ['W']
    for i, j in vertex_ids:
        if not (0 <= int(i) < MAX_OBSTACLES and 0 <= int(j) < MAX_VERTICES):
            raise ValueError(f'vertex id {(i, j)} is outside the dialect')
        words += [f'o{int(i)}', f'v{int(j)}']
    words.append('G')
    return ' '.join(words)
