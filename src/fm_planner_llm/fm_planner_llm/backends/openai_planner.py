"""``llm_openai`` (:class:`OpenAIPlanner`): an LLM behind any OpenAI-compatible endpoint.

The paper's text prompt (or, for the shipped small model, its compact dialect with a
GBNF grammar) goes to an endpoint from ``config/endpoints.yaml`` (NVIDIA NIM, Hugging
Face, vLLM, llama.cpp, Ollama) through :class:`~.openai_transport.EndpointClient`; the
answers are parsed with :mod:`fm_planner_llm.parser` and refined with
:mod:`fm_planner_llm.refine` (:func:`fm_planner_llm.sampling.select`), like every other
LLM backend. Latency and token usage end up in ``PlanResult.info``, and
``info['decoding']`` says how the answer was constrained: the ``decoding`` mode when the
server took the grammar, ``'none'`` when it answered without one (a server that rejects
the grammar with HTTP 400/422 gets the request without it: logged once as an error, or a
failure with ``require_grammar``). The VLM planner (:mod:`.vlm_planner`) builds on this
class.

Critique and revise (:mod:`fm_planner_llm.critique`): when no answer is collision-free, the
shared checker's first violation of the first answer goes back to the model as a
follow-up user message after its own answer (for the small model's dialect: the
revision prompt it was trained on), and it answers again, at most ``critique_rounds``
times; ``info['rounds']`` keeps each round's raw validity (round 0 is the headline).
"""

from __future__ import annotations

import logging
from typing import Any, Mapping

from fm_planner_core.params import ParamSpec
from fm_planner_core.planning import (Deadline, ErrorCode, PlanResult, Planner, PlanningError,
                                      PlanningProblem)

from ..constrained import DECODING_CHOICES, DEFAULT_DECODING, resolve_decoding
from ..endpoints import EndpointConfigError, resolve_endpoint
from .openai_transport import EndpointClient, FieldRejected

log = logging.getLogger('fm_planner_llm.openai')

#: JSON schema of the answer, for servers with structured output.
WAYPOINT_SCHEMA = {
    'type': 'object',
    'properties': {'waypoints': {'type': 'array', 'minItems': 2, 'items': {
        'type': 'array', 'minItems': 3, 'maxItems': 3, 'items': {'type': 'number'}}}},
    'required': ['waypoints'],
    'additionalProperties': False,
}

_ENDPOINT_OVERRIDES = ('base_url', 'model', 'api_key_env', 'api', 'prompt_format',
                       'response_format', 'timeout', 'max_tokens', 'temperature', 'top_p',
                       'seed', 'max_retries', 'max_concurrency', 'vision')


def _clean_overrides(params: Mapping[str, Any]) -> dict:
    """Endpoint overrides from planner parameters; "unset" values are dropped.

    ROS parameters cannot be None, so the node passes '' for unset strings and 0
    (or -1 for temperature/seed/top_p) for unset numbers; those keep the preset's value.
    """
    out = {}
    for k in _ENDPOINT_OVERRIDES:
        v = params.get(k)
        if v is None or (isinstance(v, str) and v == ''):
            continue
        if k in ('timeout', 'max_tokens', 'max_concurrency') and v <= 0:
            continue
        if k in ('temperature', 'seed', 'top_p', 'max_retries') and v < 0:
            continue
        if k == 'top_p' and v == 0:
            continue
        out[k] = v
    return out


