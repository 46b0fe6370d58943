"""check_optimizer rejects plugins that break the contract, with a message naming the check."""

from __future__ import annotations

import numpy as np
import pytest

from harness import Front
from harness.testing import check_optimizer
from optimizers.nsga2 import NSGA2


class Wrapping:
    """Delegates to NSGA-II and then breaks the answer in one way."""

    def __init__(self, breakage):
        self.inner = NSGA2(pop_size=40, n_iter=25)
        self.breakage = breakage
        self.calls = 0

    def minimize(self, problem, rng):
        self.calls += 1
        front = self.inner.minimize(problem, rng)
        return self.breakage(self, front, problem, rng)


def nan_objectives(self, front, problem, rng):
    F = front.F.copy()
    F[0, 0] = np.nan
    return Front(front.X, F, front.G)


def wrong_shape(self, front, problem, rng):
    return Front(front.X, front.F[:, :1], front.G)


def outside_bounds(self, front, problem, rng):
    X = front.X.copy()
    X[0] = problem.xu + 1.0
    return Front(X, *problem.evaluate(X))


def made_up_objectives(self, front, problem, rng):
    return Front(front.X, front.F - 1.0, front.G)


def dominated_members(self, front, problem, rng):
    X = np.vstack([front.X, problem.xu])
    return Front(X, *problem.evaluate(X))


def unseeded(self, front, problem, rng):
    return self.inner.minimize(problem, np.random.default_rng())


def ignores_seed(self, front, problem, rng):
    return self.inner.minimize(problem, np.random.default_rng(0))


def stateful(self, front, problem, rng):
    return self.inner.minimize(problem, np.random.default_rng([self.calls, int(rng.integers(1000))]))


def no_effort(self, front, problem, rng):
    X = problem.xl + rng.random((3, problem.n_var)) * (problem.xu - problem.xl)
    F, G = problem.evaluate(X)
    from harness.dominance import constrained_nondominated_mask

    keep = constrained_nondominated_mask(F, G)
    return Front(X[keep], F[keep], G[keep])


@pytest.mark.parametrize(
    "breakage, check",
    [
        (nan_objectives, "[front]"),
        (wrong_shape, "[front]"),
        (outside_bounds, "[front]"),
        (made_up_objectives, "[front]"),
        (dominated_members, "[front]"),
        (unseeded, "[determinism]"),
        (ignores_seed, "[determinism]"),
        (stateful, "[determinism]"),
        (no_effort, "[quality]"),
    ],
)
def test_broken_plugins_are_caught(breakage, check):
    with pytest.raises(AssertionError) as err:
        check_optimizer(Wrapping(breakage))
    assert str(err.value).startswith(check)
