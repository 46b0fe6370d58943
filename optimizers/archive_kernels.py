"""Compiled (numba) kernels of the archive machinery the three archive optimizers share.

:mod:`optimizers.archive` and the optimizers import this module on first use (it imports numba, about half a
second), so importing an optimizer stays cheap. Every kernel is compiled once and cached on disk
(``cache=True``: ``__pycache__`` beside this file, or numba's user cache directory when that is not
writable); later processes, joblib workers included, load the machine code. Numba keys a kernel's cache by
its own file only: after editing :mod:`harness.indicators.dominance_kernels`, touch this file (or clear
``optimizers/__pycache__``) so that the kernels calling it recompile.

The algorithms and their readings are documented in :mod:`optimizers.archive`; the numpy form each kernel
must agree with is ``tests/archive_reference.py``. The arithmetic follows the numpy form operation by
operation (same order, same rounding), and every random number is drawn by the caller from its
``numpy.random.Generator`` and passed in, so a kernel gives the numpy form's result bit for bit.

Layouts: a *record* is one row of ``[X | Fc | F | G]`` (decision vector, the objectives the archive compares,
the problem's objectives and constraints), or ``[X | F | G | v]`` for MOPSO's repository (``v`` the total
violation); the kernels take the column counts. ``given`` is an archive mask the caller computed (for more
than two objectives, or NaN objectives, where :func:`harness.indicators.dominance.nondominated_mask` goes to moocore),
or an empty array: the kernel then filters with the compiled two-objective filter, a route the caller chose
before the call (:func:`optimizers.archive.compiled_filter_applies`). Each optimizer's moves are compiled beside
it (:mod:`optimizers.ncmogwo_kernels`, :mod:`optimizers.mopso_kernels`, :mod:`optimizers.moaoa_kernels`) and
build on the shared pieces here (leaders, clipping, dominance, grids).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from harness.compiled import announce
from harness.indicators.dominance_kernels import (
    count_at_or_below, has_nan, lexicographic_order, stable_order, two_objective_mask,
)

announce(__file__)


# ---------------------------------------------------------------------------------------------- filters
@njit(cache=True)
def unique_rows_mask(X):
    """First occurrence of each distinct row of ``X`` (``==`` on every column: ``-0.0`` equals ``0.0``, a row
    with NaN is never a repeat), by open addressing on the rows' bits: no sort."""
    n, d = X.shape
    keep = np.ones(n, dtype=np.bool_)
    if n < 2:
        return keep
    values = np.empty(n * d)
    for i in range(n):
        for c in range(d):
            values[i * d + c] = X[i, c] + 0.0  # -0.0 + 0.0 is 0.0: equal values, equal bits
    bits = values.view(np.uint64)
    size = 1
    while size < 2 * n:
        size *= 2
    slots = np.full(size, -1, dtype=np.int64)
    for i in range(n):
        h = np.uint64(14695981039346656037)
        for c in range(d):
            h = (h ^ bits[i * d + c]) * np.uint64(1099511628211)
        slot = np.int64((h ^ (h >> np.uint64(29))) & np.uint64(size - 1))
        while slots[slot] >= 0:
            j = slots[slot]
            same = True
            for c in range(d):
                if X[i, c] != X[j, c]:
                    same = False
                    break
            if same:
                keep[i] = False
                break
            slot = (slot + 1) & (size - 1)
        if keep[i]:
            slots[slot] = i
    return keep


@njit(cache=True)
def distinct_among(X, nondominated):
    """``nondominated`` without the repeats of an earlier kept row of ``X``."""
    idx = np.flatnonzero(nondominated)
    keep = unique_rows_mask(X[idx])
    mask = nondominated.copy()
    for p in range(idx.size):
        if not keep[p]:
            mask[idx[p]] = False
    return mask


@njit(cache=True)
def two_objective_archive_mask(X, F):
    """Weakly non-dominated rows of ``F (n, 2)`` (ties kept), distinct in ``X``. The caller has chosen this
    route (:func:`optimizers.archive.compiled_filter_applies`): two objectives, no NaN."""
    return distinct_among(X, two_objective_mask(F, True))


