"""Parameter schemas of the OpenAI-compatible backends (``llm_openai``, ``vlm_openai``).

Presets for NIM, Hugging Face, vLLM, llama.cpp and Ollama live in
``config/endpoints.yaml``; ``''`` / ``0`` / ``-1`` mean "keep the preset's value".
"""

from __future__ import annotations

from fm_planner_core.params import ParamSpec

OPENAI_SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec('endpoint', 'llamacpp-fmp-small', 'preset name in endpoints_file'),
    ParamSpec('endpoints_file', '', "YAML presets; '' = config/endpoints.yaml or "
              '$FMP_ENDPOINTS_FILE'),
    ParamSpec('base_url', '', "override the preset's base_url ('' = keep)"),
    ParamSpec('model', '', "override the preset's model ('' = keep)"),
    ParamSpec('temperature', -1.0, 'override; -1 = preset', -1.0, 2.0),
    ParamSpec('max_tokens', 0, 'override; 0 = preset', 0, 131072),
    ParamSpec('timeout', 0.0, 'one HTTP attempt [s]; 0 = preset (the deadline caps all)',
              0.0, 600.0),
    ParamSpec('samples', 1, 'answers per query; the shortest valid wins', 1, 64),
    ParamSpec('few_shot', 0, 'solved examples in the paper prompt', 0, 8),
    ParamSpec('decoding', 'visible', "small-model dialect with llama.cpp grammar: 'visible' = "
              "only corners reachable by free segments, 'grammar' = syntax only",
              choices=('visible', 'grammar')),
    ParamSpec('record_path', '', "JSONL record of every call ('' = off)"),
    ParamSpec('replay_path', '', "answer from a JSONL record ('' = off)"),
)


def _override(schema, **changes) -> tuple[ParamSpec, ...]:
    from dataclasses import replace
    out = []
    for p in schema:
        out.append(replace(p, **changes[p.name]) if p.name in changes else p)
    return tuple(out)


VLM_SCHEMA: tuple[ParamSpec, ...] = _override(
    OPENAI_SCHEMA,
    endpoint={'default': 'openai-gpt-4o', 'description': 'preset name (needs vision: true)'},
    few_shot={'default': 3, 'description': 'solved example maps (paper: 3)'},
) + (
    ParamSpec('image_height', 768, 'map height [px]', 100, 4096),
    ParamSpec('step', 0.1, 'interpolation step [m] (paper: 0.1)', 0.01, 1.0),
)
