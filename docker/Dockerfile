# FM-Planner on a real ROS 2 Jazzy install (x86_64 or arm64).
#   docker build -f docker/Dockerfile -t fm-planner .
#   docker run --rm -it --network host fm-planner            # the simulated mission
FROM ros:jazzy-ros-base-noble

ENV DEBIAN_FRONTEND=noninteractive PIP_BREAK_SYSTEM_PACKAGES=1 PYTHONUNBUFFERED=1
WORKDIR /ws

# Python deps that rosdep does not cover (pinned in requirements.txt; ROS itself comes from apt).
COPY requirements.txt /ws/requirements.txt
RUN apt-get update && apt-get install -y --no-install-recommends python3-pip && \
    grep -vE '^(ros-jazzy-|colcon-|catkin-pkg|setuptools)' requirements.txt > /tmp/req.txt && \
    pip3 install --no-cache-dir -r /tmp/req.txt && rm -rf /var/lib/apt/lists/*

COPY src /ws/src
RUN . /opt/ros/jazzy/setup.sh && apt-get update && \
    rosdep update && rosdep install --from-paths src --ignore-src -y --skip-keys "python3-torch python3-httpx" && \
    colcon build && rm -rf /var/lib/apt/lists/* build log

COPY docker/entrypoint.sh /entrypoint.sh
ENTRYPOINT ["/entrypoint.sh"]
CMD ["ros2", "run", "fm_planner_bringup", "mission", "--scenario", "s2"]
