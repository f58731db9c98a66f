"""FM-Planner bringup: MCAP recorder, replayer and recovery tools (more to come)."""
