"""Machinery the archive-based optimizers share: archive filtering, the hypercube grid, roulette selection,
leader selection, archive deletion and the constraint penalty.

Everything works on arrays: an archive is a set of row-aligned arrays (``X (n, n_var)``, ``F (n, n_obj)``,
``G (n, n_ieq)``, ``cells (n,)``), never a list of per-individual objects.

Sources (read, not copied): the MOGWO v1.0 MATLAB code (Mirjalili et al. 2016: ``CreateHypercubes.m``,
``GetGridIndex.m``, ``GetOccupiedCells.m``, ``SelectLeader.m``, ``DeleteFromRep.m``,
``RouletteWheelSelection.m``) and the Yarpiz MOPSO (``ypea121``: ``CreateGrid.m``, ``FindGridIndex.m``,
``SelectLeader.m``, ``DeleteOneRepMemebr.m``). Both build the same kind of grid: per objective, the
archive's range inflated by ``alpha`` times its width on each side, cut by equally spaced edges, plus
one unbounded cell below the first edge and one above the last. They differ only in how many edges they
place: MOGWO places ``nGrid - 1`` edges (``nGrid`` cells per objective *including* the two unbounded
ones), Yarpiz places ``nGrid + 1`` (``nGrid`` bounded cells plus the two unbounded ones). The callers
pass the edge count, so each keeps its own meaning of ``n_grid``.

Readings and deviations, shared by all callers:

- A point's cell per objective is the first cell whose upper edge is strictly above the value
  (``find(c < Upper, 1)`` in both references), so a value equal to an edge belongs to the cell above it.
- Roulette selection picks the first index whose cumulative weight exceeds ``u * total`` for a uniform
  ``u in [0, 1)`` (the references: ``find(r <= cumsum(p), 1)``); entries of weight 0 are never picked.
- Dominance filtering keeps *weakly* non-dominated rows, as the references' ``Dominates`` (``all(<=) and
  any(<)``) does: two members with equal objectives both stay. Exact duplicate decision vectors are
  dropped (first kept). The references keep them; we drop them because a duplicate adds no information,
  takes an archive slot and inflates its cell's count, and because MOGWO's "leaders 2 and 3 differ from
  the earlier leaders' positions" rule is undefined when every member sits at the same position.
- Deleting ``k`` members one at a time by roulette over cells (weight ``f(n_c)``, counts updated after
  each deletion) and then a uniform member of the chosen cell is done by drawing the sequence of cells
  one at a time and then, per cell, a uniform random subset of the drawn size: the same distribution,
  without a per-deletion pass over the members.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from harness.dominance import nondominated_mask

#: a function from cell member counts (float array) to non-negative roulette weights
CellWeight = Callable[[np.ndarray], np.ndarray]


# ---------------------------------------------------------------------------------------------- weights
def inverse_power_weight(beta: float) -> CellWeight:
    """MOGWO's leader weight ``n_c ** -beta`` (crowded cells are chosen less); empty cells weigh 0."""

    def weight(counts: np.ndarray) -> np.ndarray:
        out = np.zeros_like(counts, dtype=float)
        occupied = counts > 0
        out[occupied] = counts[occupied] ** (-beta)
        return out

    return weight


def power_weight(gamma: float) -> CellWeight:
    """MOGWO's deletion weight ``n_c ** gamma`` (crowded cells lose members first); empty cells weigh 0."""

    def weight(counts: np.ndarray) -> np.ndarray:
        return np.where(counts > 0, np.asarray(counts, dtype=float) ** gamma, 0.0)

    return weight


def exp_weight(pressure: float) -> CellWeight:
    """Yarpiz MOPSO's weights ``exp(pressure * n_c)``: ``-beta`` for leaders, ``+gamma`` for deletion.

    Computed relative to the largest exponent (a common factor cancels in the roulette), so it cannot
    overflow; empty cells weigh 0.
    """

    def weight(counts: np.ndarray) -> np.ndarray:
        counts = np.asarray(counts, dtype=float)
        occupied = counts > 0
        if not occupied.any():
            return np.zeros_like(counts)
        exponent = np.where(occupied, pressure * counts, -np.inf)
        return np.exp(exponent - exponent.max(axis=-1, keepdims=True))

    return weight


