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

def default_ckpt_dir(run_name: str) -> Path:
    """Where the resumable state of run ``run_name`` lives (outside git):
    ``$FMP_TRAIN_CACHE`` or ``~/.cache/fm_planner/train``, then ``<run_name>``."""
    base = os.environ.get('FMP_TRAIN_CACHE') or Path.home() / '.cache' / 'fm_planner' / 'train'
    return Path(base) / run_name


#: Checkpoint file of a run directory (torch.save of the whole training state).
CKPT_FILE = 'checkpoint.pt'


def save_checkpoint(path: Path, state: dict) -> None:
    """Write ``state`` atomically (a stop mid-write leaves the previous checkpoint)."""
    import torch
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix('.tmp')
    torch.save(state, tmp)
    os.replace(tmp, path)


class _StopFlag:
    """SIGTERM/SIGINT set a flag; the loop checkpoints after the current step and ends."""

    def __init__(self):
        import signal
        self.stop = False
        self._old = {}
        for sig in (signal.SIGTERM, signal.SIGINT):
            try:
                self._old[sig] = signal.signal(sig, self._set)
            except ValueError:  # not the main thread (tests): no handler, no flag
                pass

    def _set(self, signum, frame):
        self.stop = True

    def restore(self):
        import signal
        for sig, h in self._old.items():
            signal.signal(sig, h)


