"""Fine-tuning end to end on tiny configs: LoRA on a random Llama, and from scratch."""

import json
import re

import pytest

torch = pytest.importorskip('torch')
pytest.importorskip('peft')

from fm_planner_core.planning import ErrorCode, create_planner, run_planner  # noqa: E402
from fm_planner_core.scenarios import load_scenario  # noqa: E402
from fm_planner_llm import dataset, train  # noqa: E402
from fm_planner_llm.tokenizer import build_tokenizer, load_tokenizer  # noqa: E402


@pytest.fixture(scope='module')
def tiny_base(tmp_path_factory):
    """A random 2-layer Llama with the task tokenizer, saved like any HF model."""
    from transformers import LlamaConfig, LlamaForCausalLM
    d = tmp_path_factory.mktemp('base')
    build_tokenizer(d)
    tok = load_tokenizer(d)
    cfg = LlamaConfig(vocab_size=len(tok), hidden_size=32, intermediate_size=64,
                      num_hidden_layers=2, num_attention_heads=2, num_key_value_heads=2,
                      max_position_embeddings=4096, bos_token_id=tok.bos_token_id,
                      eos_token_id=tok.eos_token_id, pad_token_id=tok.pad_token_id)
    torch.manual_seed(0)
    LlamaForCausalLM(cfg).save_pretrained(d)
    return d


def test_lora_end_to_end(tiny_base, tmp_path):
    data = tmp_path / 'data'
    assert dataset.main(['--out', str(data), '--n', '6', '--heldout', '2',
                         '--min-obstacles', '2', '--max-obstacles', '3']) == 0
    out = tmp_path / 'adapter'
    assert train.main(['--model', str(tiny_base), '--data', str(data / 'train.jsonl'),
                       '--val-data', str(data / 'heldout.jsonl'), '--out', str(out),
                       '--max-steps', '3', '--batch-size', '2', '--device', 'cpu',
                       '--lora-r', '4', '--eval-every', '2']) == 0
    # standard PEFT format + loss curve + log
    assert (out / 'adapter_config.json').is_file()
    assert (out / 'adapter_model.safetensors').is_file()
    assert (out / 'loss.png').stat().st_size > 1000
    log = json.loads((out / 'train_log.json').read_text())
    assert log['mode'] == 'lora' and log['steps'] == 3 and log['optimizer'] == 'AdamW'
    assert log['trained_parameters'] < log['parameters']
    assert all(v == v for v in log['loss_every_10'])  # finite (not NaN)

    # the adapter loads onto the base and generates
    from peft import PeftModel
    from transformers import AutoModelForCausalLM
    base = AutoModelForCausalLM.from_pretrained(str(tiny_base))
    model = PeftModel.from_pretrained(base, str(out)).eval()
    tok = load_tokenizer(tiny_base)
    ids = tok('S 0.0 6.0', return_tensors='pt')['input_ids']
    gen = model.generate(ids, max_new_tokens=5, do_sample=False, pad_token_id=tok.pad_token_id)
    assert gen.shape[1] > ids.shape[1]

    # ... and plans through llm_local (a random model: a typed failure with its raw text)
    planner = create_planner('llm_local', model_path=str(tiny_base), adapter_path=str(out),
                             samples=2, max_new_tokens=16)
    assert planner.format == 'chat'
    res = run_planner(planner, load_scenario('s1').problem(), timeout=60.0)
    assert res.ok or res.error == ErrorCode.NO_VALID_PATH
    assert isinstance(res.raw_output, str) and res.raw_output


def test_loss_is_on_the_answer_only(tiny_base):
    tok = load_tokenizer(tiny_base)
    problem = load_scenario('s1').problem()
    from fm_planner_llm.prompt import chat_example
    rec = chat_example(problem, [problem.start, problem.goal])
    ids, labels = train.ChatEncoder(tok).example(rec)
    answer = [t for t, lab in zip(ids, labels) if lab != train.IGNORE]
    text = tok.decode(answer, skip_special_tokens=True)
    assert text.strip().startswith('{"waypoints"') and 'Plan a path' not in text
    d_ids, d_labels = train.DialectEncoder(tok).example(
        {'prompt': 'S 0.0 6.0 G 0.0 -7.0 C 0.7 o0 0.0 -1.5 0.0 >', 'completion': 'W o0 v1 G'})
    kept = [t for t, lab in zip(d_ids, d_labels) if lab != train.IGNORE]
    assert tok.decode(kept, skip_special_tokens=True) == 'W o0 v1 G'
    assert len(d_ids) == 1 + 14 + 4  # bos, one token per prompt word, answer words + eos


