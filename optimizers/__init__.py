"""Optimizer plugins bundled with the harness; each is one class with ``minimize(problem, rng) -> Front``."""