@njit(cache=True)
def two_objective_route(old, F, v, penalty, penalized):
    """Whether the compiled two-objective filter applies to an archive merge, decided before it: the members'
    compared objectives ``old`` and the newcomers' (``F + penalty * v`` where ``penalized``, else ``F``) have two
    columns and no NaN (:func:`optimizers.archive.compiled_filter_applies` in one compiled pass)."""
    if F.shape[1] != 2 or old.shape[1] != 2 or has_nan(old):
        return False
    for i in range(F.shape[0]):
        rho = penalty * v[i]
        for j in range(2):
            value = F[i, j] + rho if penalized else F[i, j]
            if value != value:
                return False
    return True


@njit(cache=True)
def feasibility_candidates(v):
    """Rows an archive under the feasibility rule is chosen from: the feasible ones if any, else the
    least-violating ones."""
    best = 0.0
    any_feasible = False
    for i in range(v.size):
        if v[i] <= 0:
            any_feasible = True
            break
    if not any_feasible:
        best = v.min()
    return np.flatnonzero(v <= best)


@njit(cache=True)
def two_objective_constrained_archive_mask(X, F, v):
    """:func:`two_objective_archive_mask` among :func:`feasibility_candidates` (the same route's condition)."""
    n = v.size
    candidates = feasibility_candidates(v)
    if candidates.size == n:
        return two_objective_archive_mask(X, F)
    mask = np.zeros(n, dtype=np.bool_)
    sub = two_objective_archive_mask(X[candidates], F[candidates])
    for p in range(candidates.size):
        if sub[p]:
            mask[candidates[p]] = True
    return mask


# ---------------------------------------------------------------------------------------------- dominance
@njit(cache=True, inline="always")
def _dominates_row(A, i, B, j) -> bool:
    weakly, strictly = True, False
    for c in range(A.shape[1]):
        if A[i, c] > B[j, c]:
            weakly = False
            break
        if A[i, c] < B[j, c]:
            strictly = True
    return weakly and strictly


@njit(cache=True, inline="always")
def constrained_dominates_row(Fa, va, i, Fb, vb, j) -> bool:
    feasible_a, feasible_b = va[i] <= 0, vb[j] <= 0
    if feasible_a and feasible_b:
        return _dominates_row(Fa, i, Fb, j)
    if feasible_a != feasible_b:
        return feasible_a
    return va[i] < vb[j]


@njit(cache=True)
def dominates(Fa, Fb):
    out = np.empty(Fa.shape[0], dtype=np.bool_)
    for i in range(Fa.shape[0]):
        out[i] = _dominates_row(Fa, i, Fb, i)
    return out


@njit(cache=True)
def constrained_dominates(Fa, va, Fb, vb):
    out = np.empty(Fa.shape[0], dtype=np.bool_)
    for i in range(Fa.shape[0]):
        out[i] = constrained_dominates_row(Fa, va, i, Fb, vb, i)
    return out


# ---------------------------------------------------------------------------------------------- grid
@njit(cache=True)
def grid_edges(F, steps, alpha):
    """Per objective, ``len(steps)`` edges from ``min - alpha w`` to ``max + alpha w`` (``w`` the range)."""
    n, m = F.shape
    edges = np.empty((m, steps.size))
    for j in range(m):
        low, high = F[0, j], F[0, j]
        for i in range(1, n):
            low = min(low, F[i, j])
            high = max(high, F[i, j])
        inflation = alpha * (high - low)
        origin, span = low - inflation, (high - low) + 2 * inflation
        for e in range(steps.size):
            edges[j, e] = origin + span * steps[e]
    return edges


@njit(cache=True)
def subindex(F, edges):
    """Per-objective cell index ``(n, n_obj)``: the number of edges at or below the value."""
    out = np.empty(F.shape, dtype=np.int64)
    for i in range(F.shape[0]):
        for j in range(F.shape[1]):
            out[i, j] = count_at_or_below(edges[j], F[i, j])
    return out