# ---------------------------------------------------------------------------------------------- roulette
def roulette(weights: np.ndarray, u: np.ndarray | float) -> np.ndarray:
    """Roulette-wheel pick: the first index whose cumulative weight exceeds ``u * total``.

    ``weights (K,)`` with scalar or ``(m,)`` ``u``, or ``weights (m, K)`` (one wheel per row) with
    ``u (m,)``; ``u`` uniform in ``[0, 1)``. Each row needs a positive total. Returns int indices.
    """
    weights = np.asarray(weights, dtype=float)
    u = np.asarray(u, dtype=float)
    cumulative = np.cumsum(weights, axis=-1)
    target = u * cumulative[..., -1]
    if weights.ndim == 1:
        index = np.searchsorted(cumulative, target, side="right")
    else:
        index = np.sum(cumulative <= target[..., None], axis=-1)
    # u * total can round up to the total, which points past the end: take the last index with weight
    past = index >= weights.shape[-1]
    if np.any(past):
        last = weights.shape[-1] - 1 - np.argmax(weights[..., ::-1] > 0, axis=-1)
        index = np.where(past, last, index)
    return index


# ---------------------------------------------------------------------------------------------- dominance
def violation(G: np.ndarray) -> np.ndarray:
    """Total constraint violation ``sum_q max(0, G_q)`` per row (0 = feasible)."""
    if G.shape[1] == 0:
        return np.zeros(len(G))
    return np.maximum(G, 0.0).sum(axis=1)


def dominates(Fa: np.ndarray, Fb: np.ndarray) -> np.ndarray:
    """Row-wise Pareto dominance of ``Fa[i]`` over ``Fb[i]`` (minimisation): ``all(<=) and any(<)``."""
    return np.all(Fa <= Fb, axis=1) & np.any(Fa < Fb, axis=1)


def constrained_dominates(Fa: np.ndarray, va: np.ndarray, Fb: np.ndarray, vb: np.ndarray) -> np.ndarray:
    """Row-wise dominance with Coello et al.'s (2004) feasibility rule.

    ``va, vb`` are total violations. Feasible beats infeasible; of two infeasible rows the smaller
    violation wins; of two feasible rows Pareto dominance decides.
    """
    feasible_a, feasible_b = va <= 0, vb <= 0
    both_feasible = feasible_a & feasible_b
    return (both_feasible & dominates(Fa, Fb)) | (feasible_a & ~feasible_b) | (~feasible_a & ~feasible_b & (va < vb))


def unique_rows_mask(X: np.ndarray) -> np.ndarray:
    """Mask keeping the first occurrence of each distinct row of ``X`` (original order preserved)."""
    n = len(X)
    keep = np.ones(n, dtype=bool)
    if n < 2:
        return keep
    order = np.lexsort(X.T[::-1])  # stable: equal rows stay in ascending original index
    ordered = X[order]
    repeat = np.all(ordered[1:] == ordered[:-1], axis=1)
    keep[order[1:][repeat]] = False
    return keep


