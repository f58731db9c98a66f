"""``llm_local``: a local transformers model (optionally + LoRA adapter) as a planner.

Default model: the shipped small planner model ``models/fmp-planner-small`` (a small
task-specific Llama-architecture model trained from scratch, *not* Llama-3.1). A
model directory with ``fmp.json`` (``{"fmp_format": "dialect"}``) speaks the token
dialect of :mod:`fm_planner_llm.prompt` and is decoded with the mask of
:mod:`fm_planner_llm.constrained` in mode ``decoding``: ``syntax`` (the grammar only:
the model alone), ``collision`` (default: only free, unvisited corners and a goal in
sight; the model chooses the route) or ``guided`` (collision + exact shortest-path
progress + reachability: the mask routes, the model breaks ties); any other causal LM
gets the paper's chat prompt and answers in JSON.

Per query, ``samples`` answers are drawn in one batch (the first greedy, or with
``beam`` > 1 by beam search over the model's own likelihood; the others at
``temperature``), parsed, checked, refined, and the shortest valid one wins
(:mod:`fm_planner_llm.sampling`). Critique and revise (:mod:`fm_planner_llm.critique`):
when no answer of a round is collision-free, the shared checker's first violation of
the first (greedy or beam) answer goes back to a model trained on revision prompts
(``"critique": true`` in its ``fmp.json``) and it answers again, at most ``critique_rounds`` times;
``info['rounds']`` keeps every round's raw validity (round 0 is the headline).
Generation stops when the deadline passes or after ``max_new_tokens``; an answer past :data:`fm_planner_llm.parser.MAX_ANSWER_BYTES` is
rejected by the parser (``TOO_LONG``), as for every backend.
torch and transformers are imported here only, when the backend is created.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

from fm_planner_core.params import ParamSpec
from fm_planner_core.planning import (Deadline, ErrorCode, Planner, PlanningError,
                                      PlanningProblem, PlanResult)

from ..critique import critique, dialect_critique, revision_prompt
from ..constrained import (DECODING_CHOICES, DEFAULT_DECODING, MAX_CORNERS, DecodeState,
                           DialectConstraint, resolve_decoding)
from ..parser import parse_dialect, parse_response
from ..prompt import build_messages, dialect_frame, dialect_prompt
from ..sampling import dialect_result, evaluate_sample, select
from ..tokenizer import MAX_OBSTACLES, MAX_VERTICES

#: The shipped model, inside the package.
DEFAULT_MODEL_DIR = Path(__file__).resolve().parent.parent / 'models' / 'fmp-planner-small'
MAX_DIALECT_WAYPOINTS = MAX_CORNERS
#: ``engine`` choices: 'auto' = the lean decoder of :mod:`fm_planner_llm.kv_decoder` for a
#: plain Llama dialect model, else transformers; 'transformers' = always transformers.
ENGINES = ('auto', 'transformers')


def weights_sha256(model_dir: Path, adapter_path: str = '') -> str:
    """sha256 over the weight files of a model directory (and its adapter), in name order."""
    import hashlib
    h = hashlib.sha256()
    dirs = [Path(model_dir)] + ([Path(adapter_path).expanduser()] if adapter_path else [])
    for d in dirs:
        for f in sorted(d.glob('*.safetensors')) + sorted(d.glob('*.bin')):
            with open(f, 'rb') as fh:
                for chunk in iter(lambda: fh.read(1 << 20), b''):
                    h.update(chunk)
    return h.hexdigest()


class LocalLLMPlanner(Planner):
    """Planner backed by a local Hugging Face causal LM.

    Parameters (keyword arguments):
        model_path (str): model directory; '' = the shipped small model.
        adapter_path (str): PEFT LoRA adapter directory ('' = none).
        samples (int, default 4): answers per query (self-consistency).
        temperature (float, default 0.7): sampling temperature of samples 2..n.
        max_new_tokens (int, default 0 = 40 for the dialect, 512 for chat models).
        device (str): 'cpu', 'cuda' or 'auto'.
        seed (int): torch RNG seed, re-applied per query (reproducible plans).
        threads (int): torch CPU threads (0 = leave torch's default).
        decoding (str, default 'collision'): dialect models only, the mask's mode
            (:mod:`fm_planner_llm.constrained`): 'syntax', 'collision' or 'guided'
            ('visible' and 'grammar': deprecated names of 'guided' and 'syntax').
        critique_rounds (int, default 2): dialect models trained on revision prompts,
            at most this many critique-and-revise rounds when no answer is
            collision-free (0 = off).
        beam (int, default 1): dialect models, the first answer by beam search over
            this many hypotheses under the mask (1 = greedy), ranked by mean
            log-probability per word: the model's own likelihood, nothing geometric.
        engine (str, default 'auto'): dialect models' decoding engine, 'auto' (the lean
            decoder of :mod:`fm_planner_llm.kv_decoder` for a plain Llama, else
            transformers) or 'transformers'; ``engine_used`` says which runs.
    """

    id = 'llm_local'
    param_schema = (
        ParamSpec('model_path', '', "local transformers model directory; '' = the shipped "
                  'small planner model (fm_planner_llm/models/fmp-planner-small)'),
        ParamSpec('adapter_path', '', "PEFT LoRA adapter directory ('' = none)"),
        ParamSpec('samples', 4, 'answers drawn per query in one batch (self-consistency: the '
                  'shortest valid one wins; the first is greedy)', 1, 64),
        ParamSpec('temperature', 0.7, 'sampling temperature of answers 2..samples', 0.0, 5.0),
        ParamSpec('max_new_tokens', 0, 'generation limit; 0 = 36 (small-model dialect) / 512 '
                  '(chat models)', 0, 8192),
        ParamSpec('device', 'cpu', "'cpu', 'cuda' or 'auto'", choices=('cpu', 'cuda', 'auto')),
        ParamSpec('seed', 0, 'torch seed, re-applied per query (reproducible plans)', 0,
                  2 ** 31 - 1),
        # One thread by default: a planner shares its cores with the flight's nodes. With
        # torch's default (one per core) a 0.2 s query took 3-12 s on a loaded 2-core
        # machine (its worker threads wait for each other's descheduled peers), and the
        # benchmark's LM missions timed out where the same query took 0.2 s alone.
        ParamSpec('threads', 1, 'torch CPU threads (0 = torch default: one per core)', 0,
                  256),
        ParamSpec('decoding', DEFAULT_DECODING, "dialect models, the mask "
                  "(fm_planner_llm.constrained): 'syntax' = grammar only (the model alone), "
                  "'collision' = only free, unvisited corners, goal when in sight (the "
                  "model chooses the route), 'guided' = collision + shortest-path progress "
                  "+ reachability (the mask routes); 'visible'/'grammar' = deprecated "
                  "aliases of guided/syntax", choices=DECODING_CHOICES),
        ParamSpec('critique_rounds', 2, 'critique and revise: when no answer is '
                  "collision-free, the checker's first violation of the first answer goes "
                  'back to the model (dialect models trained on it: "critique" in '
                  'fmp.json), at most this many rounds (0 = off)', 0, 8),
        ParamSpec('beam', 1, 'dialect models: the first answer by beam search over this '
                  'many hypotheses under the mask, ranked by mean log-probability per word '
                  '(the model\'s own likelihood); 1 = greedy', 1, 16),
        ParamSpec('engine', 'auto', "dialect models' decoding engine: 'auto' = the lean "
                  'KV-cache decoder (fm_planner_llm.kv_decoder) when the model is a plain '
                  "Llama without adapter, else transformers; 'transformers' = always "
                  'transformers (same logits, slower per step)', choices=ENGINES),
    )

    def __init__(self, model_path: str = '', adapter_path: str = '', samples: int = 4,
                 temperature: float = 0.7, max_new_tokens: int = 0, device: str = 'cpu',
                 seed: int = 0, threads: int = 1, decoding: str = DEFAULT_DECODING,
                 critique_rounds: int = 2, engine: str = 'auto', beam: int = 1, **params):
        super().__init__(model_path=model_path, adapter_path=adapter_path, samples=samples,
                         temperature=temperature, max_new_tokens=max_new_tokens,
                         device=device, seed=seed, threads=threads, decoding=decoding,
                         critique_rounds=critique_rounds, engine=engine, beam=beam,
                         **params)
        if int(critique_rounds) < 0:
            raise ValueError(f'critique_rounds must be >= 0, got {critique_rounds}')
        self.critique_rounds = int(critique_rounds)
        self.decoding = resolve_decoding(decoding)
        if int(samples) < 1:
            raise ValueError(f'samples must be >= 1, got {samples}')
        if not (math.isfinite(float(temperature)) and float(temperature) >= 0.0):
            raise ValueError(f'temperature must be >= 0, got {temperature}')
        if int(max_new_tokens) < 0:
            raise ValueError(f'max_new_tokens must be >= 0, got {max_new_tokens}')
        self.samples = int(samples)
        if not 1 <= int(beam) <= 16:
            raise ValueError(f'beam must be in 1..16, got {beam}')
        self.beam = int(beam)
        self.engine = str(engine)
        if self.engine not in ENGINES:
            raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
        self.temperature = float(temperature)
        self.seed = int(seed)
        path = Path(model_path or DEFAULT_MODEL_DIR).expanduser()
        if not (path / 'config.json').is_file():
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'no model at {path} (config.json missing)')
        self.model_path = path
        fmp = path / 'fmp.json'
        meta = json.loads(fmp.read_text()) if fmp.is_file() else {}
        self.format = meta.get('fmp_format', 'chat')
        # Dialect version 2: sizes of boxes that are not 1 m cubes are in the prompt.
        self.extents = bool(meta.get('extents', False))
        # Critique words mean something only to a model trained on revision prompts.
        self.revises = bool(meta.get('critique', False))
        self.max_new_tokens = int(max_new_tokens) or (4 + 2 * MAX_DIALECT_WAYPOINTS
                                                      if self.format == 'dialect' else 512)
        try:
            import torch
            from transformers import AutoModelForCausalLM, AutoTokenizer
        except ImportError as exc:
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE,
                                f'llm_local needs torch and transformers: {exc}') from exc
        self._torch = torch
        if threads:
            torch.set_num_threads(int(threads))
        if device == 'auto':
            device = 'cuda' if torch.cuda.is_available() else 'cpu'
        if device.startswith('cuda') and not torch.cuda.is_available():
            raise PlanningError(ErrorCode.BACKEND_UNAVAILABLE, 'device cuda: CUDA unavailable')
        self.device = device
        self.tok = AutoTokenizer.from_pretrained(str(path), local_files_only=True)
        dtype = torch.float32 if device == 'cpu' else torch.bfloat16
        model = AutoModelForCausalLM.from_pretrained(str(path), local_files_only=True,
                                                     dtype=dtype)
        if adapter_path:
            from peft import PeftModel
            model = PeftModel.from_pretrained(model, str(Path(adapter_path).expanduser()))
        self.model = model.to(device).eval()
        # The KV-cache keyword of forward(): 'cache' in transformers 5.x, formerly
        # 'past_key_values'.
        import inspect
        base = getattr(model, 'get_base_model', lambda: model)()
        self._cache_kw = ('cache' if 'cache' in inspect.signature(type(base).forward).parameters
                          else 'past_key_values')
        # The dialect's step-by-step masked decoding on the lean decoder when the model
        # is a plain Llama (same logits; transformers' per-step overhead was most of a
        # plan's latency), else on transformers (fm_planner_llm.kv_decoder).
        self._kv = None
        self.engine_used = 'transformers'
        if self.format == 'dialect' and self.engine == 'auto':
            from ..kv_decoder import KVDecoder
            try:
                self._kv = KVDecoder(self.model)
                self.engine_used = 'kv_decoder'
            except ValueError:  # not a plain Llama (kv_decoder.unsupported_reason)
                pass
        self.model_id = path.name + (f'+{Path(adapter_path).name}' if adapter_path else '')
        self.model_sha256 = weights_sha256(path, adapter_path)
        if self.format == 'dialect':
            vocab = self.tok.get_vocab()
            self._word = {p[1:]: i for p, i in vocab.items() if p.startswith('▁')}
            self._o = [self._word[f'o{i}'] for i in range(MAX_OBSTACLES)]
            self._v = [self._word[f'v{j}'] for j in range(MAX_VERTICES)]
            self._id_word = {i: w for w, i in self._word.items()}

    # -- planning -----------------------------------------------------------------------
    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        t0 = time.monotonic()
        self._torch.manual_seed(self.seed)
        if self.format != 'dialect':
            texts = self._generate_chat(problem, deadline)
            parse = lambda t: parse_response(t, problem)  # noqa: E731
            return dialect_result(self.id, problem, texts,
                                  select(problem, texts, parse=parse), 'free', t0,
                                  format=self.format)
        parse = lambda t: parse_dialect(t, problem)  # noqa: E731
        frame = dialect_frame(problem)
        prompt = self._prompt(frame)
        texts = self._generate_dialect(problem, deadline, prompt)
        rounds = self._critique_rounds(problem, frame, prompt, texts, parse, deadline, t0)
        info = {'rounds': rounds, 'critique_rounds': len(rounds) - 1,
                'first_round_s': rounds[0]['t']}
        all_texts = [t for r in rounds for t in r['texts']]
        return dialect_result(self.id, problem, all_texts,
                              select(problem, all_texts, parse=parse), self.decoding, t0,
                              format=self.format, **info)

    def _prompt(self, frame) -> str:
        n_obs = len(frame.problem.obstacles)
        if n_obs > MAX_OBSTACLES:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'the small model plans among at most {MAX_OBSTACLES} '
                                f'obstacles, got {n_obs}')
        return dialect_prompt(frame, self.extents)

    def _critique_rounds(self, problem, frame, prompt: str, texts: list[str], parse,
                         deadline: Deadline, t0: float) -> list[dict]:
        """Round 0 (``texts``) and the critique-and-revise rounds after it.

        Each round: its answers, the first one's (greedy or beam) and any answer's raw
        validity, and the time since the query began (``t0``, :func:`time.monotonic`)
        [s]. A round follows while no answer so far is raw-valid, rounds are left, the
        deadline allows, the first answer collides (the critique needs a named obstacle)
        and the revision prompt fits the model's context.
        """
        checker = problem.checker()
        rounds = []
        while True:
            samples = [evaluate_sample(problem, t, checker, parse, repair=False) for t in texts]
            rounds.append({'texts': texts, 'greedy_raw_valid': bool(samples[0].raw_valid),
                           'raw_valid': any(s.raw_valid for s in samples),
                           't': time.monotonic() - t0})
            if (rounds[-1]['raw_valid'] or len(rounds) > self.critique_rounds
                    or not self.revises or deadline.expired() or not samples[0].parsed.ok):
                return rounds
            c = critique(problem, samples[0].parsed.waypoints, checker)
            words = None if c is None else dialect_critique(frame, texts[0], c)
            if words is None:
                return rounds
            rounds[-1]['critique'] = words
            revised = revision_prompt(prompt, texts[0], words)
            limit = getattr(self.model.config, 'max_position_embeddings', 0) or 10 ** 9
            if 1 + len(revised.split()) + self.max_new_tokens > limit:
                return rounds
            try:
                texts = self._generate_dialect(problem, deadline, revised)
            except PlanningError as exc:
                if exc.code != ErrorCode.TIMEOUT:
                    raise
                return rounds  # the answers so far are still checked and refined

    def _generate_dialect(self, problem: PlanningProblem, deadline: Deadline,
                          prompt: str) -> list[str]:
        """``samples`` answers to the dialect ``prompt``: the first greedy (or by beam
        search, ``beam`` > 1), the others sampled at ``temperature``."""
        torch = self._torch
        frame = dialect_frame(problem)
        ids = [self.tok.bos_token_id] + [self._word[w] for w in prompt.split()]
        constraint = DialectConstraint.for_problem(frame.problem, self.decoding, deadline)
        if not constraint.solvable(MAX_DIALECT_WAYPOINTS):
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                'no collision-free route through the corners of the '
                                'clearance zones: the goal is walled off at this '
                                'clearance', 'W')
        first = [self._beam_search(ids, constraint, deadline)] if self.beam > 1 else []
        n = self.samples - len(first)
        if n == 0:
            return first
        vocab = self.model.config.vocab_size
        w_id, g_id, eos = self._word['W'], self._word['G'], self.tok.eos_token_id
        out = [[w_id] for _ in range(n)]
        done = [False] * n
        states = [DecodeState() for _ in range(n)]
        past = None
        # transformers runs the prompt once per answer row; the lean decoder once in all
        step_in = (None if self._kv is not None
                   else torch.tensor([ids + [w_id]] * n, device=self.device))
        temps = torch.tensor([self.temperature] * n if first else
                             [0.0] + [self.temperature] * (n - 1), device=self.device)
        with torch.no_grad():
            for t in range(self.max_new_tokens):
                if deadline.expired():
                    raise PlanningError(ErrorCode.TIMEOUT,
                                        f'generation exceeded the {deadline.seconds:.3f} s '
                                        'deadline', '\n---\n'.join(self._words(o) for o in out))
                if self._kv is not None and t == 0:
                    cache, logits = self._kv.start(ids + [w_id], n)
                elif self._kv is not None:
                    logits = self._kv.step(cache, step_in.view(-1))
                else:
                    res = self.model(input_ids=step_in, use_cache=True,
                                     **({} if past is None else {self._cache_kw: past}))
                    past = getattr(res, 'cache', None) or res.past_key_values
                    logits = res.logits[:, -1, :].float()
                nxt = []
                for r in range(n):
                    if done[r]:
                        nxt.append(eos)
                        continue
                    obstacle, slots = self._position(out[r], t)
                    mask = self._mask(constraint, states[r], obstacle, slots, vocab)
                    if mask is None:  # dead end: the answer stops without G
                        done[r] = True
                        nxt.append(eos)
                        continue
                    lg = logits[r] + mask
                    if temps[r] <= 0.0:
                        k = int(torch.argmax(lg))
                    else:
                        k = int(torch.multinomial(torch.softmax(lg / temps[r], -1), 1))
                    if obstacle is not None:
                        states[r].step_corner(obstacle, self._v.index(k))
                    out[r].append(k)
                    if k == g_id:
                        done[r] = True
                    nxt.append(k)
                if all(done):
                    break
                step_in = torch.tensor(nxt, device=self.device).view(n, 1)
        return first + [self._words(o) for o in out]

    def _position(self, answer: list[int], t: int) -> tuple[int | None, int]:
        """Where an answer (token ids from ``W``) stands at generation step ``t``: the
        obstacle index i when its last word is ``o<i>`` (a corner must follow), else
        None; and the corners that still fit before ``G`` in the token budget (a pair
        begun included)."""
        last = answer[-1]
        obstacle = self._o.index(last) if last in self._o else None
        tokens_left = self.max_new_tokens - t - (obstacle is None)
        slots = min(MAX_DIALECT_WAYPOINTS - (len(answer) - 1) // 2, tokens_left // 2)
        return obstacle, slots

    def _beam_search(self, ids: list[int], constraint: DialectConstraint,
                     deadline: Deadline) -> str:
        """One answer by beam search under ``constraint``.

        ``beam`` hypotheses are kept by summed log-probability (each word's
        renormalised over the allowed words); every ending (``G``) among a hypothesis's
        best continuations is an answer, and the answer of highest mean log-probability
        per word wins. The mean, not the sum, and the whole token budget, not a stop at
        ``beam`` endings: both favoured short answers (measured), and an answer that
        skips a detour is the model's most common error (the model card's anatomy). A
        hypothesis at a dead end is dropped; when none reaches ``G`` the best
        unfinished one is returned (the parser rejects it)."""
        torch = self._torch
        width, vocab = self.beam, self.model.config.vocab_size
        w_id, g_id = self._word['W'], self._word['G']
        live = [([w_id], DecodeState(), 0.0)]          # token ids, mask state, sum log p
        finished: list[tuple[float, list[int]]] = []   # (mean log p per word, token ids)
        cache = None
        with torch.no_grad():
            for t in range(self.max_new_tokens):
                if deadline.expired():
                    raise PlanningError(ErrorCode.TIMEOUT,
                                        f'beam search exceeded the {deadline.seconds:.3f} s '
                                        'deadline', self._words(live[0][0]))
                if self._kv is None:   # transformers: the whole sequence per step
                    x = torch.tensor([ids + a for a, _, _ in live], device=self.device)
                    logits = self.model(input_ids=x).logits[:, -1, :].float()
                elif cache is None:
                    cache, logits = self._kv.start(ids + [w_id], 1)
                else:
                    logits = self._kv.step(cache, [a[-1] for a, _, _ in live])
                cands = []
                for r, (answer, state, score) in enumerate(live):
                    obstacle, slots = self._position(answer, t)
                    mask = self._mask(constraint, state, obstacle, slots, vocab)
                    if mask is None:
                        continue
                    lp = torch.log_softmax(logits[r] + mask, -1)
                    top = torch.topk(lp, min(2 * width, int(torch.isfinite(lp).sum())))
                    cands += [(score + v, r, k, obstacle)
                              for v, k in zip(top.values.tolist(), top.indices.tolist())]
                nxt, parents = [], []
                for score, r, k, obstacle in sorted(cands, key=lambda c: -c[0]):
                    answer, state, _ = live[r]
                    if k == g_id:
                        finished.append((score / len(answer), answer + [k]))
                    elif len(nxt) < width:
                        st = DecodeState(state.at, set(state.visited))
                        if obstacle is not None:
                            st.step_corner(obstacle, self._v.index(k))
                        nxt.append((answer + [k], st, score))
                        parents.append(r)
                if not nxt:
                    break
                live = nxt
                if cache is not None:
                    cache.select(parents)
        if not finished:
            return self._words(live[0][0])
        return self._words(max(finished, key=lambda f: f[0])[1])

    def _mask(self, constraint: DialectConstraint, state: DecodeState,
              obstacle: int | None, slots: int, vocab: int):
        """Additive logit mask of :meth:`DialectConstraint.allowed_words`, or None at a
        dead end.

        ``obstacle``: the index i when the answer's last word is ``o<i>`` (a corner
        ``v<j>`` must follow), else None; ``slots``: corners the answer may still name.
        """
        allowed = [self._word[w] for w in constraint.allowed_words(state, obstacle, slots)]
        if not allowed:
            return None
        mask = self._torch.full((vocab,), -math.inf, device=self.device)
        mask[allowed] = 0.0
        return mask

    def _words(self, ids: list[int]) -> str:
        return ' '.join(self._id_word.get(i, '?') for i in ids)

    def _generate_chat(self, problem: PlanningProblem, deadline: Deadline) -> list[str]:
        torch = self._torch
        from transformers import StoppingCriteria, StoppingCriteriaList

        class _Deadline(StoppingCriteria):
            def __call__(self, input_ids, scores, **kw):
                return torch.full((input_ids.shape[0],), deadline.expired(),
                                  dtype=torch.bool, device=input_ids.device)

        msgs = build_messages(problem)
        if getattr(self.tok, 'chat_template', None):
            enc = self.tok.apply_chat_template(msgs, add_generation_prompt=True,
                                               return_tensors='pt', return_dict=True)
            ids = enc['input_ids']
        else:
            text = '\n\n'.join(m['content'] for m in msgs) + '\n\n'
            ids = self.tok(text, return_tensors='pt')['input_ids']
        ids = ids.to(self.device)
        pad = self.tok.pad_token_id if self.tok.pad_token_id is not None \
            else self.tok.eos_token_id
        texts = []
        kw = dict(max_new_tokens=self.max_new_tokens, pad_token_id=pad,
                  stopping_criteria=StoppingCriteriaList([_Deadline()]))
        with torch.no_grad():
            greedy = self.model.generate(ids, attention_mask=torch.ones_like(ids),
                                         do_sample=False, **kw)
            texts.append(self.tok.decode(greedy[0, ids.shape[1]:], skip_special_tokens=True))
            if self.samples > 1 and not deadline.expired():
                more = self.model.generate(ids, attention_mask=torch.ones_like(ids),
                                           do_sample=True,
                                           temperature=max(self.temperature, 1e-3),
                                           num_return_sequences=self.samples - 1, **kw)
                texts += [self.tok.decode(s[ids.shape[1]:], skip_special_tokens=True)
                          for s in more]
        if deadline.expired():
            raise PlanningError(ErrorCode.TIMEOUT,
                                f'generation exceeded the {deadline.seconds:.3f} s deadline',
                                '\n---\n'.join(texts))
        return texts