@njit(cache=True)
def cell_labels(F, edges):
    """One label per point for its hypercube: mixed-radix (objective 0 the lowest digit) while that fits in
    int64, else the rank of its sub-index row among the distinct rows (as ``numpy.unique(axis=0)``)."""
    n, m = F.shape
    n_cells = edges.shape[1] + 1
    labels = np.empty(n, dtype=np.int64)
    if m * np.log2(n_cells) < 62:
        for i in range(n):
            label, place = 0, 1
            for j in range(m):
                label += place * count_at_or_below(edges[j], F[i, j])
                place *= n_cells
            labels[i] = label
        return labels
    sub = subindex(F, edges)
    order = lexicographic_order(sub)
    rank = 0
    for p in range(n):
        i = order[p]
        if p > 0:
            j = order[p - 1]
            for c in range(m):
                if sub[i, c] != sub[j, c]:
                    rank += 1
                    break
        labels[i] = rank
    return labels


# ---------------------------------------------------------------------------------------------- cells
@njit(cache=True)
def _by_cell(cells):
    """A stable order of the members by cell label: a counting sort when the labels span a small range (the
    usual grid: at most a few thousand cells), else a merge sort."""
    n = cells.size
    low, high = cells.min(), cells.max()
    if high - low > 4 * n + 4096:
        return stable_order(cells.reshape((1, n)))
    first = np.zeros(high - low + 2, dtype=np.int64)
    for i in range(n):
        first[cells[i] - low + 1] += 1
    for c in range(1, first.size):
        first[c] += first[c - 1]
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        slot = cells[i] - low
        order[first[slot]] = i
        first[slot] += 1
    return order


@njit(cache=True)
def _grouped(cells):
    """Members grouped by cell (cells in label order, members in archive order): ``(order, start, counts)``
    with ``counts`` one longer (0, for "past the last cell")."""
    n = cells.size
    order = _by_cell(cells)
    start = np.empty(n, dtype=np.int64)
    n_cells = 0
    for p in range(n):
        if p == 0 or cells[order[p]] != cells[order[p - 1]]:
            start[n_cells] = p
            n_cells += 1
    counts = np.zeros(n_cells + 1, dtype=np.int64)
    for c in range(n_cells - 1):
        counts[c] = start[c + 1] - start[c]
    counts[n_cells - 1] = n - start[n_cells - 1]
    return order, start[:n_cells], counts


@njit(cache=True)
def _relative_weights(log_weight, counts, n_cells):
    """``f(n) / max f`` for ``n = 0 .. max count`` (the largest over the occupied cells is 1), from the
    weights' logarithms: no count or pressure can overflow it, and some cell always has weight 1."""
    top = 0
    reference = -np.inf
    for c in range(n_cells):
        top = max(top, counts[c])
        reference = max(reference, log_weight[counts[c]])
    table = np.empty(top + 1)
    for k in range(top + 1):
        table[k] = np.exp(log_weight[k] - reference)
    return table


