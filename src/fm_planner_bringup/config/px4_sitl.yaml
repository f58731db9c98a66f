# PX4 SITL (SIH quadrotor) runs: the paper workspace, LLM planner with A* fallback.
planner:
  ros__parameters:
    default_planner: llm_local
    fallback_planner: astar
    planners: [llm_local, astar, rrt, greedy, visibility]

camera:
  ros__parameters:
    rate: 15.0
