"""The small planner model's tokenizer: a SentencePiece BPE model with one token per task word.

Every word of the small-model dialect (see :mod:`fm_planner_llm.prompt`) is a single
token: the keywords ``S G C W >``, obstacle indices ``o0``..``o15``, octagon vertex
indices ``v0``..``v7`` and every coordinate quantized to 0.1 m in [-10, 10] m
(``-10.0``..``10.0``). A base alphabet (printable ASCII) keeps any other text
tokenizable, character by character.

The model is a plain SentencePiece BPE ``tokenizer.model`` (what llama.cpp's
``convert_hf_to_gguf.py`` accepts) plus the matching Hugging Face ``LlamaTokenizer``
files, so ``AutoTokenizer.from_pretrained(model_dir)`` works offline. The pieces
are learned (not user-defined symbols) because Hugging Face's SentencePiece
converter rebuilds BPE merges from the vocabulary and would split user-defined
symbols into characters.

Usage::

    python -m fm_planner_llm.tokenizer OUT_DIR     # build and verify
"""

from __future__ import annotations

import argparse
import json
import os
import random
import sys
import tempfile
from pathlib import Path

#: Coordinate grid of the dialect [m].
COORD_STEP = 0.1
COORD_LIMIT = 10.0
MAX_OBSTACLES = 16
MAX_VERTICES = 8
KEYWORDS = ('S', 'G', 'C', 'W', '>')
SPECIAL = {'unk_token': '<unk>', 'bos_token': '<s>', 'eos_token': '</s>', 'pad_token': '<pad>'}
_BASE_CHARS = ('abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789'
               '.,-+[]{}()<>:;=_/\\\'"!?#*@%&|~`^$')


def coord_words() -> list[str]:
    """All quantized coordinate words, '-10.0' .. '10.0' (no '-0.0')."""
    n = round(COORD_LIMIT / COORD_STEP)
    return [format_coord(k * COORD_STEP) for k in range(-n, n + 1)]


def format_coord(v: float) -> str:
    """Quantize ``v`` [m] to the 0.1 m grid, clipped to +-10 m, as one dialect word."""
    v = min(max(float(v), -COORD_LIMIT), COORD_LIMIT)
    s = f'{round(v / COORD_STEP) * COORD_STEP:.1f}'
    return '0.0' if s == '-0.0' else s


def task_words() -> list[str]:
    """Every word that must be exactly one token."""
    return (list(KEYWORDS) + [f'o{i}' for i in range(MAX_OBSTACLES)]
            + [f'v{j}' for j in range(MAX_VERTICES)] + coord_words())


def train_sentencepiece(model_file: str | os.PathLike, words: list[str], *,
                        repeats: int = 40, vocab_size: int = 2000,
                        byte_fallback: bool = True, seed: int = 0) -> Path:
    """Train a SentencePiece BPE model in which every word of ``words`` is one piece.

    The corpus is the base alphabet plus ``repeats`` shuffled copies of ``words``, so
    BPE merges every word completely. ``byte_fallback`` adds the 256 ``<0x..>`` byte
    pieces: any text then tokenizes. Without them llama.cpp aborts the whole server
    process (``std::out_of_range`` in its SPM tokenizer) on a character outside the
    vocabulary, e.g. a newline in a client's prompt. Writes ``model_file``.
    """
    import sentencepiece as spm

    rng = random.Random(seed)
    lines = [' '.join(_BASE_CHARS)]
    for _ in range(repeats):
        w = list(words)
        rng.shuffle(w)
        lines.append(' '.join(w))
    with tempfile.TemporaryDirectory() as tmp:
        corpus = Path(tmp) / 'corpus.txt'
        corpus.write_text('\n'.join(lines) + '\n', encoding='utf-8')
        spm.SentencePieceTrainer.train(
            input=str(corpus), model_prefix=str(Path(tmp) / 'spm'), model_type='bpe',
            vocab_size=vocab_size, hard_vocab_limit=False, character_coverage=1.0,
            unk_id=0, bos_id=1, eos_id=2, pad_id=3,
            unk_piece=SPECIAL['unk_token'], bos_piece=SPECIAL['bos_token'],
            eos_piece=SPECIAL['eos_token'], pad_piece=SPECIAL['pad_token'],
            add_dummy_prefix=True, remove_extra_whitespaces=True, split_digits=False,
            split_by_number=False, byte_fallback=byte_fallback,
            max_sentence_length=1 << 20, num_threads=1, minloglevel=2)
        out = Path(model_file)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes((Path(tmp) / 'spm.model').read_bytes())
    return out


def build_tokenizer(out_dir: str | os.PathLike, seed: int = 0,
                    byte_fallback: bool = True) -> Path:
    """Train the SentencePiece model and write the HF tokenizer files into ``out_dir``.

    Returns the directory. Raises RuntimeError when a task word is not one token.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    train_sentencepiece(out / 'tokenizer.model', task_words(), seed=seed,
                        byte_fallback=byte_fallback)
    config = {
        'tokenizer_class': 'LlamaTokenizer', **SPECIAL,
        'add_bos_token': True, 'add_eos_token': False, 'legacy': False,
        'clean_up_tokenization_spaces': False, 'model_max_length': 256,
        'padding_side': 'left',
    }
    (out / 'tokenizer_config.json').write_text(json.dumps(config, indent=2) + '\n')
    (out / 'special_tokens_map.json').write_text(json.dumps(SPECIAL, indent=2) + '\n')
    verify_tokenizer(out)
    return out


def load_tokenizer(model_dir: str | os.PathLike):
    """``AutoTokenizer.from_pretrained(model_dir)`` (offline)."""
    from transformers import AutoTokenizer
    return AutoTokenizer.from_pretrained(str(model_dir), local_files_only=True)


def verify_tokenizer(model_dir: str | os.PathLike) -> None:
    """Check one token per task word and an exact round trip, in SentencePiece and HF."""
    import sentencepiece as spm
    sp = spm.SentencePieceProcessor(model_file=str(Path(model_dir) / 'tokenizer.model'))
    tok = load_tokenizer(model_dir)
    bad = [w for w in task_words()
           if len(sp.encode(w)) != 1 or len(tok.encode(w, add_special_tokens=False)) != 1]
    if bad:
        raise RuntimeError(f'task words that are not single tokens: {bad[:20]}')
    sample = 'S 0.0 6.0 G 0.0 -7.0 C 0.7 o0 0.0 -1.5 o1 -10.0 -5.5 > W o0 v3 o1 v2 G'
    ids = tok.encode(sample, add_special_tokens=False)
    if ids != sp.encode(sample) or tok.decode(ids) != sample:
        raise RuntimeError('tokenizer round trip is not exact')


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('out_dir')
    args = ap.parse_args(argv)
    out = build_tokenizer(args.out_dir)
    tok = load_tokenizer(out)
    print(f'tokenizer written to {out} ({len(tok)} tokens)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
