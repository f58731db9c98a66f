#!/usr/bin/env bash
# The main job: the full mission in the embedded simulator (vehicle + camera, obstacle
# detector, planner with the shipped LLM and A* fallback, executor, recorder), paper
# scenario S2 by default. Any flag of `ros2 run fm_planner_bringup mission` can be passed:
#   make demo DEMO_ARGS="--scenario s1 --planner astar"
set -euo pipefail
exec "$(dirname "$0")/../install/fm_planner_bringup/lib/fm_planner_bringup/mission" \
  --out "${FMP_OUT:-out/mission}" "$@"
