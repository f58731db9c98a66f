#!/usr/bin/env bash
# The main job. Until the full mission exists, it benchmarks every planner on the
# paper's S1 and S2 and shows where the table and plots were written.
set -euo pipefail
out="${FMP_OUT:-out/demo}"
python -m fm_planner_core.benchmark --scenarios s1 s2 --seeds 10 --random 0 --out "$out" "$@"