@njit(cache=True)
def select_leaders(cells, n_draws, n_leaders, log_weight, u):
    """Leaders ``(n_draws, n_leaders)`` (archive indices) by roulette over cells with the uniforms
    ``u (n_leaders, 2, n_draws)``; see :func:`optimizers.archive.select_leaders`."""
    n_members = cells.size
    order, start, counts = _grouped(cells)
    n_cells = start.size
    table = _relative_weights(log_weight, counts, n_cells)
    cumulative = np.empty(n_cells)
    running = 0.0
    last = 0
    for c in range(n_cells):
        w = table[counts[c]]
        running += w
        cumulative[c] = running
        if w > 0:
            last = c
    total = cumulative[n_cells - 1]
    leaders = np.empty((n_draws, n_leaders), dtype=np.int64)
    positions = np.empty(n_leaders, dtype=np.int64)  # this searcher's earlier leaders, grouped positions
    leader_cells = np.empty(n_leaders, dtype=np.int64)
    excluded = np.empty(n_leaders, dtype=np.int64)  # ... in ascending order, and their cells
    excluded_cells = np.empty(n_leaders, dtype=np.int64)
    lost = np.empty(n_leaders)
    own = np.empty(n_cells, dtype=np.int64)
    for s in range(n_draws):
        for k in range(n_leaders):
            u_cell, u_member = u[k, 0, s], u[k, 1, s]
            if k == 0 or n_members <= k:
                cell = min(count_at_or_below(cumulative, u_cell * total), last)
                chosen = start[cell] + np.int64(u_member * counts[cell])
            else:
                # the earlier leaders in ascending grouped order (so their cells ascend too)
                for i in range(k):
                    excluded[i], excluded_cells[i] = positions[i], leader_cells[i]
                for i in range(1, k):
                    p, c = excluded[i], excluded_cells[i]
                    j = i - 1
                    while j >= 0 and excluded[j] > p:
                        excluded[j + 1], excluded_cells[j + 1] = excluded[j], excluded_cells[j]
                        j -= 1
                    excluded[j + 1], excluded_cells[j + 1] = p, c
                # the weight each excluded member takes off its cell, one member at a time in that order
                lost_sum = 0.0
                for i in range(k):
                    left = counts[excluded_cells[i]]
                    for j in range(i):
                        if excluded_cells[j] == excluded_cells[i]:
                            left -= 1
                    lost[i] = table[left] - table[left - 1]
                    lost_sum += lost[i]
                target = u_cell * (total - lost_sum)
                # the search of the numpy form, "first cell above the target; past an excluded cell, raise the
                # target by its loss and search again from that cell on", decided without searching: the first
                # cell above a target is at or past cell c exactly when the cumulative weight before c is at
                # most the target; then one search for the final target
                bound = 0
                for i in range(k):
                    c = excluded_cells[i]
                    if bound >= c or c == 0 or cumulative[c - 1] <= target:
                        target += lost[i]
                        bound = c
                cell = max(count_at_or_below(cumulative, target), bound)
                available = counts[cell]
                for i in range(k):
                    if cell == excluded_cells[i]:
                        available -= 1
                if available <= 0:
                    # rounding landed on an emptied cell or past the end: this searcher's own wheel
                    for c in range(n_cells):
                        own[c] = counts[c]
                    for i in range(k):
                        own[excluded_cells[i]] -= 1
                    running, own_last = 0.0, 0
                    for c in range(n_cells):
                        running += table[own[c]]
                        if table[own[c]] > 0:
                            own_last = c
                    own_target = u_cell * running
                    cell, running = 0, 0.0
                    for c in range(n_cells):
                        running += table[own[c]]
                        if running <= own_target:
                            cell = c + 1
                    if cell >= n_cells:
                        cell = own_last
                    available = own[cell]
                chosen = start[cell] + np.int64(u_member * available)
                # skip over the excluded members of the chosen cell, in ascending grouped order
                for i in range(k):
                    if cell == excluded_cells[i] and chosen >= excluded[i]:
                        chosen += 1
            positions[k], leader_cells[k] = chosen, cell
            leaders[s, k] = order[chosen]
    return leaders