#: Parameters of ``llm_openai``; presets for NIM, Hugging Face, vLLM, llama.cpp and
#: Ollama live in ``config/endpoints.yaml`` ('' / 0 / -1 mean "keep the preset's value").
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
    ParamSpec('decoding', DEFAULT_DECODING, "small-model dialect, the mask sent as llama.cpp "
              "grammar (fm_planner_llm.constrained, as llm_local's): 'syntax' = grammar "
              "only, 'collision' = only free corners, goal when in sight (repeats not "
              "encoded), 'guided' = collision + shortest-path progress + reachability; "
              "'visible'/'grammar' = deprecated aliases of guided/syntax",
              choices=DECODING_CHOICES),
    ParamSpec('require_grammar', False, 'small-model dialect: fail (BACKEND_UNAVAILABLE) '
              'when the server rejects the grammar, instead of using its unconstrained '
              "answer (decoding 'none', logged once as an error)"),
    ParamSpec('critique_rounds', 2, "critique and revise: when no answer is collision-free, "
              "the checker's first violation of the first answer goes back as a follow-up "
              'user message and the model answers again, at most this many rounds (0 = off)',
              0, 8),
    ParamSpec('record_path', '', "JSONL record of every call ('' = off)"),
    ParamSpec('replay_path', '', "answer from a JSONL record ('' = off)"),
)


