"""The compiled step evaluation is numpy's objectives bit for bit, whatever the batch, integrator or horizon.

Bit for bit where numpy's float64 sin, cos, arctan2 and hypot are the C library's, as on every x86-64 CPU with
AVX2 once harness has pinned numpy's kernels (harness.running.numerics; the kernel calls the C library's); where
numpy runs SIMD versions of its own (its AVX-512 ones, unpinned) they may differ in the last bits, and the two
forms are then held to a few ulps.
"""

import ctypes
import ctypes.util
import functools

import numpy as np
import pytest

from problems.bearing_only.step_problem import StepProblem
from tests.bearing_only.test_step_problem import DEG, STATES, settings


@functools.cache
def numpy_is_libm() -> bool:
    """Whether numpy's float64 sin, cos, arctan2 and hypot give the C library's results on this machine
    (called through ctypes: Python's own ``math.hypot`` is not the C library's)."""
    libm = ctypes.CDLL(ctypes.util.find_library("m"))
    for name in ("sin", "cos", "atan2", "hypot"):
        getattr(libm, name).restype = ctypes.c_double
        getattr(libm, name).argtypes = [ctypes.c_double] * (2 if name in ("atan2", "hypot") else 1)
    a = np.random.default_rng(0).normal(size=2000) * 3
    return (
        np.array_equal(np.sin(a), [libm.sin(v) for v in a]) and np.array_equal(np.cos(a), [libm.cos(v) for v in a])
        and np.array_equal(np.arctan2(a, 1.5), [libm.atan2(v, 1.5) for v in a])
        and np.array_equal(np.hypot(a, 1.5), [libm.hypot(v, 1.5) for v in a])
    )


def assert_same(a, b):
    if numpy_is_libm():
        assert np.array_equal(a, b)
    else:
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-12)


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
        assert_same(F, F_ref)
        assert_same(G, G_ref)
        # one row at a time, as SQP asks, and a non-contiguous view give the same rows
        F1, G1 = problem.evaluate(X[7:8])
        assert np.array_equal(F1, F[7:8]) and np.array_equal(G1, G[7:8])
        Fv, _ = problem.evaluate(X[::3])
        assert np.array_equal(Fv, F[::3])
