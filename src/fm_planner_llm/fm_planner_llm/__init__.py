"""LLM-guided path planning for FM-Planner (the planner node and its backends)."""