def train(args) -> dict:
    """Train (or continue with ``args.resume``); returns the training log.

    The state that makes a run resumable (model and optimizer state, step, elapsed
    time, data order and position, RNG states, curves) is written to
    ``args.ckpt_dir`` every ``args.ckpt_minutes`` and when SIGTERM/SIGINT arrives;
    ``--resume`` continues from it exactly: the same batches in the same order, the
    same learning rate per step (the wall-time part of the schedule counts the
    earlier runs' time too).
    """
    import torch

    torch.manual_seed(args.seed)
    random.seed(args.seed)
    if args.threads:
        torch.set_num_threads(args.threads)
    device = resolve_device(args.device)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ckpt_dir = Path(args.ckpt_dir) if args.ckpt_dir else default_ckpt_dir(
        args.run_name or out.resolve().name)
    ckpt_path = ckpt_dir / CKPT_FILE
    ckpt = None
    if args.resume:
        if not ckpt_path.is_file():
            raise SystemExit(f'--resume: no checkpoint at {ckpt_path}')
        ckpt = torch.load(ckpt_path, map_location='cpu', weights_only=False)
        print(f'resuming from {ckpt_path} at step {ckpt["step"]} '
              f'({ckpt["elapsed"] / 60:.1f} min trained)', flush=True)

    records = read_jsonl(args.data, args.limit) if args.data else []
    val_records = read_jsonl(args.val_data, 512) if args.val_data else []

    if args.from_scratch:
        from .tokenizer import build_tokenizer, load_tokenizer
        if ckpt is not None:
            tok_dir = ckpt_dir / 'tokenizer'
        else:
            tok_dir = Path(args.tokenizer) if args.tokenizer else build_tokenizer(out)
        tok = load_tokenizer(tok_dir)
        if tok_dir != out:
            tok.save_pretrained(out)
            (out / 'tokenizer.model').write_bytes((tok_dir / 'tokenizer.model').read_bytes())
        if ckpt is not None:
            from transformers import LlamaConfig, LlamaForCausalLM
            model = LlamaForCausalLM(LlamaConfig.from_dict(ckpt['model_config']))
            model.load_state_dict(ckpt['model'])
        elif args.init_model:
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
        if ckpt is not None:
            model.load_state_dict(ckpt['model'])
        mode = 'lora'
    model.to(device)
    if not records and not args.stream:
        raise ValueError('no training records (give --data, or --stream)')
    enc = encoder_for(records or [{'prompt': '', 'completion': ''}], tok)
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
          f'{len(data)} records' + (' + stream' if args.stream else '') + f', batch {bs}, '
          f'up to {max_steps} steps'
          + (f' / {args.max_minutes} min' if args.max_minutes else '')
          + f', {opt_name} on {device}; checkpoints in {ckpt_dir}', flush=True)

    # -- state (everything a checkpoint restores) --
    steps, losses, val_curve = [], [], []
    step, epoch, elapsed_before = 0, 0, 0.0
    order: list[int] = []
    stream_pos: list[int] | None = None   # next seed per stream worker
    streamed = 0
    if ckpt is not None:
        opt.load_state_dict(ckpt['optimizer'])
        step, epoch, elapsed_before = ckpt['step'], ckpt['epoch'], ckpt['elapsed']
        order, streamed = list(ckpt['order']), ckpt['streamed']
        stream_pos = ckpt.get('stream_pos')
        steps, losses, val_curve = ckpt['steps'], ckpt['losses'], ckpt['val_curve']
        random.setstate(ckpt['py_rng'])
        torch.set_rng_state(ckpt['torch_rng'])
        if ckpt['n_records'] != len(data):
            raise SystemExit(f'--resume: the run was started on {ckpt["n_records"]} '
                             f'records, --data now gives {len(data)}')
    elif mode == 'scratch':
        tok.save_pretrained(ckpt_dir / 'tokenizer')
        (ckpt_dir / 'tokenizer').mkdir(parents=True, exist_ok=True)
        (ckpt_dir / 'tokenizer' / 'tokenizer.model').write_bytes(
            (out / 'tokenizer.model').read_bytes())

    stream = StreamReader(args, stream_pos) if args.stream else None

    def checkpoint(elapsed: float) -> None:
        save_checkpoint(ckpt_path, {
            'model': model.state_dict(), 'optimizer': opt.state_dict(),
            'model_config': model.config.to_dict() if mode == 'scratch' else None,
            'step': step, 'epoch': epoch, 'elapsed': elapsed, 'order': order,
            'streamed': streamed, 'stream_pos': stream.positions() if stream else None,
            'n_records': len(data), 'py_rng': random.getstate(),
            'torch_rng': torch.get_rng_state(), 'steps': steps, 'losses': losses,
            'val_curve': val_curve,
            'args': {k: (v if not isinstance(v, Path) else str(v))
                     for k, v in vars(args).items()}})

    from tqdm import tqdm
    t0 = time.monotonic()
    t_ckpt = t_log = t0
    model.train()
    bar = tqdm(total=max_steps, initial=step, unit='step', mininterval=5.0,
               disable=not sys.stderr.isatty())
    progress = max(step / max_steps, elapsed_before / max_time)
    flag = _StopFlag()
    stopped = False
    try:
        while progress < 1.0:
            if stream is not None:  # every batch is fresh data, in seed order
                batch = [enc.example(r) for r in stream.take(bs)]
                streamed += bs
            else:
                if len(order) < bs:
                    perm = list(range(len(data)))
                    random.shuffle(perm)
                    order += perm
                    epoch += 1
                idx, order = order[:bs], order[bs:]
                batch = [data[i] for i in idx]
            ids, labels, mask = collate(batch, tok.pad_token_id)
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
            now = time.monotonic()
            elapsed = elapsed_before + now - t0
            progress = max(step / max_steps, elapsed / max_time)
            evaluated = bool(val) and (step % args.eval_every == 0 or progress >= 1.0)
            if evaluated:
                val_curve.append((step, evaluate_loss(model, val, tok.pad_token_id, device)))
                model.train()
            if step % 50 == 0 or evaluated or now - t_log >= args.log_seconds:
                k = min(50, len(losses))
                msg = (f'step {step}/{max_steps} loss {sum(losses[-k:]) / k:.4f} '
                       f'lr {opt.param_groups[0]["lr"]:.2e} {elapsed / 60:.1f} min'
                       + (f' val {val_curve[-1][1]:.4f}' if evaluated else ''))
                bar.set_postfix_str(msg, refresh=False)
                if bar.disable and (evaluated or now - t_log >= args.log_seconds):
                    print(time.strftime('%H:%M:%S ') + msg, flush=True)  # for log files
                    t_log = now
            if args.save_every and step % args.save_every == 0:
                save_model(model, tok, out, mode, args)
            if flag.stop or (args.stop_after and step >= args.stop_after):
                stopped = True
                break
            if args.ckpt_minutes and now - t_ckpt >= 60.0 * args.ckpt_minutes:
                checkpoint(elapsed)
                t_ckpt = now
    finally:
        flag.restore()
        bar.close()
        if stream is not None:
            stream.close()
    elapsed = elapsed_before + time.monotonic() - t0
    checkpoint(elapsed)
    if stopped:
        print(f'stopped by a signal at step {step}: checkpoint {ckpt_path} '
              '(continue with --resume)', flush=True)
    save_model(model, tok, out, mode, args)
    save_loss_curve(steps, losses, out / 'loss.png', val_curve)
    n_seen = step * bs
    log = {'mode': mode, 'steps': step, 'epochs': round(n_seen / max(1, len(data)), 3),
           'records': len(data), 'streamed_records': streamed,
           'examples_seen': n_seen, 'batch_size': bs, 'lr': args.lr,
           'weight_decay': args.weight_decay, 'optimizer': opt_name, 'device': device,
           'seed': args.seed, 'train_seconds': round(elapsed, 1), 'stopped': stopped,
           'checkpoint': str(ckpt_path),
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


class StreamReader:
    """Fresh labelled records from generator processes, in a fixed order (``--stream``).

    Worker ``w`` labels scenarios from seed ``stream_seed + w * 10**8`` on, in chunks
    (:func:`fm_planner_llm.dataset.stream_dialect`); the reader takes the chunks round
    robin, so the record sequence does not depend on timing: the trainer waits when the
    generators are behind. :meth:`positions` (the next seed of every worker, the worker
    whose chunk comes next and the records left of the current chunk) is what a
    checkpoint keeps; a reader built from it continues the same sequence.
    """

    def __init__(self, args, state: dict | None = None):
        import multiprocessing as mp
        from .dataset import stream_dialect
        w = max(1, int(args.stream_workers))
        self.next_seed = list(state['next_seed']) if state else \
            [args.stream_seed + k * 100_000_000 for k in range(w)]
        self.turn = state['turn'] if state else 0
        self.buffer: list[dict] = list(state['buffer']) if state else []
        opts = stream_options(args)
        ctx = mp.get_context('spawn')
        self.queues, self.procs = [], []
        for k in range(len(self.next_seed)):
            q = ctx.Queue(maxsize=4)  # workers idle unless training keeps up
            proc = ctx.Process(target=stream_dialect, daemon=True,
                               args=(q, self.next_seed[k], args.stream_clearance),
                               kwargs=opts)
            proc.start()
            self.queues.append(q)
            self.procs.append(proc)

    def take(self, n: int) -> list[dict]:
        while len(self.buffer) < n:
            recs, nxt = self.queues[self.turn].get()
            self.next_seed[self.turn] = nxt
            self.turn = (self.turn + 1) % len(self.queues)
            self.buffer += recs
        out, self.buffer = self.buffer[:n], self.buffer[n:]
        return out

    def positions(self) -> dict:
        return {'next_seed': list(self.next_seed), 'turn': self.turn,
                'buffer': list(self.buffer)}

    def close(self) -> None:
        for proc in self.procs:
            proc.terminate()
            proc.join(5)


def stream_options(args) -> dict:
    """The data-mix keywords of :func:`fm_planner_llm.dataset.stream_dialect`."""
    return {'n_obstacles': (args.stream_min_obstacles, args.stream_max_obstacles),
            'ood_fraction': args.stream_ood_fraction,
            'ood_sizes': (args.stream_ood_min_size, args.stream_ood_max_size),
            'ood_max_obstacles': args.stream_ood_max_obstacles,
            'mirror': args.stream_mirror, 'revision_fraction': args.stream_revision_fraction,
            'extents': args.stream_extents}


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


def save_model(model, tok, out: Path, mode: str, args=None) -> None:
    """Model (safetensors) or PEFT adapter, tokenizer, generation config, format marker."""
    model.save_pretrained(out, safe_serialization=True)
    tok.save_pretrained(out)
    if mode == 'scratch':
        from transformers import GenerationConfig
        GenerationConfig(bos_token_id=tok.bos_token_id, eos_token_id=tok.eos_token_id,
                         pad_token_id=tok.pad_token_id, max_new_tokens=40, do_sample=False
                         ).save_pretrained(out)
        fmp = {'fmp_format': 'dialect', 'version': 1, 'arc_segments': 1}
        if args is not None and getattr(args, 'stream_extents', False):
            fmp.update(version=2, extents=True)  # sizes of non-unit boxes in the prompt
        if args is not None and getattr(args, 'stream_revision_fraction', 0.0) > 0:
            fmp['critique'] = True  # trained on revision prompts (fm_planner_llm.critique)
        (out / FMP_FILE).write_text(json.dumps(fmp, indent=2) + '\n')


def build_argparser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--data', nargs='+', default=[],
                    help='training JSONL file(s) (optional with --stream)')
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
                    help='(dialect) train on fresh labelled scenarios generated while '
                         'training (every batch new data, in seed order; --data unused)')
    ap.add_argument('--stream-seed', type=int, default=10_000_000,
                    help='first seed of streamed scenarios (disjoint from held-out seeds)')
    ap.add_argument('--stream-clearance', type=float, default=0.7)
    ap.add_argument('--stream-workers', type=int, default=1)
    ap.add_argument('--stream-min-obstacles', type=int, default=2)
    ap.add_argument('--stream-max-obstacles', type=int, default=8)
    ap.add_argument('--stream-ood-fraction', type=float, default=0.0,
                    help='share of scenarios with box sizes drawn from --stream-ood-*-size '
                         'and up to --stream-ood-max-obstacles boxes')
    ap.add_argument('--stream-ood-min-size', type=float, default=0.5)
    ap.add_argument('--stream-ood-max-size', type=float, default=1.2)
    ap.add_argument('--stream-ood-max-obstacles', type=int, default=10)
    ap.add_argument('--stream-mirror', action='store_true',
                    help='also emit every scenario mirrored in x (relabelled)')
    ap.add_argument('--stream-revision-fraction', type=float, default=0.0,
                    help='share of revision records (a colliding answer + the checker\'s '
                         'critique -> the label; fm_planner_llm.critique)')
    ap.add_argument('--stream-extents', action='store_true',
                    help='prompts give the sizes of boxes that are not 1 m cubes '
                         '(dialect version 2)')
    ap.add_argument('--limit', type=int, default=0, help='use the first N records only')
    ap.add_argument('--eval-every', type=int, default=500)
    ap.add_argument('--save-every', type=int, default=0)
    ap.add_argument('--run-name', default='',
                    help='checkpoint directory name (default: the name of --out)')
    ap.add_argument('--ckpt-dir', default='',
                    help='resumable state here (default ~/.cache/fm_planner/train/<run-name>, '
                         'or $FMP_TRAIN_CACHE/<run-name>)')
    ap.add_argument('--ckpt-minutes', type=float, default=5.0,
                    help='checkpoint every N minutes (and on SIGTERM/SIGINT; 0 = end only)')
    ap.add_argument('--stop-after', type=int, default=0,
                    help='stop (checkpointed, resumable) after this many steps, as a '
                         'signal would; the schedule still spans the whole run')
    ap.add_argument('--resume', action='store_true',
                    help='continue the run in --ckpt-dir exactly where it stopped')
    ap.add_argument('--log-seconds', type=float, default=60.0,
                    help='a progress line at least this often when stderr is no terminal')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--threads', type=int, default=0, help='torch CPU threads (0 = default)')
    ap.add_argument('--device', default='auto', help="'cpu', 'cuda' or 'auto'")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_argparser().parse_args(argv)
    if args.batch_size < 1 or args.lr <= 0 or args.epochs <= 0:
        raise SystemExit('--batch-size, --lr and --epochs must be positive')
    train(args)
    return 0


if __name__ == '__main__':
    sys.exit(main())
