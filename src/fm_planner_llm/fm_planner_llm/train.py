"""Fine-tune a causal LM with LoRA, or train the small planner model from scratch.

LoRA (the paper's setup: Llama-3.1-8B-Instruct, batch 4, lr 2e-4, weight decay 0.01,
60 epochs, 8-bit AdamW)::

    train --model /models/Llama-3.1-8B-Instruct --data data/train.jsonl --out adapter/

loads any local Hugging Face causal-LM directory, applies its chat template to the
chat-format records of :mod:`fm_planner_llm.dataset`, computes the loss on the
assistant answer only, and saves the adapter in the standard PEFT format
(``adapter_config.json`` + ``adapter_model.safetensors``). 8-bit AdamW is used when
bitsandbytes and CUDA are present, torch AdamW otherwise.

From scratch (the shipped small model)::

    train --from-scratch --data out/pool/train.jsonl --out models/fmp-planner-small \
          --batch-size 128 --lr 1.5e-3 --epochs 100 --max-minutes 30

builds the task tokenizer (:mod:`.tokenizer`) and a small ``LlamaForCausalLM``, and
trains it on dialect records (``{"prompt", "completion"}``), loss on the completion
only. ``--max-minutes`` bounds the wall time; the learning-rate schedule (linear
warm-up, cosine decay) then runs on the larger of the step and time fractions.

Both modes write ``loss.png`` (the loss curve) and ``train_log.json`` into ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import sys
import time
from pathlib import Path
from typing import Sequence

IGNORE = -100
#: Small-model format marker written to the model directory (read by the backend).
FMP_FILE = 'fmp.json'
DEFAULT_CHAT_TEMPLATE = (
    "{% for m in messages %}<|{{ m['role'] }}|>\n{{ m['content'] }}{{ eos_token }}\n"
    "{% endfor %}{% if add_generation_prompt %}<|assistant|>\n{% endif %}")


def read_jsonl(paths: Sequence[str | os.PathLike], limit: int | None = None) -> list[dict]:
    """Records of one or more JSONL files (bad lines raise ValueError with the line)."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    out = []
    for path in paths:
        with open(path, encoding='utf-8') as f:
            for ln, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    out.append(json.loads(line))
                except json.JSONDecodeError as exc:
                    raise ValueError(f'{path}:{ln}: not JSON ({exc})') from exc
                if limit and len(out) >= limit:
                    return out
    return out


# -- encoding -------------------------------------------------------------------------

class DialectEncoder:
    """Token ids of dialect records; one token per word, so a dict lookup is exact."""

    def __init__(self, tokenizer):
        self.tok = tokenizer
        vocab = tokenizer.get_vocab()
        self.word_ids = {piece[1:]: i for piece, i in vocab.items() if piece.startswith('▁')}
        self.bos = tokenizer.bos_token_id
        self.eos = tokenizer.eos_token_id

    def words(self, text: str) -> list[int]:
        try:
            return [self.word_ids[w] for w in text.split()]
        except KeyError:
            return self.tok.encode(text, add_special_tokens=False)

    def prompt(self, text: str) -> list[int]:
        return [self.bos] + self.words(text)

    def example(self, rec: dict) -> tuple[list[int], list[int]]:
        p = self.prompt(rec['prompt'])
        a = self.words(rec['completion']) + [self.eos]
        return p + a, [IGNORE] * len(p) + a


class ChatEncoder:
    """Token ids of chat records via the tokenizer's chat template; loss on the answer."""

    def __init__(self, tokenizer, max_length: int = 2048):
        self.tok = tokenizer
        self.max_length = max_length
        if not getattr(tokenizer, 'chat_template', None):
            tokenizer.chat_template = DEFAULT_CHAT_TEMPLATE

    def _ids(self, messages, add_generation_prompt: bool) -> list[int]:
        out = self.tok.apply_chat_template(messages, tokenize=True,
                                           add_generation_prompt=add_generation_prompt)
        if isinstance(out, dict) or hasattr(out, 'keys'):
            out = out['input_ids']
        return list(out)

    def example(self, rec: dict) -> tuple[list[int], list[int]]:
        msgs = rec['messages']
        if not msgs or msgs[-1]['role'] != 'assistant':
            raise ValueError('a chat record must end with the assistant answer')
        prompt = self._ids(msgs[:-1], add_generation_prompt=True)
        full = self._ids(msgs, add_generation_prompt=False)
        if full[:len(prompt)] != prompt:  # templates that re-render the prefix
            full = prompt + self.tok.encode(msgs[-1]['content'], add_special_tokens=False) \
                + [self.tok.eos_token_id]
        if full[-1] != self.tok.eos_token_id:
            full = full + [self.tok.eos_token_id]
        full = full[:self.max_length]
        labels = [IGNORE] * len(prompt) + full[len(prompt):]
        return full, labels[:len(full)]


