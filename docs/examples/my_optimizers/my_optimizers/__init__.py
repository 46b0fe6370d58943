"""A minimal third-party optimizer plugin: a (mu + lambda) evolution with Gaussian mutation.

It shows the whole contract: annotated constructor arguments (they become the config schema), validation
that names the key, one ``evaluate`` call per generation, the task's budget spent exactly when it sets one
(``problem.max_evals``), randomness only from ``rng``, a ``Front`` back.
"""

import numpy as np

from harness import Front, MOProblem
from harness.budget import batch_sizes
from harness.checks import require
from harness.indicators.dominance import constrained_nondominated_mask


class MutationSearch:
    def __init__(self, pop_size: int = 50, n_iter: int = 20, sigma: float = 0.1):
        require(pop_size >= 2, "pop_size", f"must be >= 2, got {pop_size}")
        require(n_iter >= 1, "n_iter", f"must be >= 1, got {n_iter}")
        require(sigma > 0, "sigma", f"must be > 0, got {sigma}")
        self.pop_size, self.n_iter, self.sigma = pop_size, n_iter, sigma

    def minimize(self, problem: MOProblem, rng: np.random.Generator) -> Front:
        # generation sizes: n_iter generations of pop_size, or as many as the task's budget pays for
        sizes = batch_sizes(self.pop_size, self.n_iter - 1, problem.max_evals)
        span = problem.xu - problem.xl
        X = problem.xl + rng.random((sizes[0], problem.n_var)) * span
        F, G = problem.evaluate(X)
        for size in sizes[1:]:
            parents = X[rng.integers(len(X), size=size)]
            children = np.clip(parents + rng.normal(0.0, self.sigma, parents.shape) * span, problem.xl, problem.xu)
            Fc, Gc = problem.evaluate(children)
            X, F, G = np.vstack([X, children]), np.vstack([F, Fc]), np.vstack([G, Gc])
            keep = constrained_nondominated_mask(F, G)
            X, F, G = X[keep], F[keep], G[keep]
        return Front(X, F, G)
