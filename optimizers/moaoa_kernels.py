"""Compiled (numba) kernel of MOAOA's move; the numpy form it must agree with bit for bit is
``tests/archive_reference.py``. Imported on the optimizer's first call (it loads numba); cached on disk as
:mod:`optimizers.archive_kernels` is (whose docstring says how)."""

from __future__ import annotations

import numpy as np
from numba import njit

from harness.compiled import announce
from optimizers.archive_kernels import clip_value, select_leaders

announce(__file__)


@njit(cache=True)
def aoa_positions(leader_X, cells, log_weight, n, r, mop, moa, span, eps, xl, xu):
    """MOAOA's move of ``n`` solutions, each around one leader; ``r`` holds the leader uniforms ``(1, 2, n)``
    and then ``r1, r2, r3`` as ``(3, n, d)``."""
    d = leader_X.shape[1]
    leaders = select_leaders(cells, n, 1, log_weight, r[: 2 * n].reshape((1, 2, n)))
    rs = r[2 * n :].reshape((3, n, d))
    out = np.empty((n, d))
    for i in range(n):
        for j in range(d):
            L = leader_X[leaders[i, 0], j]
            if rs[0, i, j] < moa:
                value = L / (mop + eps) * span[j] if rs[1, i, j] > 0.5 else L * mop * span[j]
            else:
                value = L - mop * span[j] if rs[2, i, j] > 0.5 else L + mop * span[j]
            out[i, j] = clip_value(value, xl[j], xu[j])
    return out