class OpenAIPlanner(Planner):
    """``llm_openai``: an LLM behind an OpenAI-compatible endpoint.

    Parameters (keyword arguments, e.g. from the planner node or YAML):
        endpoint: preset name in the endpoints file, or an inline mapping
            (default ``llamacpp-fmp-small``).
        endpoints_file: YAML file of presets (default: the package's
            config/endpoints.yaml, or ``$FMP_ENDPOINTS_FILE``).
        record_path / replay_path: JSONL record of every call / answer from one.
        samples: model calls per plan (self-consistency): the shortest valid
            refined path wins; stops early at the deadline (default 1).
        few_shot: number of solved examples in the paper prompt (default 0).
        grammar: send a GBNF grammar of the small-model dialect (llama.cpp; default
            True). A server that rejects it (HTTP 400/422) gets the request without
            it: the answers are then unconstrained (``info['decoding'] == 'none'``)
            and the first such answer is logged as an error.
        require_grammar: fail with BACKEND_UNAVAILABLE instead when the server
            rejects the grammar (default False).
        decoding: with the grammar, the mask's mode (:func:`~fm_planner_llm.constrained.
            gbnf_grammar`): 'syntax', 'collision' (default) or 'guided'.
        sample_temperature: temperature of samples 2..n (default -1: 0.7 when the
            endpoint is greedy, else the endpoint's temperature).
        plus any endpoint field as an override: base_url, model, temperature, ...
            ('' / 0 / -1 mean "keep the preset", see :func:`_clean_overrides`).
    """

    id = 'llm_openai'
    param_schema = OPENAI_SCHEMA
    default_endpoint = 'llamacpp-fmp-small'

    def __init__(self, **params):
        super().__init__(**params)
        spec = params.get('endpoint') or self.default_endpoint
        overrides = _clean_overrides(params)
        try:
            self.endpoint = resolve_endpoint(spec, params.get('endpoints_file') or None,
                                             **overrides)
        except EndpointConfigError as exc:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE, str(exc)) from exc
        self.samples = int(params.get('samples', 1))
        if not 1 <= self.samples <= 64:
            raise PlanningError(ErrorCode.INVALID_REQUEST,
                                f'samples must be in [1, 64], got {self.samples}')
        self.few_shot = int(params.get('few_shot', 0))
        self.critique_rounds = int(params.get('critique_rounds', 2))
        if not 0 <= self.critique_rounds <= 8:
            raise PlanningError(ErrorCode.INVALID_REQUEST,
                                f'critique_rounds must be in [0, 8], got {self.critique_rounds}')
        # llama.cpp's GBNF grammar restricts the small model to its dialect, as
        # llm_local's decoding mask does; servers without grammar support drop it.
        self.grammar = bool(params.get('grammar', True))
        self.require_grammar = bool(params.get('require_grammar', False))
        self._grammar_refusal_logged = False
        # The grammar is llm_local's decoding mask (fm_planner_llm.constrained).
        try:
            self.decoding = resolve_decoding(params.get('decoding', DEFAULT_DECODING))
        except ValueError as exc:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE, str(exc)) from exc
        st = params.get('sample_temperature', -1.0)
        st = float(-1.0 if st is None else st)
        if st < 0:
            st = 0.7 if self.endpoint.temperature == 0.0 else None
        self.sample_temperature = st
        self.client = EndpointClient(self.endpoint, params.get('record_path') or None,
                                     params.get('replay_path') or None,
                                     float(params.get('deadline_reserve', 0.05)))
        self._examples_cache: dict = {}

    # -- request -----------------------------------------------------------------------
    def sampling_fields(self, sample_index: int) -> dict:
        cfg = self.endpoint
        body: dict = {'model': cfg.model, 'max_tokens': cfg.max_tokens,
                      'temperature': cfg.temperature}
        if cfg.top_p is not None:
            body['top_p'] = cfg.top_p
        if sample_index > 0 and self.sample_temperature is not None:
            # As llm_local: the first answer is the endpoint's (greedy for the small
            # model), the others are sampled.
            body['temperature'] = self.sample_temperature
        if cfg.seed is not None or sample_index > 0:
            # Distinct seeds per sample: identical bodies would be answered (and
            # replayed) identically.
            body['seed'] = int(cfg.seed or 0) + sample_index
        if cfg.stop:
            body['stop'] = list(cfg.stop)
        body.update(cfg.extra_body)
        return body

    def build_request(self, problem: PlanningProblem, sample_index: int = 0
                      ) -> tuple[str, dict, Any]:
        """(api, body, decode context) for one model call."""
        from .. import prompt
        cfg = self.endpoint
        body = self.sampling_fields(sample_index)
        if cfg.prompt_format in ('fmp', 'fmp2'):
            try:
                frame = prompt.dialect_frame(problem)
                text = prompt.dialect_prompt(frame, cfg.prompt_format == 'fmp2')
            except ValueError as exc:
                raise PlanningError(ErrorCode.NO_VALID_PATH, str(exc)) from exc
            if cfg.api == 'chat':
                body['messages'] = [{'role': 'user', 'content': text}]
            else:
                body['prompt'] = text
            if self.grammar:
                from ..constrained import DialectConstraint, gbnf_grammar
                constraint = DialectConstraint.for_problem(frame.problem, self.decoding)
                if not constraint.solvable():
                    raise PlanningError(ErrorCode.NO_VALID_PATH,
                                        'no collision-free route through the corners of '
                                        'the clearance zones: the goal is walled off at '
                                        'this clearance')
                body['grammar'] = gbnf_grammar(constraint)
            return cfg.api, body, frame
        messages = prompt.build_messages(problem, self._examples(problem))
        if cfg.api == 'chat':
            body['messages'] = messages
        else:
            body['prompt'] = '\n\n'.join(m['content'] for m in messages)
        self._add_response_format(body)
        return cfg.api, body, None

    def revision_request(self, problem: PlanningProblem, body: dict, ctx: Any, answer: str,
                         c) -> dict | None:
        """The follow-up request after the colliding ``answer`` to ``body`` (critique
        ``c``, :func:`fm_planner_llm.critique.critique`), or None when it cannot be said.

        Chat: the earlier messages, the model's answer, then the critique as a user
        message (:func:`~fm_planner_llm.critique.critique_message`). Completions: the
        same appended to the prompt text. Small-model dialect (``ctx`` is its frame):
        the revision prompt :func:`~fm_planner_llm.critique.revision_prompt`, with the
        grammar of the first request.
        """
        from .. import critique as cq
        from .. import prompt
        new = dict(body)
        if ctx is not None:  # the dialect
            words = cq.dialect_critique(ctx, answer, c)
            if words is None:
                return None
            extents = self.endpoint.prompt_format == 'fmp2'
            text = cq.revision_prompt(prompt.dialect_prompt(ctx, extents), answer, words)
            if 'messages' in body:
                new['messages'] = [{'role': 'user', 'content': text}]
            else:
                new['prompt'] = text
            return new
        msg = cq.critique_message(problem, c)
        if 'messages' in body:
            new['messages'] = list(body['messages']) + [
                {'role': 'assistant', 'content': answer}, {'role': 'user', 'content': msg}]
        else:
            new['prompt'] = f"{body['prompt']}\n\n{answer}\n\n{msg}"
        return new

    def _add_response_format(self, body: dict) -> None:
        rf = self.endpoint.response_format
        if rf == 'json_object':
            body['response_format'] = {'type': 'json_object'}
        elif rf == 'json_schema':
            body['response_format'] = {'type': 'json_schema', 'json_schema': {
                'name': 'waypoints', 'schema': WAYPOINT_SCHEMA, 'strict': True}}

    def _examples(self, problem: PlanningProblem):
        if self.few_shot <= 0:
            return []
        key = (self.few_shot, problem.clearance, problem.mode)
        if key not in self._examples_cache:
            from .. import prompt
            self._examples_cache[key] = prompt.few_shot_examples(
                self.few_shot, problem.clearance, mode=problem.mode)
        return self._examples_cache[key]

    # -- answer ------------------------------------------------------------------------
    def refine_problem(self, problem: PlanningProblem) -> PlanningProblem:
        """The problem the answers are refined against (the VLM's is finer-stepped)."""
        return problem

    # -- plan --------------------------------------------------------------------------
    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        """Draw up to ``samples`` answers within the deadline, then parse, check and
        refine them with :func:`fm_planner_llm.sampling.select` (shortest raw-valid
        answer wins, else the shortest repaired one)."""
        from .. import parser, sampling
        texts: list[str] = []
        errors: list[str] = []
        info: dict = {'endpoint': self.endpoint.name, 'model': self.endpoint.model,
                      'base_url': self.endpoint.base_url, 'latency_s': [], 'attempts': 0,
                      'usage': {'prompt_tokens': 0, 'completion_tokens': 0},
                      'samples': 0, 'raw_valid': [], 'replayed': False,
                      'finish_reason': []}
        last_exc: PlanningError | None = None
        dialect = False
        decodings: list[str] = []
        first: tuple | None = None  # (api, body, ctx) of the first request
        for i in range(self.samples):
            if i > 0 and deadline.remaining() <= self.client.deadline_reserve:
                break
            api, body, ctx = self.build_request(problem, i)
            first = first or (api, body, ctx)
            dialect = ctx is not None
            try:
                call = self.client.call(api, body, deadline, keep=(
                    ('grammar',) if self.require_grammar and 'grammar' in body else ()))
            except FieldRejected as exc:
                # Not a transient fault: every further call would be refused alike.
                raise PlanningError(exc.code, f'{self.id} ({self.endpoint.name}): the '
                                    'server rejected the grammar and require_grammar is '
                                    f'set, so no unconstrained answer is used: '
                                    f'{exc.message}', exc.raw_output) from exc
            except PlanningError as exc:
                last_exc = exc
                errors.append(exc.message)
                if texts or exc.code == ErrorCode.TIMEOUT:
                    break
                continue
            self._count(info, call, texts, decodings, body)
        if not texts:
            assert last_exc is not None
            raise PlanningError(last_exc.code, last_exc.message, last_exc.raw_output)
        parse = (lambda t: parser.parse_dialect(t, problem)) if dialect else None
        info['rounds'] = self._critique_rounds(problem, first, texts, decodings, info, parse,
                                               deadline, errors)
        info['critique_rounds'] = len(info['rounds']) - 1
        info['latency_total_s'] = round(sum(info['latency_s']), 4)
        # One mode per plan: 'none' as soon as any answer came without the grammar.
        info['decoding'] = 'none' if 'none' in decodings else decodings[0]
        sel = sampling.select(self.refine_problem(problem), texts, parse=parse)
        info['raw_valid'] = [s.raw_valid for s in sel.samples]
        info['parse_format'] = [s.parsed.format for s in sel.samples]
        if errors:
            info['call_errors'] = errors
        if sel.best is None:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'{self.id} ({self.endpoint.name}): no valid path in '
                                f'{len(texts)} answer(s): {sel.failure()}', sel.raw_output())
        best = sel.best
        info['repaired'] = best.refined.repaired
        info['refine_actions'] = list(best.refined.actions)
        return PlanResult(path=list(best.refined.path),
                          waypoints=[tuple(map(float, p)) for p in best.parsed.waypoints],
                          planner_id=self.id, raw_output=best.text, info=info)

    def _count(self, info: dict, call, texts: list, decodings: list, body: dict) -> None:
        """Book one answered call into ``texts``, ``decodings`` and ``info``."""
        texts.append(call.text)
        decodings.append(self._decoding_of(body, call))
        info['samples'] += 1
        info['latency_s'].append(call.latency_s)
        info['attempts'] += len(call.attempts)
        info['replayed'] = info['replayed'] or call.replayed
        info['finish_reason'].append(call.finish_reason)
        for k in ('prompt_tokens', 'completion_tokens'):
            info['usage'][k] += int(call.usage.get(k) or 0)

    def _critique_rounds(self, problem: PlanningProblem, first: tuple, texts: list,
                         decodings: list, info: dict, parse, deadline: Deadline,
                         errors: list) -> list[dict]:
        """Round 0 (the answers in ``texts``) and the critique-and-revise rounds after it
        (their answers are appended to ``texts``); per round the first answer's and any
        answer's raw validity. A round follows while no answer is raw-valid, rounds are
        left, the deadline allows and the round's first answer parses."""
        from .. import sampling
        from ..critique import critique
        checker = problem.checker()
        api, body, ctx = first
        answer = texts[0]
        samples = [sampling.evaluate_sample(problem, t, checker, parse, repair=False)
                   for t in texts]
        rounds = [{'greedy_raw_valid': samples[0].raw_valid,
                   'raw_valid': any(s.raw_valid for s in samples)}]
        while (not any(r['raw_valid'] for r in rounds) and len(rounds) <= self.critique_rounds
               and deadline.remaining() > self.client.deadline_reserve):
            s0 = sampling.evaluate_sample(problem, answer, checker, parse, repair=False)
            c = critique(problem, s0.parsed.waypoints, checker) if s0.parsed.ok else None
            body = None if c is None else self.revision_request(problem, body, ctx, answer, c)
            if body is None:
                break
            rounds[-1]['critique'] = body.get('messages', [{}])[-1].get('content') \
                if 'messages' in body else body.get('prompt', '')
            try:
                call = self.client.call(api, body, deadline)
            except PlanningError as exc:
                errors.append(exc.message)
                break
            self._count(info, call, texts, decodings, body)
            answer = call.text
            s = sampling.evaluate_sample(problem, answer, checker, parse, repair=False)
            rounds.append({'greedy_raw_valid': s.raw_valid, 'raw_valid': s.raw_valid})
        return rounds

    def _decoding_of(self, body: dict, call) -> str:
        """How the answer to ``body`` was constrained: the decoding mode, or 'none'."""
        if 'grammar' not in body:
            return 'none'
        if 'grammar' not in call.dropped:
            return self.decoding
        if not self._grammar_refusal_logged:
            # Once per backend: the client remembers the refusal and sends no grammar
            # from now on, so every later answer is unconstrained too.
            self._grammar_refusal_logged = True
            log.error('%s (%s): the server rejected the grammar; its answers are '
                      "unconstrained from now on (decoding 'none' instead of %r). Set "
                      '%s.require_grammar to fail instead.', self.id, self.endpoint.name,
                      self.decoding, self.id)
        return 'none'

    def close(self) -> None:
        self.client.close()

