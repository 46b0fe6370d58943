"""The compiled step evaluation is numpy's objectives bit for bit, whatever the batch, integrator or horizon."""

import numpy as np
import pytest

from problems.bearing_only.step_problem import StepProblem
from tests.bearing_only.test_step_problem import DEG, STATES, settings


@pytest.mark.parametrize("integrator", ["exact", "euler"])
@pytest.mark.parametrize("horizon", [1, 50])
@pytest.mark.parametrize("fixed_delta", [None, 0.05])
def test_compiled_evaluation_is_numpys_bit_for_bit(integrator, horizon, fixed_delta):
    s = settings(integrator=integrator, horizon=horizon, fixed_delta=fixed_delta)
    rng = np.random.default_rng(1)
    n = 300
    X = np.column_stack([rng.uniform(5, 30, n), rng.uniform(-15 * DEG, 15 * DEG, n), rng.uniform(0.01, 0.2, n)])
    X[:5, 1] = 0.0  # the straight line, where the chord's sin(u)/u is replaced by its limit
    X = X[:, : s.n_var]
    for x, y, theta in STATES:
        problem = StepProblem(s, x, y, theta, 470.0, 530.0)
        F, G = problem.evaluate(X)
        F_ref, G_ref = problem.evaluate_numpy(X)
        assert np.array_equal(F, F_ref) and np.array_equal(G, G_ref)
        # one row at a time, as SQP asks, and a non-contiguous view give the same rows
        F1, G1 = problem.evaluate(X[7:8])
        assert np.array_equal(F1, F[7:8]) and np.array_equal(G1, G[7:8])
        Fv, _ = problem.evaluate(X[::3])
        assert np.array_equal(Fv, F[::3])
