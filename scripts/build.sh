#!/usr/bin/env bash
# Build the workspace with colcon into ./install (venv path, or a sourced /opt/ros/jazzy).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
if [[ -z "${ROS_DISTRO:-}" ]]; then
  VENV="${FMP_VENV:-$ROOT/.venv}"
  # shellcheck disable=SC1091
  source "$VENV/bin/activate"
  # The venv is the ament prefix that holds the ROS wheels' share/ and lib/.
  export AMENT_PREFIX_PATH="$VENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$VENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
  export Python3_EXECUTABLE="$VENV/bin/python"
  extra=(--cmake-args "-DPython3_EXECUTABLE=$VENV/bin/python" -DBUILD_TESTING=OFF)
else
  extra=(--cmake-args -DBUILD_TESTING=OFF)
fi
colcon --log-base build/log build --symlink-install --build-base build --install-base install \
  "$@" "${extra[@]}"
