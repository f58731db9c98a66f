"""The lean KV-cache decoder computes what transformers computes, and llm_local's answers
do not depend on which engine ran them."""

import pytest

torch = pytest.importorskip('torch')
pytest.importorskip('transformers')

from fm_planner_core.planning import Deadline  # noqa: E402
from fm_planner_llm.backends.local import DEFAULT_MODEL_DIR, LocalLLMPlanner  # noqa: E402
from fm_planner_llm.evaluate import heldout_problems  # noqa: E402
from fm_planner_llm.kv_decoder import KVDecoder, unsupported_reason  # noqa: E402


def _shipped():
    from transformers import AutoModelForCausalLM
    return AutoModelForCausalLM.from_pretrained(str(DEFAULT_MODEL_DIR), dtype=torch.float32,
                                                local_files_only=True).eval()


def _random_llama(**over):
    from transformers import LlamaConfig, LlamaForCausalLM
    cfg = dict(vocab_size=97, hidden_size=48, intermediate_size=80, num_hidden_layers=2,
               num_attention_heads=4, num_key_value_heads=4, max_position_embeddings=64,
               tie_word_embeddings=False)
    cfg.update(over)
    torch.manual_seed(0)
    return LlamaForCausalLM(LlamaConfig(**cfg)).eval()


@pytest.mark.parametrize('which', ['shipped', 'random untied'])
def test_logits_match_transformers_step_by_step(which):
    """Prompt once + 20 steps for 3 rows that diverge: every step's logits as
    transformers' full forward over the same tokens (RoPE, cache, norms, head)."""
    model = _shipped() if which == 'shipped' else _random_llama()
    vocab = model.config.vocab_size
    g = torch.Generator().manual_seed(1)
    prompt = torch.randint(4, vocab, (37,), generator=g).tolist()
    gen = torch.randint(4, vocab, (3, 20), generator=g)
    with torch.no_grad():
        ref = model(input_ids=torch.cat([torch.tensor([prompt] * 3), gen], 1)).logits
    dec = KVDecoder(model)
    cache, first = dec.start(prompt, 3)
    other, _ = dec.start(prompt[::-1], 2)     # a second query, interleaved: no effect
    got = [first]
    for t in range(20):
        got.append(dec.step(cache, gen[:, t]))
        dec.step(other, gen[:2, t])
    for t, lg in enumerate(got):
        assert lg.shape == (3, vocab)
        assert torch.allclose(lg, ref[:, len(prompt) - 1 + t], atol=1e-4, rtol=1e-4), t
    with pytest.raises(ValueError, match='context'):
        dec.start([5] * (model.config.max_position_embeddings + 1), 1)


def test_models_it_cannot_run_are_named():
    assert unsupported_reason(_random_llama()) is None
    assert 'grouped-query' in unsupported_reason(_random_llama(num_key_value_heads=2))
    assert 'hidden_act' in unsupported_reason(_random_llama(hidden_act='gelu'))
    assert 'bias' in unsupported_reason(_random_llama(attention_bias=True))
    with pytest.raises(ValueError, match='grouped-query'):
        KVDecoder(_random_llama(num_key_value_heads=2))


def test_llm_local_answers_the_same_on_either_engine():
    """Greedy and sampled answers (seeded) of 12 held-out scenarios, syntax decoding."""
    fast = LocalLLMPlanner(decoding='syntax', critique_rounds=0)
    slow = LocalLLMPlanner(decoding='syntax', critique_rounds=0, engine='transformers')
    assert (fast.engine_used, slow.engine_used) == ('kv_decoder', 'transformers')
    for _, problem, _ in heldout_problems(12, 0.7):
        a, b = (p.plan(problem, Deadline(10.0)).info['texts'] for p in (fast, slow))
        assert a == b
    with pytest.raises(ValueError, match='engine'):
        LocalLLMPlanner(engine='onnx')


def test_beam_search_answers_the_same_on_either_engine():
    """Beam search reorders the lean decoder's cache rows (KVCache.select) every step;
    transformers runs each hypothesis whole: the same answers, or a row went astray."""
    fast = LocalLLMPlanner(decoding='syntax', critique_rounds=0, samples=1, beam=4)
    slow = LocalLLMPlanner(decoding='syntax', critique_rounds=0, samples=1, beam=4,
                           engine='transformers')
    greedy = LocalLLMPlanner(decoding='syntax', critique_rounds=0, samples=1)
    differ = 0
    for _, problem, _ in heldout_problems(24, 0.7):
        a, b, g = (p.plan(problem, Deadline(10.0)).info['texts'] for p in (fast, slow, greedy))
        assert a == b and len(a) == 1 and a[0].startswith('W ') and a[0].endswith(' G')
        differ += a != g
    assert differ  # beam search is not greedy decoding under another name
