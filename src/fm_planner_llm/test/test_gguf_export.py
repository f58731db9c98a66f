"""HF -> GGUF conversion with llama.cpp's own converter (fmp-gguf-export)."""

import pytest

from fm_planner_llm.gguf_export import (GGUFExportError, export_gguf, find_converter,
                                        shipped_model_dir)

try:
    find_converter()
    HAVE_CONVERTER = True
except GGUFExportError:
    HAVE_CONVERTER = False

needs_converter = pytest.mark.skipif(not HAVE_CONVERTER,
                                     reason='run scripts/build_llama_cpp.sh first')


def _metadata(path):
    from gguf import GGUFReader
    r = GGUFReader(str(path))
    fields = {}
    for name, f in r.fields.items():
        try:
            fields[name] = f.contents()
        except Exception:  # noqa: BLE001 - some array types have no simple value
            pass
    return fields, r.tensors


@needs_converter
@pytest.mark.slow
def test_tiny_random_llama_converts_with_its_sentencepiece_tokenizer(tmp_path):
    from fm_planner_llm.llama_server import build_tiny_random_llama
    from fm_planner_llm.tokenizer import load_tokenizer
    model = build_tiny_random_llama(tmp_path / 'hf')
    out = export_gguf(model, tmp_path / 'tiny.gguf')
    assert out.is_file() and not (tmp_path / 'tiny.gguf.part').exists()
    meta, tensors = _metadata(out)
    assert meta['general.architecture'] == 'llama'
    assert meta['tokenizer.ggml.model'] == 'llama'          # SentencePiece vocabulary
    tok = load_tokenizer(model)
    assert len(meta['tokenizer.ggml.tokens']) == len(tok)
    assert meta['llama.block_count'] == 1
    assert any(t.name == 'token_embd.weight' for t in tensors)


@needs_converter
@pytest.mark.slow
@pytest.mark.skipif(not (shipped_model_dir() / 'config.json').is_file(),
                    reason='shipped model not trained yet')
def test_shipped_model_converts(tmp_path):
    out = export_gguf(shipped_model_dir(), tmp_path / 'fmp.gguf')
    meta, _ = _metadata(out)
    assert meta['general.architecture'] == 'llama'
    assert out.stat().st_size < 64e6


def test_bad_inputs_are_typed_errors(tmp_path, monkeypatch):
    with pytest.raises(GGUFExportError, match='config.json'):
        export_gguf(tmp_path, tmp_path / 'x.gguf')
    with pytest.raises(GGUFExportError, match='outtype'):
        export_gguf(tmp_path, tmp_path / 'x.gguf', outtype='q3')
    monkeypatch.setenv('FMP_LLAMA_CPP_CONVERTER', str(tmp_path / 'nope.py'))
    with pytest.raises(GGUFExportError, match='does not exist'):
        find_converter()


@needs_converter
@pytest.mark.slow
def test_converter_failure_reports_its_output(tmp_path):
    d = tmp_path / 'broken'
    d.mkdir()
    (d / 'config.json').write_text('{"architectures": ["NoSuchModelForCausalLM"]}')
    with pytest.raises(GGUFExportError, match='failed') as err:
        export_gguf(d, tmp_path / 'x.gguf', timeout=120)
    assert not (tmp_path / 'x.gguf').exists() and not (tmp_path / 'x.gguf.part').exists()
    assert len(str(err.value)) > 40
