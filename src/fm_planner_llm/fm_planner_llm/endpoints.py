"""Named OpenAI-compatible endpoints, loaded from YAML.

Every server the planner talks to (NVIDIA NIM, a Hugging Face endpoint, vLLM,
llama.cpp's server, Ollama) speaks the OpenAI chat-completions protocol; what
differs is the base URL, the model name, where the API key comes from and which
request options the server accepts. One :class:`EndpointConfig` holds exactly that,
and ``config/endpoints.yaml`` names the presets, e.g.::

    defaults:
      timeout: 60.0
    endpoints:
      nim-llama-3.1-8b:
        base_url: https://integrate.api.nvidia.com/v1
        model: meta/llama-3.1-8b-instruct
        api_key_env: NVIDIA_API_KEY

API keys are never stored in the file: ``api_key_env`` names the environment
variable that holds the key.

Pure Python (no rclpy, no HTTP).
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Mapping

import yaml

#: Request body formats the backend can send.
API_KINDS = ('chat', 'completions')
#: ``response_format`` values: plain text, OpenAI JSON mode, or a JSON schema for the
#: waypoint list (vLLM, llama.cpp and NIM accept ``json_schema``; Ollama accepts both).
RESPONSE_FORMATS = ('text', 'json_object', 'json_schema')
#: Prompt dialects: ``paper`` = the natural-language few-shot prompt of the paper
#: (fm_planner_llm.prompt); ``fmp`` = the compact serialization the shipped small
#: planner model was trained on (see its model card); ``fmp2`` = the same with the sizes
#: of boxes that are not 1 m cubes (dialect version 2, ``"extents": true`` in fmp.json).
PROMPT_FORMATS = ('paper', 'fmp', 'fmp2')

ENV_ENDPOINTS_FILE = 'FMP_ENDPOINTS_FILE'


class EndpointConfigError(ValueError):
    """An endpoint file or entry is malformed (message names the entry and field)."""


@dataclass(frozen=True)
class EndpointConfig:
    """One OpenAI-compatible endpoint.

    Attributes:
        name: preset name (key in the YAML file).
        base_url: API root including the version, e.g. ``http://127.0.0.1:8080/v1``.
        model: model name as the server knows it.
        api_key_env: environment variable holding the API key; empty = no key.
        key_required: when true and the variable is unset, the endpoint is unavailable
            (hosted APIs); local servers accept any key.
        api: ``chat`` (/chat/completions) or ``completions`` (/completions, raw prompt).
        prompt_format: ``paper``, ``fmp`` or ``fmp2`` (see :data:`PROMPT_FORMATS`).
        response_format: ``text``, ``json_object`` or ``json_schema``; dropped
            automatically (once, then remembered) when the server rejects it.
        vision: the model accepts image content parts (needed by ``vlm_openai``).
        timeout: upper bound of one HTTP attempt [s]; the planner's deadline still
            caps the whole call including retries.
        connect_timeout: TCP/TLS connect bound of one attempt [s].
        max_tokens: completion token limit.
        temperature: sampling temperature.
        top_p: nucleus sampling (None = server default).
        seed: sampling seed sent to servers that honour it (None = not sent).
        stop: stop sequences.
        max_retries: retries after the first attempt on 429/5xx/connection errors.
        backoff_initial: first backoff delay [s]; doubles per retry (jittered).
        backoff_max: largest backoff delay [s] (a longer Retry-After is honoured
            only while it fits in the deadline).
        max_concurrency: requests in flight at once to this endpoint (per process).
        headers: extra HTTP headers.
        extra_body: extra JSON fields merged into every request body.
        description: free text for docs and the benchmark table.
    """

    name: str
    base_url: str
    model: str
    api_key_env: str = ''
    key_required: bool = False
    api: str = 'chat'
    prompt_format: str = 'paper'
    response_format: str = 'text'
    vision: bool = False
    timeout: float = 60.0
    connect_timeout: float = 5.0
    max_tokens: int = 512
    temperature: float = 0.2
    top_p: float | None = None
    seed: int | None = None
    stop: tuple[str, ...] = ()
    max_retries: int = 3
    backoff_initial: float = 0.5
    backoff_max: float = 8.0
    max_concurrency: int = 4
    headers: Mapping[str, str] = field(default_factory=dict)
    extra_body: Mapping[str, Any] = field(default_factory=dict)
    description: str = ''

    def __post_init__(self):
        object.__setattr__(self, 'stop', tuple(str(s) for s in (self.stop or ())))
        object.__setattr__(self, 'headers', dict(self.headers or {}))
        object.__setattr__(self, 'extra_body', dict(self.extra_body or {}))
        object.__setattr__(self, 'base_url', str(self.base_url).rstrip('/'))
        self.validate()

    def validate(self) -> None:
        """Raise :class:`EndpointConfigError` naming the first bad field."""
        def bad(what):
            raise EndpointConfigError(f'endpoint {self.name!r}: {what}')
        if not self.name:
            bad('needs a name')
        if not self.base_url.startswith(('http://', 'https://')):
            bad(f'base_url must start with http:// or https://, got {self.base_url!r}')
        if not self.model:
            bad('needs a model name')
        if self.api not in API_KINDS:
            bad(f'api must be one of {API_KINDS}, got {self.api!r}')
        if self.prompt_format not in PROMPT_FORMATS:
            bad(f'prompt_format must be one of {PROMPT_FORMATS}, got {self.prompt_format!r}')
        if self.response_format not in RESPONSE_FORMATS:
            bad(f'response_format must be one of {RESPONSE_FORMATS}, '
                f'got {self.response_format!r}')
        for fname in ('timeout', 'connect_timeout', 'backoff_initial', 'backoff_max'):
            v = getattr(self, fname)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                bad(f'{fname} must be a positive number [s], got {v!r}')
        if not (isinstance(self.temperature, (int, float)) and 0.0 <= self.temperature <= 2.0):
            bad(f'temperature must be in [0, 2], got {self.temperature!r}')
        if self.top_p is not None and not (0.0 < float(self.top_p) <= 1.0):
            bad(f'top_p must be in (0, 1], got {self.top_p!r}')
        if not (isinstance(self.max_tokens, int) and 1 <= self.max_tokens <= 131072):
            bad(f'max_tokens must be an integer in [1, 131072], got {self.max_tokens!r}')
        if not (isinstance(self.max_retries, int) and 0 <= self.max_retries <= 20):
            bad(f'max_retries must be an integer in [0, 20], got {self.max_retries!r}')
        if not (isinstance(self.max_concurrency, int) and 1 <= self.max_concurrency <= 256):
            bad(f'max_concurrency must be an integer in [1, 256], got {self.max_concurrency!r}')

    # -- keys -----------------------------------------------------------------
    def api_key(self) -> str | None:
        """The key from ``api_key_env``, or None when no variable is named or it is unset."""
        if not self.api_key_env:
            return None
        return os.environ.get(self.api_key_env) or None

    def availability(self) -> tuple[bool, str]:
        """(usable, reason) without contacting the server (only the key is checked)."""
        if self.key_required and self.api_key() is None:
            return False, f'environment variable {self.api_key_env} is not set'
        return True, ''

    def with_(self, **kw) -> 'EndpointConfig':
        return replace(self, **kw)

    def to_dict(self) -> dict:
        d = asdict(self)
        d['stop'] = list(self.stop)
        return d

    @classmethod
    def from_dict(cls, name: str, d: Mapping[str, Any],
                  defaults: Mapping[str, Any] | None = None) -> 'EndpointConfig':
        """Build from a YAML mapping; unknown keys are an error (typos must not pass)."""
        if not isinstance(d, Mapping):
            raise EndpointConfigError(f'endpoint {name!r}: expected a mapping, got '
                                      f'{type(d).__name__}')
        known = {f.name for f in fields(cls)}
        merged = {**(defaults or {}), **d}
        merged.setdefault('name', name)
        unknown = sorted(set(merged) - known)
        if unknown:
            raise EndpointConfigError(f'endpoint {name!r}: unknown field(s) {unknown}; '
                                      f'known: {sorted(known)}')
        for key in ('timeout', 'connect_timeout', 'backoff_initial', 'backoff_max',
                    'temperature', 'top_p'):
            if isinstance(merged.get(key), int) and not isinstance(merged.get(key), bool):
                merged[key] = float(merged[key])
        try:
            return cls(**merged)
        except TypeError as exc:
            raise EndpointConfigError(f'endpoint {name!r}: {exc}') from exc


def default_endpoints_file() -> Path:
    """``$FMP_ENDPOINTS_FILE``, else the installed share/fm_planner_llm/config file,
    else the source tree's config/endpoints.yaml."""
    env = os.environ.get(ENV_ENDPOINTS_FILE)
    if env:
        return Path(env)
    src = Path(__file__).resolve().parent.parent / 'config' / 'endpoints.yaml'
    try:
        from ament_index_python.packages import get_package_share_directory
        share = Path(get_package_share_directory('fm_planner_llm')) / 'config' / 'endpoints.yaml'
        if share.exists():
            return share
    except Exception:  # not installed as a ROS package (plain checkout)
        pass
    return src


