"""The one non-dominated filter: the two-objective sort path agrees with moocore on every input."""

from __future__ import annotations

import moocore
import numpy as np
import pytest

from harness.indicators.dominance import constrained_nondominated_mask, nondominated_mask


@pytest.mark.parametrize("keep_duplicates", [False, True])
def test_two_objective_sort_agrees_with_moocore(keep_duplicates):
    rng = np.random.default_rng(0)
    for trial in range(300):
        n = int(rng.integers(1, 40))
        # few distinct values, so that ties, equal rows and infinities are common
        F = rng.integers(0, 6, size=(n, 2)).astype(float)
        F[rng.random(F.shape) < 0.05] = np.inf
        expected = moocore.is_nondominated(F, keep_weakly=keep_duplicates)
        np.testing.assert_array_equal(nondominated_mask(F, keep_duplicates), expected, err_msg=f"trial {trial}: {F}")


def test_more_objectives_and_empty_input():
    F = np.array([[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 3.0, 3.0], [2.0, 3.0, 4.0]])
    np.testing.assert_array_equal(nondominated_mask(F), [True, False, True, False])
    np.testing.assert_array_equal(nondominated_mask(F, keep_duplicates=True), [True, True, True, False])
    assert nondominated_mask(np.zeros((0, 2))).shape == (0,)


def test_constrained_mask_prefers_feasible_then_least_violation():
    F = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.5]])
    G = np.array([[1.0], [0.0], [0.0]])
    np.testing.assert_array_equal(constrained_nondominated_mask(F, G), [False, True, True])
    np.testing.assert_array_equal(constrained_nondominated_mask(F, G + 1.0), [False, True, False])
