"""Planner backends that need more than numpy (LLMs over transformers or HTTP)."""