def encoder_for(records: list[dict], tokenizer):
    if not records:
        raise ValueError('no training records')
    if 'messages' in records[0]:
        return ChatEncoder(tokenizer)
    if 'prompt' in records[0] and 'completion' in records[0]:
        return DialectEncoder(tokenizer)
    raise ValueError('records must be chat ({"messages"}) or dialect ({"prompt", "completion"})')


def collate(batch: list[tuple[list[int], list[int]]], pad_id: int):
    import torch
    n = max(len(ids) for ids, _ in batch)
    ids = torch.full((len(batch), n), pad_id, dtype=torch.long)
    labels = torch.full((len(batch), n), IGNORE, dtype=torch.long)
    mask = torch.zeros((len(batch), n), dtype=torch.long)
    for r, (i, l) in enumerate(batch):
        ids[r, :len(i)] = torch.tensor(i)
        labels[r, :len(l)] = torch.tensor(l)
        mask[r, :len(i)] = 1
    return ids, labels, mask


# -- models ---------------------------------------------------------------------------

def small_config(vocab_size: int, tok, hidden: int, layers: int, heads: int,
                 intermediate: int, max_positions: int = 128):
    from transformers import LlamaConfig
    return LlamaConfig(vocab_size=vocab_size, hidden_size=hidden,
                       intermediate_size=intermediate, num_hidden_layers=layers,
                       num_attention_heads=heads, num_key_value_heads=heads,
                       max_position_embeddings=max_positions, rms_norm_eps=1e-5,
                       tie_word_embeddings=True, bos_token_id=tok.bos_token_id,
                       eos_token_id=tok.eos_token_id, pad_token_id=tok.pad_token_id,
                       rope_theta=10000.0)


def make_optimizer(params, lr: float, weight_decay: float, device: str):
    """8-bit AdamW with bitsandbytes on CUDA, torch AdamW otherwise; returns (opt, name)."""
    import torch
    if device.startswith('cuda'):
        try:
            import bitsandbytes as bnb
            return bnb.optim.AdamW8bit(params, lr=lr, weight_decay=weight_decay), 'AdamW8bit'
        except ImportError:
            pass
    return torch.optim.AdamW(params, lr=lr, weight_decay=weight_decay), 'AdamW'


def lr_factor(progress: float, warmup: float, floor: float = 0.1) -> float:
    """Linear warm-up over ``warmup`` of the run, then cosine decay to ``floor``."""
    if progress < warmup:
        return max(progress / warmup, 1e-3)
    p = min(1.0, (progress - warmup) / max(1e-9, 1.0 - warmup))
    return floor + (1.0 - floor) * 0.5 * (1.0 + math.cos(math.pi * p))


