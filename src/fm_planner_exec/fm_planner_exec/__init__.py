"""FM-Planner offboard executor: MAVLink link, PX4 state machine, path follower."""
