# The paper's physical flights: 8 x 10 x 5 m OptiTrack room (tasks T1-T3 in fm_planner_core
# scenarios), RealSense D435i on the QAV250, Llama or the shipped LM planning on the Jetson.
planner:
  ros__parameters:
    default_planner: llm_local
    fallback_planner: astar
    planners: [llm_local, llm_openai, astar, visibility]
    bounds:
      x: [-3.0, 5.0]
      y: [-1.0, 9.0]
      z: [0.0, 5.0]

obstacle_detector:
  ros__parameters:
    pose_topic: vehicle/pose        # PX4's estimate, fused from OptiTrack
    roi: [-3.0, 5.0, -1.0, 9.0, 0.0, 5.0]
