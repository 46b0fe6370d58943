"""Shared test helpers: a tiny random-search optimizer and a short-episode runner."""

from __future__ import annotations

import numpy as np

from harness.api import Front
from harness.indicators.dominance import constrained_nondominated_mask
from harness.running.measure import MeasuredOptimizer
from problems.bearing_only.episode import BearingOnlyProblem


class RandomSearch:
    """Uniform samples in the box, one evaluation call, its constrained non-dominated set."""

    def __init__(self, n_samples: int = 200):
        self.n_samples = n_samples

    def minimize(self, problem, rng):
        X = problem.xl + rng.random((self.n_samples, problem.n_var)) * (problem.xu - problem.xl)
        F, G = problem.evaluate(X)
        keep = constrained_nondominated_mask(F, G)
        return Front(X[keep], F[keep], G[keep])


def run_episode(optimizer=None, seed: int = 0, **config):
    """One episode of ``BearingOnlyProblem(**config)``; the optimizer gets its own stream, as in the runner,
    and the metrics carry the evaluation counts as a record's do."""
    problem = BearingOnlyProblem(**config)
    noise_seed, optimizer_seed = np.random.SeedSequence(seed).spawn(2)
    measured = MeasuredOptimizer(optimizer or RandomSearch(), np.random.default_rng(optimizer_seed))
    result = problem.run(measured, np.random.default_rng(noise_seed))
    result.metrics.update(measured.metrics())
    return result
