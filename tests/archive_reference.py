"""The numpy reference of the compiled archive machinery (:mod:`optimizers.archive_kernels`) and of the three
archive optimizers, for the equivalence tests only (tests/test_archive_kernels.py).

This is the array form the kernels replaced, one operator a function, kept as the definition the compiled
code must agree with: the same masks, and given the same random numbers the same selections and the same
fronts, bit for bit. The optimizers here draw their random numbers the way their per-iteration prose does
(one call per quantity), the compiled ones in fewer calls of the same stream; the tests check that both
give the same result. Weights come from the shared tables of :mod:`optimizers.archive`
(:func:`~optimizers.archive.log_weights`, :func:`~optimizers.archive.log_time_per_unit`), which are numpy.
"""

from __future__ import annotations

import math

import numpy as np

from harness.api import Front, violation
from harness.indicators.dominance import nondominated_mask
from optimizers.archive import (
    exp_weight,
    grid_steps,
    inverse_power_weight,
    log_time_per_unit,
    log_weights,
    penalized,
    power_weight,
)


# ---------------------------------------------------------------------------------------------- filters
def two_objective_mask(F: np.ndarray, keep_duplicates: bool) -> np.ndarray:
    """Rows of ``F (n, 2)`` that no other row dominates, by an exact sort (the form before compilation)."""
    n = len(F)
    f1, f2 = F[:, 0], F[:, 1]
    order = np.lexsort((f2, f1))
    s1, s2 = f1.take(order), f2.take(order)
    dominated = np.empty(n, dtype=bool)
    dominated[0] = False
    np.less_equal(np.minimum.accumulate(s2)[:-1], s2[1:], out=dominated[1:])
    copy = (s1[1:] == s1[:-1]) & (s2[1:] == s2[:-1])
    if copy.any():
        first = np.arange(n)
        first[1:][copy] = 0
        np.maximum.accumulate(first, out=first)
        dominated = dominated.take(first)
        if not keep_duplicates:
            dominated[1:] |= copy
    mask = np.empty(n, dtype=bool)
    mask[order] = ~dominated
    return mask


def unique_rows_mask(X: np.ndarray) -> np.ndarray:
    """First occurrence of each distinct row of ``X``."""
    keep = np.ones(len(X), dtype=bool)
    if len(X) < 2:
        return keep
    order = np.lexsort(X.T[::-1])
    ordered = X[order]
    repeat = np.all(ordered[1:] == ordered[:-1], axis=1)
    keep[order[1:][repeat]] = False
    return keep