def archive_mask(X: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Members of an archive candidate set: weakly non-dominated in ``F`` (ties kept), distinct in ``X``."""
    mask = nondominated_mask(F, keep_duplicates=True)
    idx = np.flatnonzero(mask)
    mask[idx[~unique_rows_mask(X[idx])]] = False
    return mask


def constrained_archive_mask(X: np.ndarray, F: np.ndarray, v: np.ndarray) -> np.ndarray:
    """:func:`archive_mask` under the feasibility rule: among feasible rows if any, else among least-violating."""
    best = 0.0 if np.any(v <= 0) else v.min()
    candidates = np.flatnonzero(v <= best)
    mask = np.zeros(len(F), dtype=bool)
    mask[candidates[archive_mask(X[candidates], F[candidates])]] = True
    return mask


# ---------------------------------------------------------------------------------------------- penalty
def penalty(G: np.ndarray, p_f: float, H: np.ndarray | None = None, p_g: float = 0.0) -> np.ndarray:
    """Peng et al. (2024) eq. 41-42: ``rho = p_g sum_m |h_m| + p_f sum_q G_q H(G_q)``, ``H(g) = [g > 0]``.

    ``G (n, n_ieq)`` are inequality constraints (``G <= 0`` feasible), ``H (n, n_eq)`` optional equality
    constraints. Returns ``rho (n,)`` in the objectives' units (it is added to each objective, eq. 43).
    """
    rho = p_f * violation(G)
    if H is not None and H.shape[1]:
        rho = rho + p_g * np.abs(H).sum(axis=1)
    return rho


# ---------------------------------------------------------------------------------------------- grid
class HypercubeGrid:
    """An adaptive hypercube grid over objective space.

    Per objective ``j``: ``n_edges`` equally spaced edges from ``min_j - alpha w_j`` to ``max_j + alpha w_j``
    (``w_j`` = the range of the points it was built from), giving ``n_edges + 1`` cells per objective:
    one unbounded below the first edge, ``n_edges - 1`` bounded, one unbounded at and above the last.
    """

    def __init__(self, edges: np.ndarray):
        self.edges = np.asarray(edges, dtype=float)  # (n_obj, n_edges), rows ascending
        self.n_cells_per_obj = self.edges.shape[1] + 1
        n_obj = self.edges.shape[0]
        # mixed-radix labels fit in int64 unless there are very many objectives
        self._place = (
            self.n_cells_per_obj ** np.arange(n_obj, dtype=np.int64)
            if n_obj * np.log2(self.n_cells_per_obj) < 62
            else None
        )

    @classmethod
    def build(cls, F: np.ndarray, n_edges: int, alpha: float) -> "HypercubeGrid":
        low, high = F.min(axis=0), F.max(axis=0)
        inflation = alpha * (high - low)
        steps = np.linspace(0.0, 1.0, n_edges)
        edges = (low - inflation)[:, None] + ((high - low) + 2 * inflation)[:, None] * steps[None, :]
        return cls(edges)

    def subindex(self, F: np.ndarray) -> np.ndarray:
        """Per-objective cell index ``(n, n_obj)`` in ``0 .. n_edges``: the number of edges ``<=`` the value."""
        out = np.empty(F.shape, dtype=np.int64)
        for j in range(F.shape[1]):
            out[:, j] = np.searchsorted(self.edges[j], F[:, j], side="right")
        return out

    def cell(self, F: np.ndarray) -> np.ndarray:
        """One integer label per point for its hypercube (equal labels = same hypercube).

        Labels are comparable only among the points of one call when there are too many objectives for
        mixed-radix labels (then they number the distinct sub-index rows).
        """
        sub = self.subindex(F)
        if self._place is None:
            return np.unique(sub, axis=0, return_inverse=True)[1].reshape(-1).astype(np.int64)
        return sub @ self._place


def occupied_cells(cells: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(labels, counts, which)``: occupied cell labels (sorted), members per cell, each point's cell position."""
    labels, which, counts = np.unique(cells, return_inverse=True, return_counts=True)
    return labels, counts, which


# ---------------------------------------------------------------------------------------------- selection
def select_leaders(
    cells: np.ndarray, n_draws: int, n_leaders: int, weight: CellWeight, rng: np.random.Generator
) -> np.ndarray:
    """Leaders for ``n_draws`` searchers: ``(n_draws, n_leaders)`` indices into the archive.

    Leader ``k`` of a searcher is drawn by roulette over the occupied cells (``weight(counts)``) and then
    uniformly within the chosen cell, from the archive *without* that searcher's leaders ``1 .. k-1``
    (MOGWO: ``rep2``/``rep3``). As in MOGWO, the exclusion applies only while the archive has more than
    ``k - 1`` members; otherwise leader ``k`` is drawn from the whole archive.
    """
    _, counts, which = occupied_cells(cells)
    n_members, n_cells = len(cells), len(counts)
    order = np.argsort(which, kind="stable")  # archive members grouped by cell
    position = np.empty(n_members, dtype=np.int64)
    position[order] = np.arange(n_members)  # a member's place in the grouped order
    start = np.cumsum(counts) - counts
    weight_of_count = weight(np.arange(counts.max() + 1, dtype=float))  # weights depend on the count alone
    leaders = np.empty((n_draws, n_leaders), dtype=np.int64)
    rows = np.arange(n_draws)
    for k in range(n_leaders):
        u_cell, u_member = rng.random(n_draws), rng.random(n_draws)
        n_excluded = k if n_members > k else 0
        if n_excluded == 0:
            cell = roulette(weight_of_count[counts], u_cell)
            chosen = start[cell] + (u_member * counts[cell]).astype(np.int64)
        else:
            available = np.tile(counts, (n_draws, 1))
            for e in range(n_excluded):  # one entry per row per pass, so no index repeats within a pass
                available[rows, which[leaders[:, e]]] -= 1
            cell = roulette(weight_of_count[available], u_cell)
            chosen = start[cell] + (u_member * available[rows, cell]).astype(np.int64)
            # skip over the excluded members of the chosen cell, in ascending grouped order
            skipped = np.sort(position[leaders[:, :n_excluded]], axis=1)
            for e in range(n_excluded):
                chosen += (which[order[skipped[:, e]]] == cell) & (chosen >= skipped[:, e])
        leaders[:, k] = order[chosen]
    return leaders


def deletion_mask(cells: np.ndarray, n_delete: int, weight: CellWeight, rng: np.random.Generator) -> np.ndarray:
    """Mask of the members kept after deleting ``n_delete`` one at a time by roulette over cells.

    Each deletion picks a cell with probability ``weight(n_c)`` over the current counts, then a uniform
    member of it (``DeleteFromRep.m``); the counts are updated after every deletion.
    """
    keep = np.ones(len(cells), dtype=bool)
    if n_delete <= 0:
        return keep
    _, original, which = occupied_cells(cells)
    # weights depend on the count alone: tabulate them once; this loop is the archive's hot spot, so it
    # runs on Python scalars and keeps the cumulative weights up to date instead of re-summing them
    weight_of_count = weight(np.arange(original.max() + 1, dtype=float)).tolist()
    counts = original.tolist()
    n_cells = len(counts)
    cumulative = np.cumsum([weight_of_count[n] for n in counts])
    for u in rng.random(n_delete).tolist():
        c = int(cumulative.searchsorted(u * cumulative[-1], side="right"))
        if c >= n_cells or counts[c] == 0:  # rounding at a boundary: redo the sums exactly
            cumulative = np.cumsum([weight_of_count[n] for n in counts])
            c = int(cumulative.searchsorted(u * cumulative[-1], side="right"))
            c = max(i for i in range(min(c, n_cells - 1) + 1) if counts[i] > 0)
        cumulative[c:] -= weight_of_count[counts[c]] - weight_of_count[counts[c] - 1]
        counts[c] -= 1
    counts = np.asarray(counts)
    deleted = original - counts
    # members of a cell are interchangeable to the roulette: delete a uniform random subset of the drawn
    # size from each cell (the members of lowest random key)
    order = np.lexsort((rng.random(len(cells)), which))
    start = np.cumsum(original) - original
    rank_in_cell = np.arange(len(cells)) - start[which[order]]
    keep[order[rank_in_cell < deleted[which[order]]]] = False
    return keep


# ---------------------------------------------------------------------------------------------- archive
class GridArchive:
    """A bounded archive kept the way MOGWO v1.0 keeps it (also used by MOAOA), as row-aligned arrays.

    ``X, F, G`` are the members' decision vectors, objectives and constraints as the problem gives them;
    ``Fc`` are the objectives the archive compares (``F`` plus the optimizer's penalty, or ``F`` itself);
    ``cells`` the members' grid cells used for leader selection.

    The MOGWO order of operations, followed exactly (``MOGWO.m``):

    1. start: archive = non-dominated initial population; grid built on it (``n_grid - 1`` edges, so
       ``n_grid`` cells per objective with the two unbounded ones); cells computed.
    2. update: archive = non-dominated (archive + population); cells recomputed on the *current* grid
       (points beyond it fall into the unbounded end cells; the grid is not widened, although the paper's
       Algorithm 1 lines 19-21 say it is); if over capacity, delete the extra one at a time with weight
       ``n_c ** gamma`` and rebuild the grid on what is left. The cells are *not* recomputed on the rebuilt
       grid: the next iteration's leaders are drawn with the cells of the grid in force when the members
       entered, as in the reference, and the rebuilt grid is used from the next update on.
    """

    def __init__(self, capacity: int, n_grid: int, alpha: float, gamma: float):
        self.capacity = capacity
        self.n_edges = n_grid - 1
        self.alpha = alpha
        self.delete_weight = power_weight(gamma)

    def start(self, X: np.ndarray, Fc: np.ndarray, F: np.ndarray, G: np.ndarray) -> None:
        keep = archive_mask(X, Fc)
        self.X, self.Fc, self.F, self.G = X[keep], Fc[keep], F[keep], G[keep]
        self.grid = HypercubeGrid.build(self.Fc, self.n_edges, self.alpha)
        self.cells = self.grid.cell(self.Fc)

    def update(self, X: np.ndarray, Fc: np.ndarray, F: np.ndarray, G: np.ndarray, rng: np.random.Generator) -> None:
        X, Fc = np.concatenate((self.X, X)), np.concatenate((self.Fc, Fc))
        F, G = np.concatenate((self.F, F)), np.concatenate((self.G, G))
        keep = archive_mask(X, Fc)
        X, Fc, F, G = X[keep], Fc[keep], F[keep], G[keep]
        cells = self.grid.cell(Fc)
        if len(X) > self.capacity:
            keep = deletion_mask(cells, len(X) - self.capacity, self.delete_weight, rng)
            X, Fc, F, G, cells = X[keep], Fc[keep], F[keep], G[keep], cells[keep]
            self.grid = HypercubeGrid.build(Fc, self.n_edges, self.alpha)
        self.X, self.Fc, self.F, self.G, self.cells = X, Fc, F, G, cells
