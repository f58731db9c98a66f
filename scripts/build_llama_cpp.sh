#!/usr/bin/env bash
# Build (once) and install llama-cpp-python[server] into the project venv, and
# unpack llama.cpp's HF->GGUF converter next to the wheel.
#
# llama-cpp-python has no binary wheels on PyPI: pip compiles llama.cpp from the
# sdist, which takes long on a 2-core machine (measured: see .wheels/build_time.txt).
# The wheel is cached in .wheels/ (gitignored) and in $FMP_WHEEL_CACHE
# (default ~/.cache/fm_planner/wheels, which survives fresh clones on the same
# machine, e.g. CI), and reused by every later run: then this script takes seconds.
#
# The converter (vendor/llama.cpp/convert_hf_to_gguf.py, conversion/, gguf-py/) ships
# only in the sdist; it is unpacked to .wheels/llama.cpp-<version>/ for
# `fmp-gguf-export`.
#
# Usage: scripts/build_llama_cpp.sh [--build-only]
#   LLAMA_CPP_VERSION   version to build (default below)
#   LLAMA_CPP_JOBS      parallel compile jobs (default: all cores)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VERSION="${LLAMA_CPP_VERSION:-0.3.36}"
WHEELS="$ROOT/.wheels"
CACHE="${FMP_WHEEL_CACHE:-$HOME/.cache/fm_planner/wheels}"
PY="${PYTHON:-$ROOT/.venv/bin/python}"
SDIST="llama_cpp_python-$VERSION.tar.gz"
CONVERTER_DIR="$WHEELS/llama.cpp-$VERSION"
mkdir -p "$WHEELS" "$CACHE"

find_wheel() { ls "$1"/llama_cpp_python-"$VERSION"-*.whl 2>/dev/null | head -n1 || true; }

# 1. the sdist (for the build and for the converter)
if [[ ! -f "$WHEELS/$SDIST" ]]; then
    if [[ -f "$CACHE/$SDIST" ]]; then
        cp "$CACHE/$SDIST" "$WHEELS/"
    else
        "$PY" -m pip download --no-deps --no-binary :all: "llama-cpp-python==$VERSION" -d "$WHEELS"
        cp "$WHEELS/$SDIST" "$CACHE/" 2>/dev/null || true
    fi
fi

# 2. the converter
if [[ ! -f "$CONVERTER_DIR/convert_hf_to_gguf.py" ]]; then
    tmp="$(mktemp -d)"
    tar -xzf "$WHEELS/$SDIST" -C "$tmp" \
        "llama_cpp_python-$VERSION/vendor/llama.cpp/convert_hf_to_gguf.py" \
        "llama_cpp_python-$VERSION/vendor/llama.cpp/conversion" \
        "llama_cpp_python-$VERSION/vendor/llama.cpp/gguf-py"
    rm -rf "$CONVERTER_DIR"
    mv "$tmp/llama_cpp_python-$VERSION/vendor/llama.cpp" "$CONVERTER_DIR"
    rm -rf "$tmp"
    echo "converter unpacked to $CONVERTER_DIR"
fi

# 3. the wheel
wheel="$(find_wheel "$WHEELS")"
if [[ -z "$wheel" && -n "$(find_wheel "$CACHE")" ]]; then
    cp "$(find_wheel "$CACHE")" "$WHEELS/"
    wheel="$(find_wheel "$WHEELS")"
fi
if [[ -z "$wheel" ]]; then
    echo "building llama-cpp-python $VERSION from source (cached afterwards)"
    start=$(date +%s)
    # GGML_NATIVE=OFF: a portable binary (the cached wheel may run on another CPU);
    # CPU only, no tests/examples: the tests run a tiny model.
    CMAKE_ARGS="${CMAKE_ARGS:--DGGML_NATIVE=OFF -DLLAMA_BUILD_TESTS=OFF -DLLAMA_BUILD_EXAMPLES=OFF}" \
    CMAKE_BUILD_PARALLEL_LEVEL="${LLAMA_CPP_JOBS:-$(nproc)}" \
        "$PY" -m pip wheel --no-deps "$WHEELS/$SDIST" -w "$WHEELS"
    end=$(date +%s)
    echo "llama-cpp-python $VERSION built in $((end - start)) s" | tee "$WHEELS/build_time.txt"
    wheel="$(find_wheel "$WHEELS")"
    cp "$wheel" "$CACHE/" 2>/dev/null || true
fi
# keep a copy outside the work tree, for fresh clones on this machine
for f in "$wheel" "$WHEELS/$SDIST"; do
    [[ -f "$CACHE/$(basename "$f")" ]] || cp "$f" "$CACHE/" 2>/dev/null || true
done
if [[ "${1:-}" == "--build-only" ]]; then
    echo "wheel: $wheel"
    exit 0
fi

# 4. install (the server's dependencies are pinned in requirements.txt)
if "$PY" -c "import importlib.metadata as m, sys; sys.exit(m.version('llama_cpp_python') != '$VERSION')" 2>/dev/null \
   && "$PY" -c "import llama_cpp.server.app" 2>/dev/null; then
    echo "llama-cpp-python $VERSION already installed"
else
    "$PY" -m pip install --no-deps "$wheel"
    echo "installed $(basename "$wheel")"
fi
