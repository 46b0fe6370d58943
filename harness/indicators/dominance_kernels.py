"""Compiled (numba) kernels behind :mod:`harness.indicators.dominance`: a stable lexicographic order of rows and the
exact two-objective non-dominated filter.

This module imports numba, which costs about half a second: :mod:`harness.indicators.dominance` imports it on the first
filter call, never at import. Compiled code is cached on disk (``cache=True``, in ``__pycache__`` beside this
file, or numba's user cache directory when that is not writable), so the compile cost is paid once per
install; every later process, joblib workers included, loads the cached machine code. Numba's cache of a
kernel is keyed by its own file only: after editing this module, also touch the modules whose compiled code
calls these (the optimizers' archive kernels), or clear their ``__pycache__``, so that they recompile.

The kernels are also called from other compiled code (the optimizers' archive kernels), which is why they
take and return plain arrays and flags, not Python objects.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from harness.compiled import announce

announce(__file__)


@njit(cache=True, inline="always")
def count_at_or_below(values, value) -> int:
    """``searchsorted(values, value, side="right")`` of a sorted 1-D array: how many entries are at most
    ``value`` (the one binary search of the compiled kernels: grid cells, roulette wheels, front stairs)."""
    lo, hi = 0, values.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if values[mid] <= value:
            lo = mid + 1
        else:
            hi = mid
    return lo


_NAN_KEY = np.iinfo(np.int64).max
_MAGNITUDE_BITS = np.int64(0x7FFFFFFFFFFFFFFF)


@njit(cache=True)
def _sort_keys(A):
    """``(m, n)`` int64 keys whose order is the floats' order: ``-0.0`` as ``0.0``, NaN after ``+inf`` (all
    NaN equal), as ``numpy.lexsort`` orders them."""
    n, m = A.shape
    values = np.empty(m * n)
    for i in range(n):
        for c in range(m):
            values[c * n + i] = A[i, c] + 0.0  # -0.0 + 0.0 is 0.0
    keys = values.view(np.int64).reshape((m, n))
    for c in range(m):
        for i in range(n):
            if values[c * n + i] != values[c * n + i]:
                keys[c, i] = _NAN_KEY
            elif keys[c, i] < 0:  # a negative float: larger magnitudes are smaller numbers
                keys[c, i] ^= _MAGNITUDE_BITS
    return keys


@njit(cache=True, inline="always")
def _before(keys, a, b) -> bool:
    m = keys.shape[0]
    c = 0
    while c < m - 1 and keys[c, a] == keys[c, b]:
        c += 1
    return keys[c, a] < keys[c, b]


@njit(cache=True)
def lexicographic_order(A):
    """Stable order of the rows of ``A (n, m)`` by column 0, then 1, ...: ``numpy.lexsort(A.T[::-1])``."""
    return stable_order(_sort_keys(A))


@njit(cache=True)
def stable_order(keys):
    """Stable order of the columns of the int64 ``keys (m, n)`` by row 0, then 1, ...: insertion sort on runs
    of 16, then bottom-up merges; equal keys keep their original order."""
    n = keys.shape[1]
    order = np.arange(n)
    run = 16
    for lo in range(0, n, run):
        hi = min(lo + run, n)
        for i in range(lo + 1, hi):
            item = order[i]
            j = i - 1
            while j >= lo and _before(keys, item, order[j]):
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = item
    source, target = order, np.empty(n, dtype=np.int64)
    width = run
    while width < n:
        for lo in range(0, n, 2 * width):
            mid, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j, k = lo, mid, lo
            while i < mid and j < hi:
                if _before(keys, source[j], source[i]):
                    target[k] = source[j]
                    j += 1
                else:
                    target[k] = source[i]
                    i += 1
                k += 1
            while i < mid:
                target[k] = source[i]
                i += 1
                k += 1
            while j < hi:
                target[k] = source[j]
                j += 1
                k += 1
        source, target = target, source
        width *= 2
    return source


@njit(cache=True)
def has_nan(F) -> bool:
    for i in range(F.shape[0]):
        for j in range(F.shape[1]):
            if F[i, j] != F[i, j]:
                return True
    return False


@njit(cache=True)
def two_objective_mask(F, keep_duplicates):
    """Rows of ``F (n, 2)`` (no NaN) that no other row dominates; of identical rows all with
    ``keep_duplicates``, else the first.

    In ``(f1, f2)`` order a row is dominated iff an earlier row has ``f2`` at most its own, unless that
    row is identical to it; a copy of a row is dominated exactly when the first of its run is.
    """
    n = F.shape[0]
    order = lexicographic_order(F)
    mask = np.empty(n, dtype=np.bool_)
    best = np.inf  # smallest f2 of the rows before
    run_dominated = False
    previous = -1
    for p in range(n):
        i = order[p]
        if p > 0 and F[i, 0] == F[previous, 0] and F[i, 1] == F[previous, 1]:
            dominated = run_dominated or not keep_duplicates
        else:
            dominated = p > 0 and best <= F[i, 1]
            run_dominated = dominated
        mask[i] = not dominated
        if F[i, 1] < best:
            best = F[i, 1]
        previous = i
    return mask
