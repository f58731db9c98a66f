"""Convert a Hugging Face model directory to GGUF for llama.cpp (``fmp-gguf-export``).

Uses llama.cpp's own converter, ``convert_hf_to_gguf.py``, of the same version as
the installed llama-cpp-python (``scripts/build_llama_cpp.sh`` unpacks it, with its
``gguf-py``, to ``.wheels/llama.cpp-<version>/``). The converter accepts Llama
models with a SentencePiece ``tokenizer.model`` (what the shipped small planner
model uses); it refuses BPE tokenizers whose pre-tokenizer it does not know.

Usage::

    fmp-gguf-export                                  # shipped model -> fmp-planner-small.gguf
    fmp-gguf-export MODEL_DIR --out model.gguf --outtype f16
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

OUTTYPES = ('f32', 'f16', 'bf16', 'q8_0', 'auto')
ENV_CONVERTER = 'FMP_LLAMA_CPP_CONVERTER'


class GGUFExportError(RuntimeError):
    """The converter is missing or failed (message carries its output tail)."""


def shipped_model_dir() -> Path:
    """The small planner model shipped in the package."""
    return Path(__file__).resolve().parent / 'models' / 'fmp-planner-small'


def _search_roots() -> list[Path]:
    roots = []
    for start in (Path.cwd(), Path(__file__).resolve().parent):
        for p in (start, *start.parents):
            if (p / '.wheels').is_dir():
                roots.append(p / '.wheels')
    cache = Path(os.environ.get('FMP_WHEEL_CACHE',
                                Path.home() / '.cache' / 'fm_planner' / 'wheels'))
    roots.append(cache)
    return roots


def llama_cpp_version() -> str | None:
    try:
        import importlib.metadata as md
        return md.version('llama_cpp_python')
    except Exception:
        return None


def find_converter(explicit: str | os.PathLike | None = None) -> Path:
    """``convert_hf_to_gguf.py``: explicit path, ``$FMP_LLAMA_CPP_CONVERTER``, or the
    one unpacked by scripts/build_llama_cpp.sh (same version as llama-cpp-python)."""
    cand = explicit or os.environ.get(ENV_CONVERTER)
    if cand:
        p = Path(cand)
        if not p.is_file():
            raise GGUFExportError(f'converter {p} does not exist')
        return p
    version = llama_cpp_version()
    found = []
    for root in _search_roots():
        names = [f'llama.cpp-{version}'] if version else []
        names += sorted((d.name for d in root.glob('llama.cpp-*')), reverse=True) \
            if root.is_dir() else []
        for name in names:
            p = root / name / 'convert_hf_to_gguf.py'
            if p.is_file():
                found.append(p)
    if not found:
        raise GGUFExportError('llama.cpp converter not found: run scripts/build_llama_cpp.sh '
                              f'(or set ${ENV_CONVERTER} to convert_hf_to_gguf.py)')
    return found[0]


def export_gguf(model_dir: str | os.PathLike, out: str | os.PathLike,
                outtype: str = 'f32', converter: str | os.PathLike | None = None,
                timeout: float = 600.0) -> Path:
    """Convert ``model_dir`` (HF safetensors + tokenizer) to the GGUF file ``out``.

    ``f32`` keeps a small model bit-exact; ``f16``/``q8_0`` halve/quarter the size.
    Returns the output path; raises :class:`GGUFExportError` with the converter's
    output on failure.
    """
    model_dir, out = Path(model_dir), Path(out)
    if outtype not in OUTTYPES:
        raise GGUFExportError(f'outtype must be one of {OUTTYPES}, got {outtype!r}')
    if not (model_dir / 'config.json').is_file():
        raise GGUFExportError(f'{model_dir} is not a Hugging Face model directory '
                              '(no config.json)')
    conv = find_converter(converter)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + '.part')
    cmd = [sys.executable, str(conv), str(model_dir), '--outfile', str(tmp),
           '--outtype', outtype]
    # The converter puts its own gguf-py first on sys.path (same version as itself).
    env = {**os.environ, 'PYTHONUNBUFFERED': '1', 'HF_HUB_OFFLINE': '1',
           'TRANSFORMERS_OFFLINE': '1'}
    env.pop('NO_LOCAL_GGUF', None)
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired as exc:
        raise GGUFExportError(f'converter timed out after {timeout:.0f} s') from exc
    if proc.returncode != 0 or not tmp.is_file():
        tmp.unlink(missing_ok=True)
        tail = (proc.stdout + proc.stderr)[-3000:]
        raise GGUFExportError(f'convert_hf_to_gguf.py failed (exit {proc.returncode}):\n{tail}')
    os.replace(tmp, out)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('model_dir', nargs='?', default=str(shipped_model_dir()),
                    help='Hugging Face model directory (default: the shipped small model)')
    ap.add_argument('--out', default='fmp-planner-small.gguf', help='output GGUF file')
    ap.add_argument('--outtype', default='f32', choices=OUTTYPES)
    ap.add_argument('--converter', help='path of convert_hf_to_gguf.py')
    args = ap.parse_args(argv)
    t0 = time.monotonic()
    try:
        out = export_gguf(args.model_dir, args.out, args.outtype, args.converter)
    except GGUFExportError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return 1
    print(f'wrote {out} ({out.stat().st_size / 1e6:.1f} MB) in {time.monotonic() - t0:.1f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
