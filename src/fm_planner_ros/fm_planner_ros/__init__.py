"""Shared ROS 2 plumbing of FM-Planner's nodes (the only place the helpers live)."""