def test_from_scratch_end_to_end(tmp_path):
    data = tmp_path / 'data'
    assert dataset.main(['--out', str(data), '--n', '64', '--heldout', '8', '--format',
                         'dialect', '--clearance', '0.7']) == 0
    out = tmp_path / 'small'
    assert train.main(['--from-scratch', '--data', str(data / 'train.jsonl'), '--out', str(out),
                       '--max-steps', '4', '--batch-size', '16', '--lr', '1e-3',
                       '--hidden', '32', '--layers', '1', '--heads', '2',
                       '--intermediate', '64', '--device', 'cpu']) == 0
    for f in ('config.json', 'model.safetensors', 'tokenizer.model', 'tokenizer_config.json',
              'generation_config.json', 'fmp.json', 'loss.png', 'train_log.json'):
        assert (out / f).is_file(), f
    assert json.loads((out / 'fmp.json').read_text())['fmp_format'] == 'dialect'
    planner = create_planner('llm_local', model_path=str(out), samples=3)
    assert planner.format == 'dialect'
    res = run_planner(planner, load_scenario('s1').problem(), timeout=30.0)
    # 4 steps teach nothing, but every answer is well-formed dialect (the mask allows
    # only grammatical words: W, corner pairs, G), and the result is either a checked
    # path or a typed failure. Under the default 'collision' mask an answer may stop at a
    # dead end (no free corner left and the goal out of sight) before its G.
    assert res.ok or res.error == ErrorCode.NO_VALID_PATH
    for text in (res.info.get('texts') or res.raw_output.split('\n---\n')):
        assert re.fullmatch(r'W( o\d+ v\d+)*( G)?', text), text


def test_bad_arguments_are_refused(tmp_path):
    with pytest.raises(SystemExit):
        train.main(['--data', str(tmp_path / 'x.jsonl'), '--out', str(tmp_path), '--lr', '-1'])
    (tmp_path / 'bad.jsonl').write_text('{"messages": [\n')
    with pytest.raises(ValueError, match='not JSON'):
        train.main(['--model', str(tmp_path), '--data', str(tmp_path / 'bad.jsonl'),
                    '--out', str(tmp_path / 'o')])


def test_warm_start_carries_weights_over_to_a_new_tokenizer(tmp_path):
    """A model trained with one tokenizer continues with another, unchanged on shared pieces."""
    from transformers import AutoModelForCausalLM
    old_dir = tmp_path / 'old'
    build_tokenizer(old_dir, byte_fallback=False)
    old_tok = load_tokenizer(old_dir)
    from transformers import LlamaConfig, LlamaForCausalLM
    cfg = LlamaConfig(vocab_size=len(old_tok), hidden_size=32, intermediate_size=64,
                      num_hidden_layers=1, num_attention_heads=2, num_key_value_heads=2,
                      max_position_embeddings=128, bos_token_id=old_tok.bos_token_id,
                      eos_token_id=old_tok.eos_token_id, pad_token_id=old_tok.pad_token_id,
                      tie_word_embeddings=True)
    torch.manual_seed(0)
    LlamaForCausalLM(cfg).save_pretrained(old_dir)
    new_dir = tmp_path / 'new'
    build_tokenizer(new_dir, byte_fallback=True)
    new_tok = load_tokenizer(new_dir)
    assert len(new_tok) > len(old_tok)  # the 256 byte pieces
    model = train.warm_start(old_dir, new_tok).eval()
    old = AutoModelForCausalLM.from_pretrained(str(old_dir)).eval()
    text = 'S 0.0 6.0 G 0.0 -7.0 C 0.7 o0 0.0 -1.5 0.0 > W'
    a = torch.tensor([[new_tok.bos_token_id] + new_tok.encode(text, add_special_tokens=False)])
    b = torch.tensor([[old_tok.bos_token_id] + old_tok.encode(text, add_special_tokens=False)])
    with torch.no_grad():
        la, lb = model(a).logits[0, -1], old(b).logits[0, -1]
    va, vb = new_tok.get_vocab(), old_tok.get_vocab()
    shared = sorted(vb)
    assert torch.allclose(la[[va[p] for p in shared]], lb[[vb[p] for p in shared]], atol=1e-5)
    assert model.config.vocab_size == len(new_tok)
    # and train.main continues from it
    data = tmp_path / 'data'
    assert dataset.main(['--out', str(data), '--n', '32', '--heldout', '0', '--format',
                         'dialect', '--clearance', '0.7']) == 0
    out = tmp_path / 'cont'
    assert train.main(['--from-scratch', '--init-model', str(old_dir), '--data',
                       str(data / 'train.jsonl'), '--out', str(out), '--max-steps', '2',
                       '--batch-size', '8', '--device', 'cpu']) == 0
    assert json.loads((out / 'config.json').read_text())['vocab_size'] == len(new_tok)


