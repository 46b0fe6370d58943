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
- Cell weights are functions of the member count (:class:`CellWeight`) and are handled as logarithms: a
  wheel's weights are ``f(n_c) / max f`` over its occupied cells, so no pressure and no count overflows
  them or leaves every cell at weight 0 (``exp(-beta n)`` with hundreds of members in a cell).
- Dominance filtering keeps *weakly* non-dominated rows, as the references' ``Dominates`` (``all(<=) and
  any(<)``) does: two members with equal objectives both stay. Exact duplicate decision vectors are
  dropped (first kept). The references keep them; we drop them because a duplicate adds no information,
  takes an archive slot and inflates its cell's count, and because MOGWO's "leaders 2 and 3 differ from
  the earlier leaders' positions" rule is undefined when every member sits at the same position.
- Deleting ``k`` members one at a time by roulette over cells (weight ``f(n_c)``, counts updated after
  each deletion) and then a uniform member of the chosen cell is done in one pass, by the exact
  continuous-time form of that chain (competing exponential clocks): cell ``c`` fires at rate
  ``f(n_c)``, its count dropping by one at each firing, independently of the other cells, and the first
  ``k`` firings over all cells are the ``k`` deletions. Which cell fires next is then ``c`` with
  probability ``f(n_c) / sum f``, as in the roulette, and it is a uniform member of ``c``. Each member
  draws one ``Exp(1)`` threshold; the members of a cell leave it in the order of their thresholds on a
  common clock (per member ``f(m) / m`` while ``m`` are left). The same distribution as the sequential
  loop, with one random number per member instead of one per deletion plus one per member. The firing
  times are summed as logarithms: with exponential weights the clocks of a crowded and a sparse cell run
  at rates ``e^800`` apart at population 400, beyond the range of a float.

Speed: the archives are small (at most a few hundred rows, usually two objectives) and every function
here runs ten times per optimizer call, so at this size numpy's per-call dispatch, not arithmetic, would be
the cost. Each operator is therefore one compiled kernel (:mod:`optimizers.archive_kernels`, numba, loaded
on first use); the functions here check and convert their inputs and call it. Two objectives are filtered
inside the kernels by the compiled sort of :func:`harness.indicators.dominance.nondominated_mask`; more objectives, or
NaN, by that function itself (moocore).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from harness.api import violation
from harness.indicators.dominance import nondominated_mask

#: an empty mask: "filter in the kernel"
NO_MASK = np.zeros(0, dtype=bool)


def kernels():
    """:mod:`optimizers.archive_kernels`, imported (with numba) on first use."""
    from optimizers import archive_kernels

    return archive_kernels


def _floats(A) -> np.ndarray:
    return np.ascontiguousarray(A, dtype=float)


# ---------------------------------------------------------------------------------------------- weights
@dataclass(frozen=True)
class CellWeight:
    """A cell's roulette weight as a function of its member count ``n >= 1`` (empty cells weigh 0):
    ``inverse_power`` ``n ** -p``, ``power`` ``n ** p`` or ``exp`` ``exp(p n)``, with ``p = parameter``."""

    kind: str
    parameter: float

    def __post_init__(self):
        if self.kind not in ("inverse_power", "power", "exp"):
            raise ValueError(f"unknown cell weight {self.kind!r}")

    def log(self, counts) -> np.ndarray:
        """``log f(n)`` of each count (``-inf`` for 0)."""
        counts = np.asarray(counts, dtype=float)
        occupied = counts > 0
        out = np.full(counts.shape, -np.inf)
        if self.kind == "exp":
            out[occupied] = self.parameter * counts[occupied]
        else:
            sign = -1.0 if self.kind == "inverse_power" else 1.0
            out[occupied] = sign * self.parameter * np.log(counts[occupied])
        return out

    def __call__(self, counts) -> np.ndarray:
        """The weights of ``counts`` relative to the largest of them (a common factor cancels in a roulette)."""
        log = self.log(counts)
        if not np.isfinite(log).any():
            return np.zeros(log.shape)
        return np.exp(log - log.max())


def inverse_power_weight(beta: float) -> CellWeight:
    """MOGWO's leader weight ``n_c ** -beta`` (crowded cells are chosen less)."""
    return CellWeight("inverse_power", float(beta))


