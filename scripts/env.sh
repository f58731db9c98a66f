# Source me: the venv plus the built workspace (./install), ready for the nodes.
# On a real ROS install, `source /opt/ros/jazzy/setup.bash && source install/setup.bash`
# does the same job.
_fmp_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ -z "${ROS_DISTRO:-}" ]]; then
  # shellcheck disable=SC1091
  source "${FMP_VENV:-$_fmp_root/.venv}/bin/activate"
  export AMENT_PREFIX_PATH="${FMP_VENV:-$_fmp_root/.venv}${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
fi
# shellcheck disable=SC1091
source "$_fmp_root/install/setup.bash"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export PYTHONUNBUFFERED=1
unset _fmp_root