def test_grow_widens_and_deepens_without_changing_the_function(tiny_base, tmp_path):
    """--grow: more hidden channels, heads, MLP neurons and layers, the same logits; and
    train continues from the grown model."""
    from transformers import AutoModelForCausalLM
    old = AutoModelForCausalLM.from_pretrained(str(tiny_base)).eval()
    new = train.grow(old, hidden=48, layers=3, heads=3, intermediate=96).eval()
    assert (new.config.hidden_size, new.config.num_hidden_layers) == (48, 3)
    assert new.config.head_dim == old.config.hidden_size // old.config.num_attention_heads
    x = torch.randint(4, 500, (2, 20))
    with torch.no_grad():
        assert torch.allclose(new(x).logits, old(x).logits, atol=1e-4)
    with pytest.raises(SystemExit, match='smaller'):
        train.grow(old, hidden=16, layers=3, heads=3, intermediate=96)
    data = tmp_path / 'data'
    assert dataset.main(['--out', str(data), '--n', '16', '--heldout', '0', '--format',
                         'dialect', '--clearance', '0.7']) == 0
    out = tmp_path / 'grown'
    assert train.main(['--from-scratch', '--init-model', str(tiny_base), '--tokenizer',
                       str(tiny_base), '--grow', '--hidden', '48', '--layers', '3',
                       '--heads', '3', '--intermediate', '96', '--data',
                       str(data / 'train.jsonl'), '--out', str(out), '--max-steps', '2',
                       '--batch-size', '8', '--device', 'cpu']) == 0
    cfg = json.loads((out / 'config.json').read_text())
    assert (cfg['hidden_size'], cfg['num_hidden_layers'], cfg['intermediate_size']) == \
        (48, 3, 96)


def _weights(model_dir):
    from safetensors.torch import load_file
    return load_file(str(model_dir / 'model.safetensors'))


@pytest.mark.parametrize('stream', [False, True], ids=['pool', 'stream'])
def test_resume_continues_exactly(tmp_path, stream):
    """N steps in one run give the same weights as N/2, a stop, and --resume for the rest:
    optimizer state, RNG, data order / stream position and the schedule are restored."""
    data = tmp_path / 'data'
    assert dataset.main(['--out', str(data), '--n', '40', '--heldout', '0', '--format',
                         'dialect', '--clearance', '0.7']) == 0
    tok_dir = tmp_path / 'tok'
    build_tokenizer(tok_dir)
    common = ['--from-scratch', '--tokenizer', str(tok_dir), '--batch-size', '8',
              '--lr', '3e-3', '--hidden', '32', '--layers', '1', '--heads', '2',
              '--intermediate', '64', '--device', 'cpu', '--threads', '1', '--seed', '3',
              '--max-steps', '8', '--warmup', '0.2']
    common += (['--stream', '--stream-revision-fraction', '0.5', '--stream-mirror']
               if stream else ['--data', str(data / 'train.jsonl')])
    one = tmp_path / 'one'
    assert train.main(common + ['--out', str(one), '--ckpt-dir', str(tmp_path / 'c1')]) == 0
    # the same run, stopped after 4 steps (its schedule still spans 8) and resumed
    two = tmp_path / 'two'
    half = common + ['--out', str(two), '--ckpt-dir', str(tmp_path / 'c2')]
    log = train.train(train.build_argparser().parse_args(half + ['--stop-after', '4']))
    assert log['steps'] == 4 and (tmp_path / 'c2' / train.CKPT_FILE).is_file()
    assert train.main(half + ['--resume']) == 0
    a, b = _weights(one), _weights(two)
    assert a.keys() == b.keys()
    for k in a:
        assert torch.allclose(a[k], b[k], atol=1e-6), k
    la = json.loads((one / 'train_log.json').read_text())
    lb = json.loads((two / 'train_log.json').read_text())
    assert lb['steps'] == la['steps'] == 8
    assert lb['loss_every_10'] == pytest.approx(la['loss_every_10'], abs=1e-5)
    # the checkpoint exports as the same model directory
    exp = tmp_path / 'exp'
    assert train.main(['export', str(tmp_path / 'c2'), '--out', str(exp)]) == 0
    e = _weights(exp)
    assert all(torch.equal(e[k], b[k]) for k in b)
    assert (json.loads((exp / 'fmp.json').read_text()).get('critique') is True) == stream
    assert json.loads((exp / 'train_log.json').read_text())['cpu_seconds'] > 0


def test_resume_without_a_checkpoint_is_refused(tmp_path):
    with pytest.raises(SystemExit, match='no checkpoint'):
        train.main(['--from-scratch', '--stream', '--out', str(tmp_path / 'o'),
                    '--ckpt-dir', str(tmp_path / 'none'), '--resume', '--max-steps', '2'])