def save_loss_curve(steps: list[int], losses: list[float], path: Path,
                    val: list[tuple[int, float]] = ()) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 3.5))
    if losses:
        k = max(1, len(losses) // 200)
        sm = [sum(losses[i:i + k]) / len(losses[i:i + k]) for i in range(0, len(losses), k)]
        ax.plot(steps[::k][:len(sm)], sm, label='train (answer tokens)')
    if val:
        ax.plot([s for s, _ in val], [v for _, v in val], 'o-', label='held-out')
    ax.set_xlabel('optimizer step')
    ax.set_ylabel('cross-entropy')
    ax.set_yscale('log')
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def resolve_device(name: str) -> str:
    import torch
    if name == 'auto':
        return 'cuda' if torch.cuda.is_available() else 'cpu'
    if name.startswith('cuda') and not torch.cuda.is_available():
        raise SystemExit('--device cuda requested but CUDA is not available')
    return name


# -- training -------------------------------------------------------------------------

def train(args) -> dict:
    import torch

    torch.manual_seed(args.seed)
    random.seed(args.seed)
    if args.threads:
        torch.set_num_threads(args.threads)
    device = resolve_device(args.device)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    records = read_jsonl(args.data, args.limit)
    val_records = read_jsonl(args.val_data, 512) if args.val_data else []

    if args.from_scratch:
        from .tokenizer import build_tokenizer, load_tokenizer
        tok_dir = Path(args.tokenizer) if args.tokenizer else build_tokenizer(out)
        tok = load_tokenizer(tok_dir)
        if tok_dir != out:
            tok.save_pretrained(out)
            (out / 'tokenizer.model').write_bytes((tok_dir / 'tokenizer.model').read_bytes())
        if args.init_model:
            model = warm_start(args.init_model, tok)
        else:
            from transformers import LlamaForCausalLM
            cfg = small_config(len(tok), tok, args.hidden, args.layers, args.heads,
                               args.intermediate, args.max_positions)
            model = LlamaForCausalLM(cfg)
        mode = 'scratch'
    else:
        if not args.model:
            raise SystemExit('give --model DIR (a local HF causal LM) or --from-scratch')
        from transformers import AutoModelForCausalLM, AutoTokenizer
        from peft import LoraConfig, get_peft_model
        tok = AutoTokenizer.from_pretrained(args.model, local_files_only=True)
        if tok.pad_token_id is None:
            tok.pad_token = tok.eos_token
        dtype = torch.bfloat16 if device.startswith('cuda') else torch.float32
        base = AutoModelForCausalLM.from_pretrained(args.model, local_files_only=True,
                                                    dtype=dtype)
        targets = args.lora_targets.split(',') if args.lora_targets else None
        lcfg = LoraConfig(r=args.lora_r, lora_alpha=args.lora_alpha,
                          lora_dropout=args.lora_dropout, task_type='CAUSAL_LM',
                          target_modules=targets)
        model = get_peft_model(base, lcfg)
        mode = 'lora'
    model.to(device)
    enc = encoder_for(records, tok)
    data = [enc.example(r) for r in records]
    val = [enc.example(r) for r in val_records]
    n_params = sum(p.numel() for p in model.parameters())
    n_train = sum(p.numel() for p in model.parameters() if p.requires_grad)

    opt, opt_name = make_optimizer([p for p in model.parameters() if p.requires_grad],
                                   args.lr, args.weight_decay, device)
    bs = args.batch_size
    steps_per_epoch = max(1, len(data) // bs)
    max_steps = args.max_steps or steps_per_epoch * args.epochs
    max_time = args.max_minutes * 60.0 if args.max_minutes else math.inf
    print(f'{mode}: {n_params / 1e6:.2f} M parameters ({n_train / 1e6:.3f} M trained), '
          f'{len(data)} records, batch {bs}, up to {max_steps} steps'
          + (f' / {args.max_minutes} min' if args.max_minutes else '')
          + f', {opt_name} on {device}', flush=True)

    stream = _start_stream(args) if args.stream else None
    fresh: list[int] = []
    streamed = 0

    from tqdm import tqdm
    steps, losses, val_curve = [], [], []
    t0 = time.monotonic()
    step = 0
    epoch = 0
    order: list[int] = []
    model.train()
    bar = tqdm(total=max_steps, unit='step', mininterval=5.0)
    progress = 0.0
    while progress < 1.0:
        if stream is not None and len(fresh) < 4 * bs:  # pull only what training consumes
            for recs in _drain(stream[0], 1):
                fresh += range(len(data), len(data) + len(recs))
                data += [enc.example(r) for r in recs]
                streamed += len(recs)
        if len(fresh) >= bs:  # unseen streamed examples first: fresh data every step
            idx, fresh = fresh[:bs], fresh[bs:]
        else:
            if len(order) < bs:
                perm = list(range(len(data)))
                random.shuffle(perm)
                order += perm
                epoch += 1
            idx, order = order[:bs], order[bs:]
        ids, labels, mask = collate([data[i] for i in idx], tok.pad_token_id)
        ids, labels, mask = ids.to(device), labels.to(device), mask.to(device)
        for g in opt.param_groups:
            g['lr'] = args.lr * lr_factor(progress, args.warmup)
        loss = model(input_ids=ids, attention_mask=mask, labels=labels).loss
        opt.zero_grad(set_to_none=True)
        loss.backward()
        if args.clip > 0:
            torch.nn.utils.clip_grad_norm_(model.parameters(), args.clip)
        opt.step()
        step += 1
        steps.append(step)
        losses.append(float(loss.detach()))
        bar.update(1)
        elapsed = time.monotonic() - t0
        progress = max(step / max_steps, elapsed / max_time)
        if step % 50 == 0:
            bar.set_postfix(loss=f'{sum(losses[-50:]) / 50:.4f}', epoch=epoch,
                            min=f'{elapsed / 60:.1f}')
        if val and (step % args.eval_every == 0 or progress >= 1.0):
            val_curve.append((step, evaluate_loss(model, val, tok.pad_token_id, device)))
            print(f'\nstep {step}: held-out loss {val_curve[-1][1]:.4f}', flush=True)
            model.train()
        if args.save_every and step % args.save_every == 0:
            save_model(model, tok, out, mode)
    bar.close()
    if stream is not None:
        for proc in stream[1]:
            proc.terminate()
            proc.join(5)
    elapsed = time.monotonic() - t0
    save_model(model, tok, out, mode)
    save_loss_curve(steps, losses, out / 'loss.png', val_curve)
    log = {'mode': mode, 'steps': step, 'epochs': round(step * bs / max(1, len(data)), 3),
           'records': len(data), 'streamed_records': streamed,
           'examples_seen': step * bs, 'batch_size': bs, 'lr': args.lr,
           'weight_decay': args.weight_decay, 'optimizer': opt_name, 'device': device,
           'seed': args.seed, 'train_seconds': round(elapsed, 1),
           'final_loss': sum(losses[-50:]) / max(1, len(losses[-50:])),
           'val_loss': val_curve, 'parameters': n_params, 'trained_parameters': n_train,
           'args': {k: (v if not isinstance(v, Path) else str(v)) for k, v in vars(args).items()},
           'loss_every_10': losses[::10]}
    (out / 'train_log.json').write_text(json.dumps(log, indent=1) + '\n')
    print(f'saved {mode} model to {out} after {step} steps in {elapsed / 60:.1f} min '
          f'(loss {log["final_loss"]:.4f})', flush=True)
    return log


def warm_start(model_dir: str | os.PathLike, tok):
    """Load a small model and carry its weights over to the tokenizer ``tok``.

    Token embeddings are matched by piece string, so a model trained with an older
    task tokenizer (e.g. without byte fallback) continues training with the new one
    unchanged on every shared piece. Pieces the old vocabulary lacks start at zero:
    with tied embeddings their logit is 0, far below the trained tokens' logits.
    """
    import torch
    from transformers import AutoModelForCausalLM, AutoTokenizer

    model = AutoModelForCausalLM.from_pretrained(str(model_dir), local_files_only=True,
                                                 dtype=torch.float32)
    old = AutoTokenizer.from_pretrained(str(model_dir), local_files_only=True).get_vocab()
    new = tok.get_vocab()
    if old == new:
        return model
    emb_old = model.get_input_embeddings().weight.detach().clone()
    emb = torch.zeros(len(tok), emb_old.shape[1])
    shared = [(i_new, old[p]) for p, i_new in new.items() if p in old]
    emb[[a for a, _ in shared]] = emb_old[[b for _, b in shared]]
    model.resize_token_embeddings(len(tok), mean_resizing=False)
    model.get_input_embeddings().weight.data.copy_(emb)
    if not model.config.tie_word_embeddings:
        head_old = model.get_output_embeddings().weight.detach()
        head = torch.zeros_like(emb)
        head[[a for a, _ in shared]] = head_old[[b for _, b in shared]]
        model.get_output_embeddings().weight.data.copy_(head)
    model.config.vocab_size = len(tok)
    for k in ('bos_token_id', 'eos_token_id', 'pad_token_id'):
        setattr(model.config, k, getattr(tok, k))
    print(f'warm start from {model_dir}: {len(shared)} of {len(tok)} token embeddings '
          f'carried over', flush=True)
    return model


def _start_stream(args):
    """Generator processes that feed fresh dialect records (``--stream``)."""
    import multiprocessing as mp
    from .dataset import stream_dialect
    ctx = mp.get_context('spawn')
    queue = ctx.Queue(maxsize=4)  # workers idle unless training keeps up
    procs = []
    for w in range(args.stream_workers):
        proc = ctx.Process(target=stream_dialect, daemon=True,
                           args=(queue, args.stream_seed + w * 100_000_000,
                                 args.stream_clearance))
        proc.start()
        procs.append(proc)
    return queue, procs


def _drain(queue, max_items: int):
    import queue as q
    for _ in range(max_items):
        try:
            yield queue.get_nowait()
        except q.Empty:
            return


def evaluate_loss(model, data, pad_id: int, device: str, bs: int = 128) -> float:
    import torch
    model.eval()
    tot, n = 0.0, 0
    with torch.no_grad():
        for s in range(0, len(data), bs):
            ids, labels, mask = collate(data[s:s + bs], pad_id)
            out = model(input_ids=ids.to(device), attention_mask=mask.to(device),
                        labels=labels.to(device))
            k = int((labels[:, 1:] != IGNORE).sum())
            tot += float(out.loss) * k
            n += k
    return tot / max(1, n)


def save_model(model, tok, out: Path, mode: str) -> None:
    """Model (safetensors) or PEFT adapter, tokenizer, generation config, format marker."""
    model.save_pretrained(out, safe_serialization=True)
    tok.save_pretrained(out)
    if mode == 'scratch':
        from transformers import GenerationConfig
        GenerationConfig(bos_token_id=tok.bos_token_id, eos_token_id=tok.eos_token_id,
                         pad_token_id=tok.pad_token_id, max_new_tokens=40, do_sample=False
                         ).save_pretrained(out)
        (out / FMP_FILE).write_text(json.dumps({'fmp_format': 'dialect', 'version': 1,
                                                 'arc_segments': 1}, indent=2) + '\n')


def build_argparser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--data', nargs='+', required=True, help='training JSONL file(s)')
    ap.add_argument('--val-data', help='held-out JSONL (first 512 records) for a val loss')
    ap.add_argument('--out', required=True, help='output directory (adapter or model)')
    ap.add_argument('--model', help='local HF causal-LM directory to LoRA-fine-tune')
    ap.add_argument('--from-scratch', action='store_true',
                    help='train the small planner model (Llama architecture) from scratch')
    ap.add_argument('--tokenizer', help='(scratch) tokenizer dir; default: build one')
    ap.add_argument('--init-model',
                    help='(scratch) continue from this small model directory (weights '
                         'carried over to the new tokenizer by piece)')
    ap.add_argument('--epochs', type=float, default=60)
    ap.add_argument('--max-steps', type=int, default=0)
    ap.add_argument('--max-minutes', type=float, default=0.0, help='wall-time budget')
    ap.add_argument('--batch-size', type=int, default=4)
    ap.add_argument('--lr', type=float, default=2e-4)
    ap.add_argument('--weight-decay', type=float, default=0.01)
    ap.add_argument('--warmup', type=float, default=0.03, help='warm-up fraction of the run')
    ap.add_argument('--clip', type=float, default=1.0, help='gradient-norm clip (0 = off)')
    ap.add_argument('--lora-r', type=int, default=16)
    ap.add_argument('--lora-alpha', type=int, default=32)
    ap.add_argument('--lora-dropout', type=float, default=0.05)
    ap.add_argument('--lora-targets', default='',
                    help='comma-separated module names (default: PEFT\'s per-architecture '
                         'choice, q_proj,v_proj for Llama)')
    ap.add_argument('--hidden', type=int, default=192)
    ap.add_argument('--layers', type=int, default=6)
    ap.add_argument('--heads', type=int, default=6)
    ap.add_argument('--intermediate', type=int, default=512)
    ap.add_argument('--max-positions', type=int, default=128)
    ap.add_argument('--stream', action='store_true',
                    help='(dialect) also generate fresh labelled scenarios while training')
    ap.add_argument('--stream-seed', type=int, default=10_000_000,
                    help='first seed of streamed scenarios (disjoint from held-out seeds)')
    ap.add_argument('--stream-clearance', type=float, default=0.7)
    ap.add_argument('--stream-workers', type=int, default=1)
    ap.add_argument('--limit', type=int, default=0, help='use the first N records only')
    ap.add_argument('--eval-every', type=int, default=500)
    ap.add_argument('--save-every', type=int, default=0)
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--threads', type=int, default=0, help='torch CPU threads (0 = default)')
    ap.add_argument('--device', default='auto', help="'cpu', 'cuda' or 'auto'")
    return ap


def main(argv: list[str] | None = None) -> int:
    import signal
    args = build_argparser().parse_args(argv)
    # SIGTERM ends like Ctrl-C, so that data workers are stopped with the trainer.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    if args.batch_size < 1 or args.lr <= 0 or args.epochs <= 0:
        raise SystemExit('--batch-size, --lr and --epochs must be positive')
    train(args)
    return 0


if __name__ == '__main__':
    sys.exit(main())
