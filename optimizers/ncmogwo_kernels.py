"""Compiled (numba) kernel of NCMOGWOA's move; the numpy form it must agree with bit for bit is
``tests/archive_reference.py``. Imported on the optimizer's first call (it loads numba); cached on disk as
:mod:`optimizers.archive_kernels` is (whose docstring says how)."""

from __future__ import annotations

import numpy as np
from numba import njit

from harness.compiled import announce
from optimizers.archive_kernels import clip_value, select_leaders

announce(__file__)


@njit(cache=True)
def gwo_positions(leader_X, cells, log_weight, X, r, a, xl, xu):
    """NCMOGWOA's move: three leaders per wolf and the mean of ``L_k - A_k |C_k L_k - X|``, clipped.

    ``r`` holds, in the order NCMOGWOA draws them: the leader uniforms ``(3, 2, n)``, ``C / 2`` as
    ``(n, 3, d)``, the first leader's ``A`` uniforms ``(n, d)`` and the other two leaders' ``(n, 2)``.
    """
    n, d = X.shape
    u = r[: 6 * n].reshape((3, 2, n))
    leaders = select_leaders(cells, n, 3, log_weight, u)
    offset = 6 * n
    rc = r[offset : offset + 3 * n * d].reshape((n, 3, d))
    offset += 3 * n * d
    ra1 = r[offset : offset + n * d].reshape((n, d))
    offset += n * d
    ra2 = r[offset : offset + 2 * n].reshape((n, 2))
    out = np.empty((n, d))
    two_a = 2.0 * a
    for i in range(n):
        for j in range(d):
            total = 0.0
            for k in range(3):
                leader = leader_X[leaders[i, k], j]
                A = two_a * (ra1[i, j] if k == 0 else ra2[i, k - 1]) - a
                term = leader - A * np.abs(2.0 * rc[i, k, j] * leader - X[i, j])
                total = term if k == 0 else total + term
            out[i, j] = clip_value(total / 3, xl[j], xu[j])
    return out
