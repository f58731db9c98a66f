"""Per-backend node parameters: ``<planner_id>.<name>`` -> constructor keyword ``name``.

The planner node declares every entry of :data:`BACKEND_PARAMS` as the ROS parameter
``<planner_id>.<name>`` with its descriptor, and passes the current values as keyword
arguments to :func:`fm_planner_core.planning.create_planner`. Adding a backend's
parameters is adding an entry here (and, for the defaults file, to
``config/planner.yaml``); nothing in the node changes.

ROS parameters cannot be None: use 0 / '' where the backend means "not set" and say so
in the description (the classical planners read ``cell_size = 0`` as "use ``cells``").
"""

from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor


def param(default: Any, description: str, lo: float | None = None, hi: float | None = None,
          step: float = 0, read_only: bool = False) -> tuple[Any, ParameterDescriptor]:
    """A (default, descriptor) pair; ``lo``/``hi`` set an integer or floating range."""
    d = ParameterDescriptor(description=description, read_only=read_only)
    if lo is not None and hi is not None:
        if isinstance(default, bool):
            pass
        elif isinstance(default, int):
            d.integer_range = [IntegerRange(from_value=int(lo), to_value=int(hi),
                                            step=int(step))]
        elif isinstance(default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(lo),
                                                         to_value=float(hi), step=float(step))]
    return default, d


#: planner id -> {parameter name: (default, ParameterDescriptor)}.
BACKEND_PARAMS: dict[str, dict[str, tuple[Any, ParameterDescriptor]]] = {
    'astar': {
        'cells': param(50, 'grid cells per axis over the bounds (paper: 50)', 2, 2000),
        'cell_size': param(0.0, 'square cell edge [m]; 0 = use cells', 0.0, 5.0),
        'connectivity': param(4, '4 (paper, Manhattan heuristic) or 8 (octile)', 4, 8, 4),
    },
    'greedy': {
        'cells': param(50, 'grid cells per axis (paper: 50)', 2, 2000),
        'cell_size': param(0.0, 'square cell edge [m]; 0 = use cells', 0.0, 5.0),
        'max_steps': param(500, 'step budget K_max (paper: 500)', 1, 1_000_000),
        'seed': param(0, 'seed of the random moves at local minima', 0, 2 ** 31 - 1),
    },
    'rrt': {
        'step': param(0.12, 'steering step delta [m] (paper: one 0.12 m cell)', 0.001, 10.0),
        'goal_tolerance': param(0.24, 'goal radius epsilon [m] (paper: two cells)',
                                0.001, 10.0),
        'max_iterations': param(20000, 'samples before giving up', 1, 10_000_000),
        'seed': param(0, 'sampling seed', 0, 2 ** 31 - 1),
        'goal_bias': param(0.0, 'probability of sampling the goal (paper: 0)', 0.0, 0.99),
    },
    'visibility': {
        'arc_segments': param(1, 'polygon edges per 90 deg of a rounded corner (1 = octagon)',
                              1, 32),
        'max_arc_segments': param(8, 'refine the polygons (x2) up to this when no path is '
                                  'found (narrow gaps)', 1, 64),
    },
    'llm_local': {
        'model_path': param('', "local transformers model directory; '' = the shipped small "
                            'planner model (fm_planner_llm/models/fmp-planner-small)'),
        'adapter_path': param('', "PEFT LoRA adapter directory ('' = none)"),
        'samples': param(4, 'answers drawn per query in one batch (self-consistency: the '
                         'shortest valid one wins; the first is greedy)', 1, 64),
        'temperature': param(0.7, 'sampling temperature of answers 2..samples', 0.0, 5.0),
        'max_new_tokens': param(0, 'generation limit; 0 = 36 (small-model dialect) / 512 '
                                '(chat models)', 0, 8192),
        'device': param('cpu', "'cpu', 'cuda' or 'auto'"),
        'seed': param(0, 'torch seed, re-applied per query (reproducible plans)', 0,
                      2 ** 31 - 1),
        'threads': param(0, 'torch CPU threads (0 = torch default)', 0, 256),
        'decoding': param('visible', "dialect models: 'visible' = grammar + collision-aware "
                          "mask (fm_planner_llm.constrained), 'grammar' = grammar only"),
    },
}

# OpenAI-compatible servers (NIM, Hugging Face, vLLM, llama.cpp, Ollama): presets live in
# config/endpoints.yaml; '' / 0 / -1 mean "keep the preset's value".
_OPENAI = {
    'endpoint': param('llamacpp-fmp-small', 'preset name in endpoints_file'),
    'endpoints_file': param('', "YAML presets; '' = config/endpoints.yaml or "
                            '$FMP_ENDPOINTS_FILE'),
    'base_url': param('', "override the preset's base_url ('' = keep)"),
    'model': param('', "override the preset's model ('' = keep)"),
    'temperature': param(-1.0, 'override; -1 = preset', -1.0, 2.0),
    'max_tokens': param(0, 'override; 0 = preset', 0, 131072),
    'timeout': param(0.0, 'one HTTP attempt [s]; 0 = preset (the deadline caps all)',
                     0.0, 600.0),
    'samples': param(1, 'answers per query; the shortest valid wins', 1, 64),
    'few_shot': param(0, 'solved examples in the paper prompt', 0, 8),
    'decoding': param('visible', "small-model dialect with llama.cpp grammar: 'visible' = "
                      "only corners reachable by free segments, 'grammar' = syntax only"),
    'record_path': param('', "JSONL record of every call ('' = off)"),
    'replay_path': param('', "answer from a JSONL record ('' = off)"),
}
BACKEND_PARAMS['llm_openai'] = _OPENAI
BACKEND_PARAMS['vlm_openai'] = {
    **_OPENAI,
    'endpoint': param('openai-gpt-4o', 'preset name (needs vision: true)'),
    'few_shot': param(3, 'solved example maps (paper: 3)', 0, 8),
    'image_height': param(768, 'map height [px]', 100, 4096),
    'step': param(0.1, 'interpolation step [m] (paper: 0.1)', 0.01, 1.0),
}