def archive_mask(X: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Weakly non-dominated (more than two objectives: moocore, through :mod:`harness.indicators.dominance`), distinct in X."""
    mask = two_objective_mask(F, True) if F.shape[1] == 2 else nondominated_mask(F, keep_duplicates=True)
    idx = mask.nonzero()[0]
    mask[idx[~unique_rows_mask(X[idx])]] = False
    return mask


def constrained_archive_mask(X: np.ndarray, F: np.ndarray, v: np.ndarray) -> np.ndarray:
    feasible = v <= 0
    if feasible.all():
        return archive_mask(X, F)
    candidates = (v <= (0.0 if feasible.any() else v.min())).nonzero()[0]
    mask = np.zeros(len(F), dtype=bool)
    mask[candidates[archive_mask(X[candidates], F[candidates])]] = True
    return mask


def dominates(Fa: np.ndarray, Fb: np.ndarray) -> np.ndarray:
    return np.all(Fa <= Fb, axis=1) & np.any(Fa < Fb, axis=1)


def constrained_dominates(Fa, va, Fb, vb) -> np.ndarray:
    feasible_a, feasible_b = va <= 0, vb <= 0
    return ((feasible_a & feasible_b & dominates(Fa, Fb)) | (feasible_a & ~feasible_b)
            | (~feasible_a & ~feasible_b & (va < vb)))


# ---------------------------------------------------------------------------------------------- grid
def grid_edges(F: np.ndarray, n_edges: int, alpha: float) -> np.ndarray:
    low, high = F.min(axis=0), F.max(axis=0)
    inflation = alpha * (high - low)
    return (low - inflation)[:, None] + ((high - low) + 2 * inflation)[:, None] * grid_steps(n_edges)[None, :]


def subindex(F: np.ndarray, edges: np.ndarray) -> np.ndarray:
    return np.column_stack([edges[j].searchsorted(F[:, j], side="right") for j in range(F.shape[1])])


def cell_labels(F: np.ndarray, edges: np.ndarray) -> np.ndarray:
    sub = subindex(F, edges)
    n_cells = edges.shape[1] + 1
    if F.shape[1] * np.log2(n_cells) < 62:
        return (sub * n_cells ** np.arange(F.shape[1], dtype=np.int64)).sum(axis=1)
    return np.unique(sub, axis=0, return_inverse=True)[1].reshape(-1).astype(np.int64)


# ---------------------------------------------------------------------------------------------- selection
def roulette(weights: np.ndarray, u: np.ndarray) -> np.ndarray:
    """One wheel per row of ``weights (m, K)``: the first index whose cumulative weight exceeds ``u * total``."""
    cumulative = np.cumsum(weights, axis=-1)
    index = (cumulative <= (u * cumulative[:, -1])[:, None]).sum(axis=-1)
    last = weights.shape[-1] - 1 - np.argmax(weights[:, ::-1] > 0, axis=-1)
    return np.where(index >= weights.shape[-1], last, index)


def relative_weights(log_weight: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """``f(n) / max f`` for ``n = 0 .. max count``, the largest over the occupied cells 1 (``math.exp``, the C
    library's, as compiled code calls it)."""
    reference = log_weight[counts].max()
    return np.array([_exp(x - reference) for x in log_weight[: counts.max() + 1]])


def _exp(x: float) -> float:
    """``math.exp``, ``inf`` where it overflows (as in compiled code)."""
    try:
        return math.exp(x)
    except OverflowError:
        return math.inf


def select_leaders(cells: np.ndarray, n_draws: int, n_leaders: int, log_weight: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Leaders ``(n_draws, n_leaders)`` with the uniforms ``u (n_leaders, 2, n_draws)``: per leader a roulette
    over the cells on the shared cumulative weights, the target raised past each excluded member's cell by
    the weight it lost; a search landing on an emptied cell (by rounding) is redone on its own wheel."""
    n_members = len(cells)
    order = cells.argsort(kind="stable")
    ordered = cells[order]
    start = np.flatnonzero(np.r_[True, ordered[1:] != ordered[:-1]])
    counts = np.diff(np.r_[start, n_members])
    counts_or_none = np.r_[counts, 0]
    table = relative_weights(log_weight, counts)
    with np.errstate(invalid="ignore"):  # inf - inf below the lightest cell's count, never used
        lost_at = np.r_[0.0, table[1:] - table[:-1]]
    cell_weights = table[counts]
    cumulative = cell_weights.cumsum()
    total = cumulative[-1]
    last = np.flatnonzero(cell_weights > 0)[-1]
    positions, leader_cells = [], []
    for k in range(n_leaders):
        u_cell, u_member = u[k, 0], u[k, 1]
        if k == 0 or n_members <= k:
            cell = np.minimum(cumulative.searchsorted(u_cell * total, side="right"), last)
            chosen = start[cell] + (u_member * counts[cell]).astype(np.int64)
        else:
            P, C = np.column_stack(positions), np.column_stack(leader_cells)
            rank = P.argsort(axis=1)
            excluded = list(np.take_along_axis(P, rank, axis=1).T)
            excluded_cells = list(np.take_along_axis(C, rank, axis=1).T)
            lost = []
            for i in range(k):
                left = counts[excluded_cells[i]] - sum((excluded_cells[j] == excluded_cells[i]).astype(int) for j in range(i))
                lost.append(lost_at[left])
            target = u_cell * (total - sum(lost))
            cell = cumulative.searchsorted(target, side="right")
            for i in range(k):
                beyond = cell >= excluded_cells[i]
                target = np.where(beyond, target + lost[i], target)
                cell = np.where(beyond, np.maximum(cumulative.searchsorted(target, side="right"), excluded_cells[i]), cell)
            available = counts_or_none[cell] - sum((cell == c).astype(int) for c in excluded_cells)
            redo = np.flatnonzero(available <= 0)
            if redo.size:
                rows = np.arange(redo.size)
                own = np.tile(counts, (redo.size, 1))
                for c in excluded_cells:
                    own[rows, c[redo]] -= 1
                cell[redo] = roulette(table[own], u_cell[redo])
                available[redo] = own[rows, cell[redo]]
            chosen = start[cell] + (u_member * available).astype(np.int64)
            for i in range(k):
                chosen += (cell == excluded_cells[i]) & (chosen >= excluded[i])
        positions.append(chosen)
        leader_cells.append(cell)
    return np.column_stack([order[p] for p in positions])


def deletion_mask(cells: np.ndarray, n_delete: int, log_time: np.ndarray, threshold: np.ndarray) -> np.ndarray:
    """Members kept after the first ``n_delete`` firings of the cell clocks (one threshold per member)."""
    n = len(cells)
    keep = np.ones(n, dtype=bool)
    if n_delete <= 0:
        return keep
    if n_delete >= n:
        return ~keep
    order = np.lexsort((threshold, cells))
    ordered = cells[order]
    start = np.flatnonzero(np.r_[True, ordered[1:] != ordered[:-1]])
    counts = np.diff(np.r_[start, n])
    cell_of = np.cumsum(np.r_[True, ordered[1:] != ordered[:-1]]) - 1
    depth = np.arange(n) - start[cell_of]
    left = counts[cell_of] - depth
    spacing = np.diff(np.r_[0.0, threshold[order]])
    spacing[start] = threshold[order][start]
    present = log_time[1 : counts.max() + 1]
    times = np.empty(n)
    if present.max() - present.min() < 600.0:
        per_unit = np.array([math.exp(x - present.max()) for x in present])
        terms = spacing * per_unit[left - 1]
        for s, c in zip(start, counts):
            times[s : s + c] = np.cumsum(terms[s : s + c])
    else:
        terms = np.array([math.log(s) for s in spacing]) + log_time[left]
        for s, c in zip(start, counts):
            running = -np.inf
            for p in range(s, s + c):
                if running == -np.inf:
                    running = terms[p]
                elif terms[p] > running:
                    running = terms[p] + math.log1p(math.exp(running - terms[p]))
                else:
                    running = running + math.log1p(math.exp(terms[p] - running))
                times[p] = running
    keep[order[np.argsort(times, kind="stable")[:n_delete]]] = False
    return keep


# ---------------------------------------------------------------------------------------------- archive
class GridArchive:
    """MOGWO's archive (see :class:`optimizers.archive.GridArchive`)."""

    def __init__(self, capacity: int, n_grid: int, alpha: float, gamma: float):
        self.capacity, self.n_edges, self.alpha = capacity, n_grid - 1, alpha
        self.delete_weight = power_weight(gamma)

    def _set(self, data, cells):
        d, m = self.sizes
        self.data, self.cells = data, cells
        self.X, self.Fc, self.F, self.G = data[:, :d], data[:, d : d + m], data[:, d + m : d + 2 * m], data[:, d + 2 * m :]

    def start(self, X, Fc, F, G):
        self.sizes = (X.shape[1], Fc.shape[1])
        data = np.concatenate((X, Fc, F, G), axis=1)[archive_mask(X, Fc)]
        d, m = self.sizes
        self.edges = grid_edges(data[:, d : d + m], self.n_edges, self.alpha)
        self._set(data, cell_labels(data[:, d : d + m], self.edges))

    def update(self, X, Fc, F, G, rng):
        d, m = self.sizes
        data = np.concatenate((self.data, np.concatenate((X, Fc, F, G), axis=1)))
        data = data[archive_mask(data[:, :d], data[:, d : d + m])]
        cells = cell_labels(data[:, d : d + m], self.edges)
        if len(data) > self.capacity:
            threshold = rng.standard_exponential(len(data))
            keep = deletion_mask(cells, len(data) - self.capacity, log_time_per_unit(self.delete_weight, len(data)), threshold)
            data, cells = data[keep], cells[keep]
            self.edges = grid_edges(data[:, d : d + m], self.n_edges, self.alpha)
        self._set(data, cells)


def _leaders(archive_cells, n, n_leaders, weight, rng):
    return select_leaders(archive_cells, n, n_leaders, log_weights(weight, len(archive_cells)), rng.random((n_leaders, 2, n)))


# ---------------------------------------------------------------------------------------------- optimizers
def ncmogwo(opt, problem, rng: np.random.Generator) -> Front:
    """NCMOGWOA's loop, one random draw per quantity (``optimizers.ncmogwo.NCMOGWO`` has the readings)."""
    n, d, T = opt.pop_size, problem.n_var, opt.n_iter
    xl, xu = problem.xl, problem.xu
    X = xl + rng.random((n, d)) * (xu - xl)
    F, G = problem.evaluate(X)
    archive = GridArchive(opt.archive_size, opt.n_grid, opt.alpha, opt.gamma)
    archive.start(X, penalized(F, G, opt.penalty), F, G)
    for t in range(1, T + 1):
        a = 2.0 - 2.0 * t / T
        L = archive.X[_leaders(archive.cells, n, 3, inverse_power_weight(opt.beta), rng)]
        C = 2.0 * rng.random((n, 3, d))
        A = np.empty((n, 3, d))
        A[:, 0, :] = 2.0 * a * rng.random((n, d)) - a
        A[:, 1:, :] = 2.0 * a * rng.random((n, 2, 1)) - a
        X = np.clip((L - A * np.abs(C * L - X[:, None, :])).mean(axis=1), xl, xu)
        F, G = problem.evaluate(X)
        archive.update(X, penalized(F, G, opt.penalty), F, G, rng)
    return Front(archive.X.copy(), archive.F.copy(), archive.G.copy())


def moaoa(opt, problem, rng: np.random.Generator) -> Front:
    """MOAOA's loop (``optimizers.moaoa.MOAOA``)."""
    n, d, T = opt.pop_size, problem.n_var, opt.n_iter
    xl, xu = problem.xl, problem.xu
    span = opt.mu * (xu - xl) + xl
    X = xl + rng.random((n, d)) * (xu - xl)
    F, G = problem.evaluate(X)
    archive = GridArchive(opt.archive_size, opt.n_grid, opt.grid_alpha, opt.gamma)
    archive.start(X, penalized(F, G, opt.penalty), F, G)
    eps = np.finfo(float).eps
    for t in range(1, T + 1):
        mop = 1.0 - t ** (1.0 / opt.alpha) / T ** (1.0 / opt.alpha)
        moa = opt.moa_min + t * (opt.moa_max - opt.moa_min) / T
        L = archive.X[_leaders(archive.cells, n, 1, inverse_power_weight(opt.beta), rng)[:, 0]]
        r1, r2, r3 = rng.random((3, n, d))
        scaled = np.where(r2 > 0.5, L / (mop + eps) * span, L * mop * span)
        shifted = np.where(r3 > 0.5, L - mop * span, L + mop * span)
        X = np.clip(np.where(r1 < moa, scaled, shifted), xl, xu)
        F, G = problem.evaluate(X)
        archive.update(X, penalized(F, G, opt.penalty), F, G, rng)
    return Front(archive.X.copy(), archive.F.copy(), archive.G.copy())


def mopso(opt, problem, rng: np.random.Generator) -> Front:
    """MOPSO's loop (``optimizers.mopso.MOPSO``)."""
    n, d, T = opt.pop_size, problem.n_var, opt.n_iter
    xl, xu = problem.xl, problem.xu
    width = xu - xl
    rows = np.arange(n)
    X = xl + rng.random((n, d)) * width
    V = np.zeros((n, d))
    F, G = (np.array(A, dtype=float) for A in problem.evaluate(X))
    v = violation(G)
    best_X, best_F, best_v = X.copy(), F.copy(), v.copy()

    def repository(X, F, G, v):
        keep = constrained_archive_mask(X, F, v)
        rep = X[keep], F[keep], G[keep], v[keep]
        return rep, cell_labels(rep[1], grid_edges(rep[1], opt.n_grid + 1, opt.alpha))

    (rep_X, rep_F, rep_G, rep_v), cells = repository(X, F, G, v)
    w = opt.w
    for t in range(1, T + 1):
        leader = rep_X[_leaders(cells, n, 1, exp_weight(-opt.beta), rng)[:, 0]]
        r1, r2 = rng.random((2, n, d))
        V = w * V + opt.c1 * r1 * (best_X - X) + opt.c2 * r2 * (leader - X)
        X = np.clip(X + V, xl, xu)
        F, G = (np.array(A, dtype=float) for A in problem.evaluate(X))
        v = violation(G)
        pm = opt._mutation_probability(t, T)
        mutated = np.flatnonzero(rng.random(n) < pm)
        if mutated.size:
            j = rng.integers(d, size=mutated.size)
            centre = X[mutated, j]
            low = np.maximum(centre - pm * width[j], xl[j])
            high = np.minimum(centre + pm * width[j], xu[j])
            mutant = X[mutated].copy()
            mutant[np.arange(mutated.size), j] = low + rng.random(mutated.size) * (high - low)
            mutant_F, mutant_G = problem.evaluate(mutant)
            mutant_v = violation(mutant_G)
            better = constrained_dominates(mutant_F, mutant_v, F[mutated], v[mutated])
            worse = constrained_dominates(F[mutated], v[mutated], mutant_F, mutant_v)
            take = better | (~better & ~worse & (rng.random(mutated.size) < 0.5))
            taken = mutated[take]
            X[taken], F[taken], G[taken], v[taken] = mutant[take], mutant_F[take], mutant_G[take], mutant_v[take]
        better = constrained_dominates(F, v, best_F, best_v)
        worse = constrained_dominates(best_F, best_v, F, v)
        take = rows[better | (~better & ~worse & (rng.random(n) < 0.5))]
        best_X[take], best_F[take], best_v[take] = X[take], F[take], v[take]
        (rep_X, rep_F, rep_G, rep_v), cells = repository(
            np.concatenate((rep_X, X)), np.concatenate((rep_F, F)), np.concatenate((rep_G, G)), np.concatenate((rep_v, v))
        )
        if len(rep_X) > opt.archive_size:
            threshold = rng.standard_exponential(len(rep_X))
            keep = deletion_mask(cells, len(rep_X) - opt.archive_size, log_time_per_unit(exp_weight(opt.gamma), len(rep_X)), threshold)
            rep_X, rep_F, rep_G, rep_v, cells = rep_X[keep], rep_F[keep], rep_G[keep], rep_v[keep], cells[keep]
        w *= opt.w_damp
    return Front(rep_X, rep_F, rep_G)