def load_endpoints(path: str | Path | None = None) -> dict[str, EndpointConfig]:
    """All endpoints of a YAML file, by name (insertion order kept)."""
    p = Path(path) if path else default_endpoints_file()
    try:
        data = yaml.safe_load(p.read_text())
    except OSError as exc:
        raise EndpointConfigError(f'cannot read endpoint file {p}: {exc}') from exc
    except yaml.YAMLError as exc:
        raise EndpointConfigError(f'endpoint file {p} is not valid YAML: {exc}') from exc
    if not isinstance(data, Mapping) or not isinstance(data.get('endpoints'), Mapping):
        raise EndpointConfigError(f'endpoint file {p} needs a top-level "endpoints" mapping')
    defaults = data.get('defaults') or {}
    if not isinstance(defaults, Mapping):
        raise EndpointConfigError(f'endpoint file {p}: "defaults" must be a mapping')
    return {str(name): EndpointConfig.from_dict(str(name), entry, defaults)
            for name, entry in data['endpoints'].items()}


def resolve_endpoint(spec: str | Mapping[str, Any] | EndpointConfig,
                     endpoints_file: str | Path | None = None,
                     **overrides) -> EndpointConfig:
    """An endpoint from a preset name, an inline mapping or a config, plus overrides.

    ``overrides`` with value None are ignored, so node parameters left at "unset"
    do not clobber the preset.
    """
    if isinstance(spec, EndpointConfig):
        cfg = spec
    elif isinstance(spec, Mapping):
        cfg = EndpointConfig.from_dict(str(spec.get('name', 'inline')), spec)
    elif isinstance(spec, str) and spec:
        table = load_endpoints(endpoints_file)
        if spec not in table:
            raise EndpointConfigError(f'unknown endpoint {spec!r}; known: {", ".join(table)}')
        cfg = table[spec]
    else:
        raise EndpointConfigError(f'endpoint must be a preset name, a mapping or an '
                                  f'EndpointConfig, got {spec!r}')
    kw = {k: v for k, v in overrides.items() if v is not None}
    if not kw:
        return cfg
    known = {f.name for f in fields(EndpointConfig)}
    unknown = sorted(set(kw) - known)
    if unknown:
        raise EndpointConfigError(f'endpoint {cfg.name!r}: unknown override(s) {unknown}')
    return cfg.with_(**kw)
