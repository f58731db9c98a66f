"""The planner server (``ros2 run fm_planner_server planner``)."""