@njit(cache=True)
def deletion_mask(cells, n_delete, log_time_per_unit, threshold):
    """Members kept after deleting ``n_delete`` by the competing cell clocks, with one ``Exp(1)``
    ``threshold`` per member; see :func:`optimizers.archive.deletion_mask`.

    ``log_time_per_unit[m] = log(m / f(m))``: a member's clock needs ``m / f(m)`` per unit of its threshold
    while ``m`` members are left in its cell, and its firing time is the running sum of
    ``spacing * m / f(m)`` over the members of its cell up to it. The sums are taken in floats relative to
    the largest rate present when the rates present span less than ``e^600``; otherwise (exponential
    weights at large populations: clocks ``e^800`` apart at population 400) as logarithms, so that no time
    overflows or ties at infinity.
    """
    n = cells.size
    keep = np.ones(n, dtype=np.bool_)
    if n_delete <= 0:
        return keep
    if n_delete >= n:
        keep[:] = False
        return keep
    order = _by_cell(cells)
    top = 1
    p = 0
    while p < n:  # cell by cell: the members in the order they leave (few per cell: insertion sort)
        q = p + 1
        while q < n and cells[order[q]] == cells[order[p]]:
            item = order[q]
            b = q - 1
            while b >= p and threshold[order[b]] > threshold[item]:
                order[b + 1] = order[b]
                b -= 1
            order[b + 1] = item
            q += 1
        top = max(top, q - p)
        p = q
    low, high = np.inf, -np.inf
    for m in range(1, top + 1):
        low = min(low, log_time_per_unit[m])
        high = max(high, log_time_per_unit[m])
    linear = high - low < 600.0
    if linear:
        time_per_unit = np.empty(top + 1)
        for m in range(1, top + 1):
            time_per_unit[m] = np.exp(log_time_per_unit[m] - high)
    times = np.empty(n)
    p = 0
    while p < n:
        q = p + 1
        while q < n and cells[order[q]] == cells[order[p]]:
            q += 1
        count = q - p
        previous, running = 0.0, 0.0 if linear else -np.inf
        for depth in range(count):
            i = order[p + depth]
            spacing = threshold[i] - previous
            previous = threshold[i]
            if linear:
                running += spacing * time_per_unit[count - depth]
            else:  # running = log(exp(running) + spacing * exp(log time per unit))
                term = np.log(spacing) + log_time_per_unit[count - depth]
                if running == -np.inf:
                    running = term
                elif term > running:
                    running = term + np.log1p(np.exp(running - term))
                else:
                    running = running + np.log1p(np.exp(term - running))
            times[i] = running
        p = q
    last = np.partition(times, n_delete - 1)[n_delete - 1]  # the n_delete-th firing
    gone = 0
    for i in range(n):
        if times[i] < last:
            keep[i] = False
            gone += 1
    for i in range(n):  # the n_delete-th firing itself (ties, of probability 0, in index order)
        if gone < n_delete and times[i] == last:
            keep[i] = False
            gone += 1
    return keep


# ---------------------------------------------------------------------------------------------- archives
@njit(cache=True)
def grid_archive_merge(data, X, F, G, v, penalty, edges, given):
    """MOGWO's update before trimming: archive + newcomers (their compared objectives ``F + penalty * v``,
    ``v`` the total violation, or ``F`` itself without constraints), the archive mask (``given``, or
    the compiled two-objective filter's where the caller chose that route), the kept records and their cells
    on the current grid."""
    d, m, q = X.shape[1], F.shape[1], G.shape[1]
    n_old, n_new = data.shape[0], X.shape[0]
    records = np.empty((n_old + n_new, d + 2 * m + q))
    records[:n_old] = data
    records[n_old:, :d] = X
    for i in range(n_new):
        rho = penalty * v[i]
        for j in range(m):
            records[n_old + i, d + j] = F[i, j] + rho if q else F[i, j]
    records[n_old:, d + m : d + 2 * m] = F
    records[n_old:, d + 2 * m :] = G
    if given.size == records.shape[0]:
        mask = given
    else:
        mask = two_objective_archive_mask(records[:, :d], np.ascontiguousarray(records[:, d : d + m]))
    kept = records[mask]
    if edges.shape[0] == 0:  # no grid yet (the archive's start builds it on the kept members)
        return kept, np.zeros(0, dtype=np.int64)
    return kept, cell_labels(kept[:, d : d + m], edges)


@njit(cache=True)
def trim(records, cells, n_delete, log_time_per_unit, threshold, steps, alpha, first, stop):
    """The records (and their cells) left after :func:`deletion_mask`, and a grid rebuilt on their columns
    ``first:stop`` (``len(steps)`` edges per objective; none if ``steps`` is empty)."""
    keep = deletion_mask(cells, n_delete, log_time_per_unit, threshold)
    kept = records[keep]
    if steps.size:
        edges = grid_edges(np.ascontiguousarray(kept[:, first:stop]), steps, alpha)
    else:
        edges = np.empty((0, 0))
    return kept, cells[keep], edges


# ---------------------------------------------------------------------------------------------- moves
@njit(cache=True, inline="always")
def clip_value(value, low, high):
    """``numpy.clip`` of one value (NaN stays NaN): the moves of the three optimizers clip with it."""
    if value != value:
        return value
    value = value if value > low else low
    return value if value < high else high
