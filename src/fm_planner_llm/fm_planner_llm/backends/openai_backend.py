"""Compatibility names: the OpenAI-compatible backends now live in three modules.

* :mod:`.openai_transport` - :class:`EndpointClient` (HTTP, retries, deadline, size cap,
  record/replay);
* :mod:`.openai_planner` - ``llm_openai``, :class:`OpenAIPlanner`;
* :mod:`.vlm_planner` - ``vlm_openai``, :class:`VLMPlanner`.

Kept only because the ``fm_planner.planners`` entry points in this package's setup.py
still name ``fm_planner_llm.backends.openai_backend:OpenAIPlanner`` / ``:VLMPlanner``;
delete this file once they name ``fm_planner_llm.backends.openai_planner:OpenAIPlanner``
and ``fm_planner_llm.backends.vlm_planner:VLMPlanner``.
"""

from .openai_planner import OpenAIPlanner
from .vlm_planner import VLMPlanner

__all__ = ['OpenAIPlanner', 'VLMPlanner']
