"""``vlm_openai`` (:class:`VLMPlanner`): the paper's VLM planner over an OpenAI-compatible
endpoint.

The bird's-eye map (:mod:`fm_planner_llm.map_render`) goes to a vision model as a base64
PNG content part with the instruction and few-shot examples (map + solved waypoints);
the answer is parsed and refined as :class:`~.openai_planner.OpenAIPlanner` does,
interpolated at 0.1 m.
"""

from __future__ import annotations

import math
from typing import Sequence

from fm_planner_core.params import ParamSpec
from fm_planner_core.planning import ErrorCode, PlanningError, PlanningProblem

from .openai_planner import OPENAI_SCHEMA, OpenAIPlanner


def _override(schema, **changes) -> tuple[ParamSpec, ...]:
    """``schema`` with some entries' fields replaced (``name -> {field: value}``)."""
    from dataclasses import replace
    out = []
    for p in schema:
        out.append(replace(p, **changes[p.name]) if p.name in changes else p)
    return tuple(out)


#: Parameters of ``vlm_openai``: those of ``llm_openai`` with other defaults, plus the map.
VLM_SCHEMA: tuple[ParamSpec, ...] = _override(
    OPENAI_SCHEMA,
    endpoint={'default': 'openai-gpt-4o', 'description': 'preset name (needs vision: true)'},
    few_shot={'default': 3, 'description': 'solved example maps (paper: 3)'},
) + (
    ParamSpec('image_height', 768, 'map height [px]', 100, 4096),
    ParamSpec('step', 0.1, 'interpolation step [m] (paper: 0.1)', 0.01, 1.0),
)


class VLMPlanner(OpenAIPlanner):
    """``vlm_openai``: the paper's VLM planner (bird's-eye map image + instruction).

    Parameters as :class:`OpenAIPlanner`, plus:
        few_shot: solved example maps sent before the query (paper: 3, default 3).
        image_height: map height [px] (default 768).
        step: interpolation step of the refined path [m] (paper: 0.1).
        detail: OpenAI image detail hint, ``low`` | ``high`` | ``auto`` (default auto).
    """

    id = 'vlm_openai'
    param_schema = VLM_SCHEMA
    default_endpoint = 'openai-gpt-4o'

    def __init__(self, **params):
        params.setdefault('few_shot', 3)
        super().__init__(**params)
        self.image_height = int(params.get('image_height', 768))
        self.step = float(params.get('step', 0.1))
        self.detail = str(params.get('detail', 'auto'))
        if not (math.isfinite(self.step) and self.step > 0):
            raise PlanningError(ErrorCode.INVALID_REQUEST, f'step must be > 0, got {self.step}')
        if self.endpoint.prompt_format != 'paper':
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'{self.id} needs prompt_format "paper", endpoint '
                                f'{self.endpoint.name!r} has {self.endpoint.prompt_format!r}')

    def build_request(self, problem: PlanningProblem, sample_index: int = 0):
        body = self.sampling_fields(sample_index)
        body['messages'] = build_vlm_messages(problem, self._examples(problem),
                                              self.image_height, self.detail)
        self._add_response_format(body)
        return 'chat', body, None

    def refine_problem(self, problem: PlanningProblem) -> PlanningProblem:
        return problem.with_(step=min(self.step, problem.step))


def _image_part(problem: PlanningProblem, height: int, detail: str) -> dict:
    from ..map_render import render_map
    url = render_map(problem, height_px=height).data_url()
    part: dict = {'type': 'image_url', 'image_url': {'url': url}}
    if detail in ('low', 'high'):
        part['image_url']['detail'] = detail
    return part


def build_vlm_messages(problem: PlanningProblem,
                       examples: Sequence[tuple[PlanningProblem, Sequence]] = (),
                       height: int = 768, detail: str = 'auto') -> list[dict]:
    """Chat messages for the VLM: system role, few-shot (map, waypoints) pairs, query.

    Only the start and goal are given as text, as in the paper; obstacles are in the
    image. Content parts follow the OpenAI format that vLLM, llama.cpp, Ollama and
    NIM accept: ``{"type": "text", "text": ...}`` and ``{"type": "image_url",
    "image_url": {"url": "data:image/png;base64,..."}}``.
    """
    from .. import prompt
    system = prompt.load_template('vlm_system')
    user_tpl = prompt.load_template('vlm_user')
    msgs: list[dict] = [{'role': 'system', 'content': system}]

    def user(p: PlanningProblem) -> dict:
        text = user_tpl.format(start=prompt.format_point(p.start),
                               goal=prompt.format_point(p.goal),
                               clearance=prompt._num(p.clearance))
        return {'role': 'user', 'content': [{'type': 'text', 'text': text},
                                            _image_part(p, height, detail)]}

    for ex_problem, ex_waypoints in examples:
        msgs.append(user(ex_problem))
        msgs.append({'role': 'assistant', 'content': prompt.answer_json(ex_waypoints)})
    msgs.append(user(problem))
    return msgs

