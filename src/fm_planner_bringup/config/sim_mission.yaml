# The simulated mission (`make demo`, sim_mission.launch.py): overrides on top of each
# package's own config/*.yaml. The mission runner and the launch file read this same file.
planner:
  ros__parameters:
    default_planner: llm_local      # the shipped small planner LM (runs offline on CPU)
    fallback_planner: astar         # used, and reported, when no valid LLM path exists in time
    planners: [llm_local, astar, rrt, greedy, visibility]
    timeout: 10.0                   # [s] per plan
    replan_on_obstacles: true       # obstacles arrive from the camera during the flight
    replan_min_interval: 1.0        # [s]

executor:
  ros__parameters:
    setpoint_rate_hz: 20.0
    cruise_speed: 1.0               # [m/s]
    land_at_goal: true
    auto_start: true

obstacle_detector:
  ros__parameters:
    backend: depth                  # weights-free depth segmentation
    pose_topic: vehicle/pose        # the executor's estimate, not ground truth

camera:
  ros__parameters:
    rate: 15.0                      # [Hz]
    imperfections: true             # RealSense-like noise, holes, range limits