def power_weight(gamma: float) -> CellWeight:
    """MOGWO's deletion weight ``n_c ** gamma`` (crowded cells lose members first)."""
    return CellWeight("power", float(gamma))


def exp_weight(pressure: float) -> CellWeight:
    """Yarpiz MOPSO's weights ``exp(pressure * n_c)``: ``-beta`` for leaders, ``+gamma`` for deletion."""
    return CellWeight("exp", float(pressure))


@lru_cache(maxsize=256)
def log_weights(weight: CellWeight, max_count: int) -> np.ndarray:
    """``log f(n)`` for ``n = 0 .. max_count``, what the leader kernels take (read-only, cached)."""
    table = weight.log(np.arange(int(max_count) + 1))
    table.flags.writeable = False
    return table


@lru_cache(maxsize=256)
def log_time_per_unit(weight: CellWeight, max_count: int) -> np.ndarray:
    """``log(m / f(m))`` for ``m = 0 .. max_count`` (``m = 0`` is never used), what the deletion kernel
    takes: the time a member's clock needs per unit of its threshold while ``m`` members are left."""
    m = np.arange(int(max_count) + 1, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        table = np.log(m) - weight.log(m)
    table[0] = np.inf
    table.flags.writeable = False
    return table


# ---------------------------------------------------------------------------------------------- dominance
def dominates(Fa: np.ndarray, Fb: np.ndarray) -> np.ndarray:
    """Row-wise Pareto dominance of ``Fa[i]`` over ``Fb[i]`` (minimisation): ``all(<=) and any(<)``."""
    return kernels().dominates(_floats(Fa), _floats(Fb))


def constrained_dominates(Fa: np.ndarray, va: np.ndarray, Fb: np.ndarray, vb: np.ndarray) -> np.ndarray:
    """Row-wise dominance with Coello et al.'s (2004) feasibility rule.

    ``va, vb`` are total violations. Feasible beats infeasible; of two infeasible rows the smaller
    violation wins; of two feasible rows Pareto dominance decides.
    """
    return kernels().constrained_dominates(_floats(Fa), _floats(va), _floats(Fb), _floats(vb))


def unique_rows_mask(X: np.ndarray) -> np.ndarray:
    """Mask keeping the first occurrence of each distinct row of ``X`` (original order preserved)."""
    return kernels().unique_rows_mask(_floats(X))


def compiled_filter_applies(*objectives: np.ndarray) -> bool:
    """The route of an archive filter, chosen before its kernel is called: the compiled two-objective filter
    where every objective array has two columns and no NaN, else the general filter of
    :func:`harness.indicators.dominance.nondominated_mask` (more objectives go to moocore; NaN is ordered there)."""
    return all(F.shape[1] == 2 and not np.isnan(F).any() for F in objectives)


def archive_mask(X: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Members of an archive candidate set: weakly non-dominated in ``F`` (ties kept), distinct in ``X``."""
    X, F = _floats(X), _floats(F)
    if compiled_filter_applies(F):
        return kernels().two_objective_archive_mask(X, F)
    return kernels().distinct_among(X, nondominated_mask(F, keep_duplicates=True))


def constrained_archive_mask(X: np.ndarray, F: np.ndarray, v: np.ndarray) -> np.ndarray:
    """:func:`archive_mask` under the feasibility rule: among feasible rows if any, else among least-violating."""
    X, F, v = _floats(X), _floats(F), _floats(v)
    if compiled_filter_applies(F):
        return kernels().two_objective_constrained_archive_mask(X, F, v)
    candidates = kernels().feasibility_candidates(v)
    mask = np.zeros(len(v), dtype=bool)
    mask[candidates[archive_mask(X[candidates], F[candidates])]] = True
    return mask


# ---------------------------------------------------------------------------------------------- penalty
def penalty(G: np.ndarray, p_f: float) -> np.ndarray:
    """Peng et al. (2024) eq. 41-42 on inequality constraints: ``rho = p_f sum_q G_q H(G_q)``, ``H(g) = [g > 0]``.

    ``G (n, n_ieq)`` with ``G <= 0`` feasible. The paper's equality term ``p_g sum_m |h_m|`` has nothing to act
    on: the contract has no equality constraints. Returns ``rho (n,)`` in the objectives' units (it is added
    to each objective, eq. 43).
    """
    return p_f * violation(G)


def penalized(F: np.ndarray, G: np.ndarray, p_f: float) -> np.ndarray:
    """Eq. 43: every objective plus the penalty ``rho`` of the inequality constraints ``G``."""
    if G.shape[1] == 0:
        return F
    return F + penalty(G, p_f)[:, None]


# ---------------------------------------------------------------------------------------------- grid
@lru_cache(maxsize=64)
def grid_steps(n_edges: int) -> np.ndarray:
    """Where a grid's ``n_edges`` edges sit in its inflated range, as fractions (read-only, cached)."""
    steps = np.linspace(0.0, 1.0, n_edges)
    steps.flags.writeable = False
    return steps


class HypercubeGrid:
    """An adaptive hypercube grid over objective space.

    Per objective ``j``: ``n_edges`` equally spaced edges from ``min_j - alpha w_j`` to ``max_j + alpha w_j``
    (``w_j`` = the range of the points it was built from), giving ``n_edges + 1`` cells per objective:
    one unbounded below the first edge, ``n_edges - 1`` bounded, one unbounded at and above the last.
    """

    def __init__(self, edges: np.ndarray):
        self.edges = _floats(edges)  # (n_obj, n_edges), rows ascending
        self.n_cells_per_obj = self.edges.shape[1] + 1

    @classmethod
    def build(cls, F: np.ndarray, n_edges: int, alpha: float) -> "HypercubeGrid":
        return cls(kernels().grid_edges(_floats(F), grid_steps(n_edges), float(alpha)))

    def subindex(self, F: np.ndarray) -> np.ndarray:
        """Per-objective cell index ``(n, n_obj)`` in ``0 .. n_edges``: the number of edges ``<=`` the value."""
        return kernels().subindex(_floats(F), self.edges)

    def cell(self, F: np.ndarray) -> np.ndarray:
        """One integer label per point for its hypercube (equal labels = same hypercube).

        Labels are mixed-radix numbers of the sub-indices (objective 0 the lowest digit); with too many
        objectives for int64 they number the distinct sub-index rows, comparable only among one call's points.
        """
        return kernels().cell_labels(_floats(F), self.edges)


# ---------------------------------------------------------------------------------------------- selection
def select_leaders(
    cells: np.ndarray, n_draws: int, n_leaders: int, weight: CellWeight, rng: np.random.Generator
) -> np.ndarray:
    """Leaders for ``n_draws`` searchers: ``(n_draws, n_leaders)`` indices into the archive.

    Leader ``k`` of a searcher is drawn by roulette over the occupied cells (``weight(counts)``) and then
    uniformly within the chosen cell, from the archive *without* that searcher's leaders ``1 .. k-1``
    (MOGWO: ``rep2``/``rep3``). As in MOGWO, the exclusion applies only while the archive has more than
    ``k - 1`` members; otherwise leader ``k`` is drawn from the whole archive.

    Random numbers: per leader, ``n_draws`` uniforms for the cells, then ``n_draws`` for the members. The
    roulette is the first cell whose cumulative weight exceeds ``u`` times the total. With exclusions each
    searcher has its own wheel, which differs from the shared one only in its excluded members' cells: it
    is searched on the shared cumulative weights, the target raised by the weight each excluded cell has
    lost once the search is past it (a search whose rounding lands on an emptied cell or past the end,
    which a change of the last bit can cause, is redone on its own wheel).
    """
    cells = np.ascontiguousarray(cells, dtype=np.int64)
    u = rng.random((n_leaders, 2, n_draws))
    return kernels().select_leaders(cells, int(n_draws), int(n_leaders), log_weights(weight, len(cells)), u)


def deletion_mask(cells: np.ndarray, n_delete: int, weight: CellWeight, rng: np.random.Generator) -> np.ndarray:
    """Mask of the members kept after deleting ``n_delete`` one at a time by roulette over cells.

    Each deletion picks a cell with probability ``weight(n_c)`` over the current counts, then a uniform
    member of it (``DeleteFromRep.m``); the counts are updated after every deletion. Drawn as the first
    ``n_delete`` firings of independent cell clocks (see the module notes): one ``Exp(1)`` threshold per
    member, drawn only when there is a choice (``0 < n_delete < len(cells)``).
    """
    cells = np.ascontiguousarray(cells, dtype=np.int64)
    n = len(cells)
    threshold = rng.standard_exponential(n) if 0 < n_delete < n else np.zeros(n)
    return kernels().deletion_mask(cells, int(n_delete), log_time_per_unit(weight, n), threshold)


class Tables:
    """A weight's tables (:func:`log_weights` or :func:`log_time_per_unit`) for counts up to a size that
    grows as an archive needs it, so that a hot loop looks them up without hashing."""

    def __init__(self, tabulate, weight: CellWeight):
        self.tabulate, self.weight, self.table = tabulate, weight, tabulate(weight, 0)

    def up_to(self, max_count: int) -> np.ndarray:
        if len(self.table) <= max_count:
            self.table = self.tabulate(self.weight, max(2 * max_count, 64))
        return self.table


# ---------------------------------------------------------------------------------------------- archive
class GridArchive:
    """A bounded archive kept the way MOGWO v1.0 keeps it (also used by MOAOA), as row-aligned arrays.

    ``X, F, G`` are the members' decision vectors, objectives and constraints as the problem gives them;
    ``Fc`` are the objectives the archive compares: :func:`penalized` ``F`` (eq. 43, ``penalty`` per unit of
    total violation; ``F`` itself at 0 or without constraints); ``cells`` the members' grid cells used for
    leader selection. (They are column views of one array, so that an update concatenates and filters once;
    treat them as read-only.)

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

    def __init__(self, capacity: int, n_grid: int, alpha: float, gamma: float, penalty: float = 0.0):
        self.capacity = capacity
        self.penalty = float(penalty)
        self.steps = grid_steps(n_grid - 1)
        self.alpha = float(alpha)
        self.deletion_times = Tables(log_time_per_unit, power_weight(gamma))
        self.kernels = kernels()

    def _set(self, data: np.ndarray, cells: np.ndarray) -> None:
        self._data = data
        self.X = data[:, : self._sizes[0]]
        self.cells = cells

    @property
    def Fc(self) -> np.ndarray:
        d, m, _ = self._sizes
        return self._data[:, d : d + m]

    @property
    def F(self) -> np.ndarray:
        d, m, _ = self._sizes
        return self._data[:, d + m : d + 2 * m]

    @property
    def G(self) -> np.ndarray:
        d, m, _ = self._sizes
        return self._data[:, d + 2 * m :]

    def start(self, X: np.ndarray, F: np.ndarray, G: np.ndarray) -> None:
        X, F, G = _floats(X), _floats(F), _floats(G)
        self._sizes = (X.shape[1], F.shape[1], G.shape[1])
        data, _ = self._merged(np.empty((0, X.shape[1] + 2 * F.shape[1] + G.shape[1])), X, F, G, np.zeros((0, 0)))
        compared = self._compared(data)
        self.edges = self.kernels.grid_edges(compared, self.steps, self.alpha)
        self._set(data, self.kernels.cell_labels(compared, self.edges))

    def _compared(self, data: np.ndarray) -> np.ndarray:
        d, m, _ = self._sizes
        return _floats(data[:, d : d + m])

    def _merged(self, data, X, F, G, edges):
        """Archive + newcomers filtered, and their cells on ``edges`` (none if it is empty)."""
        v, penalized = violation(G), G.shape[1] > 0
        d, m, _ = self._sizes
        if self.kernels.two_objective_route(data[:, d : d + m], F, v, self.penalty, penalized):
            mask = NO_MASK
        else:
            compared = F + self.penalty * v[:, None] if penalized else F  # as the kernel forms them
            mask = archive_mask(np.concatenate([data[:, :d], X]), np.concatenate([self._compared(data), compared]))
        return self.kernels.grid_archive_merge(data, X, F, G, v, self.penalty, edges, mask)

    def update(self, X: np.ndarray, F: np.ndarray, G: np.ndarray, rng: np.random.Generator) -> None:
        k = self.kernels
        X, F, G = _floats(X), _floats(F), _floats(G)
        data, cells = self._merged(self._data, X, F, G, self.edges)
        if len(data) > self.capacity:
            threshold = rng.standard_exponential(len(data))
            times = self.deletion_times.up_to(len(data))
            d, m, _ = self._sizes
            data, cells, self.edges = k.trim(data, cells, len(data) - self.capacity, times, threshold,
                                             self.steps, self.alpha, d, d + m)
        self._set(data, cells)
