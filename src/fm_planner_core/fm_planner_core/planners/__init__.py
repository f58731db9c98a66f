"""Classical planners: grid A*, greedy descent, RRT and the exact visibility planner."""
