#!/usr/bin/env bash
# Source ROS (apt install or the Jetson image's source build) and the workspace, then exec.
set -e
for f in /opt/ros/jazzy/setup.bash /opt/ros/jazzy/install/setup.bash; do
  [ -f "$f" ] && source "$f" && break
done
source /ws/install/setup.bash
exec "$@"
