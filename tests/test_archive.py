"""Unit tests of the optimizers' shared machinery (optimizers/archive.py) on small hand-made sets."""

from __future__ import annotations

import numpy as np
import pytest

from optimizers.archive import (
    GridArchive,
    HypercubeGrid,
    archive_mask,
    constrained_archive_mask,
    constrained_dominates,
    deletion_mask,
    dominates,
    exp_weight,
    inverse_power_weight,
    penalty,
    power_weight,
    select_leaders,
    unique_rows_mask,
)

N_DRAWS = 200_000


def assert_frequencies(observed_labels, expected: dict, n: int) -> None:
    """Observed frequencies match ``expected`` within 5 binomial standard deviations."""
    labels, counts = np.unique(observed_labels, return_counts=True)
    observed = dict(zip(labels.tolist(), (counts / n).tolist()))
    assert set(observed) <= set(expected), f"labels {set(observed) - set(expected)} should never be drawn"
    for label, p in expected.items():
        f = observed.get(label, 0.0)
        sigma = np.sqrt(p * (1 - p) / n)
        assert abs(f - p) <= 5 * sigma + 1e-12, f"label {label}: frequency {f:.5f}, expected {p:.5f}"


# ---------------------------------------------------------------------------------------------- grid
def test_grid_edges_are_inflated_by_alpha_on_each_side():
    F = np.array([[0.0, 0.0], [1.0, 2.0]])
    grid = HypercubeGrid.build(F, n_edges=3, alpha=0.1)
    np.testing.assert_allclose(grid.edges[0], [-0.1, 0.5, 1.1])
    np.testing.assert_allclose(grid.edges[1], [-0.2, 1.0, 2.2])
    assert grid.n_cells_per_obj == 4


def test_cell_of_a_point_counts_edges_at_or_below_it():
    grid = HypercubeGrid(np.array([[-0.1, 0.5, 1.1], [-0.2, 1.0, 2.2]]))
    F = np.array([[0.2, 0.3], [0.5, 1.5], [1.1, -0.2], [0.49, 2.19]])
    # a value on an edge belongs to the cell above it (MATLAB: find(c < Upper, 1))
    np.testing.assert_array_equal(grid.subindex(F), [[1, 1], [2, 2], [3, 1], [1, 2]])
    cells = grid.cell(F)
    assert len(set(cells.tolist())) == 4, "distinct sub-indices must give distinct cells"


def test_unbounded_end_cells_take_points_beyond_the_grid():
    grid = HypercubeGrid(np.array([[0.0, 1.0, 2.0]]))
    F = np.array([[-1e9], [-0.001], [2.0], [1e9]])
    np.testing.assert_array_equal(grid.subindex(F)[:, 0], [0, 0, 3, 3])


def test_points_the_grid_was_built_on_fall_in_bounded_cells():
    F = np.random.default_rng(0).random((40, 3))
    grid = HypercubeGrid.build(F, n_edges=29, alpha=0.1)  # MOGWO's nGrid = 30 cells per objective
    sub = grid.subindex(F)
    assert grid.n_cells_per_obj == 30
    assert sub.min() >= 1 and sub.max() <= 28


def test_grid_of_identical_points_does_not_fail():
    F = np.ones((5, 2))
    cells = HypercubeGrid.build(F, n_edges=6, alpha=0.1).cell(F)
    assert len(np.unique(cells)) == 1


def test_many_objectives_still_give_one_label_per_cell():
    # 14 objectives x 30 cells overflow mixed-radix int64 labels; the labels must still separate cells
    F = np.random.default_rng(12).random((30, 14))
    F[7] = F[2]
    grid = HypercubeGrid.build(F, n_edges=29, alpha=0.1)
    cells = grid.cell(F)
    sub = grid.subindex(F)
    same_cell = (sub[:, None, :] == sub[None, :, :]).all(axis=2)
    np.testing.assert_array_equal(cells[:, None] == cells[None, :], same_cell)


# ---------------------------------------------------------------------------------------------- leaders
@pytest.mark.parametrize("beta", [1.0, 2.0, 4.0])
def test_leader_cell_frequencies_follow_n_to_the_minus_beta(beta):
    # cells of 1, 2 and 4 members; MOGWO's SelectLeader: P(cell) ~ n^-beta, then a uniform member
    cells = np.array([7, 3, 3, 9, 9, 9, 9])
    leaders = select_leaders(cells, N_DRAWS, 1, inverse_power_weight(beta), np.random.default_rng(2))[:, 0]
    w = {7: 1.0, 3: 2.0**-beta, 9: 4.0**-beta}
    total = sum(w.values())
    assert_frequencies(cells[leaders], {c: v / total for c, v in w.items()}, N_DRAWS)
    # members of the 4-member cell are equally likely
    in_nine = leaders[cells[leaders] == 9]
    assert_frequencies(in_nine, {m: 0.25 for m in (3, 4, 5, 6)}, len(in_nine))


def test_leader_cell_frequencies_follow_exp_minus_beta_n():
    cells = np.array([0, 1, 1, 2, 2, 2])
    leaders = select_leaders(cells, N_DRAWS, 1, exp_weight(-2.0), np.random.default_rng(3))[:, 0]
    w = np.exp(-2.0 * np.array([1, 2, 3]))
    assert_frequencies(cells[leaders], dict(enumerate(w / w.sum())), N_DRAWS)


def test_later_leaders_exclude_earlier_ones_and_follow_the_reduced_counts():
    cells = np.array([0, 1, 1, 2, 2, 2])
    beta = 1.0
    leaders = select_leaders(cells, N_DRAWS, 3, inverse_power_weight(beta), np.random.default_rng(4))
    assert np.all(leaders[:, 0] != leaders[:, 1])
    assert np.all(leaders[:, 2] != leaders[:, 0]) and np.all(leaders[:, 2] != leaders[:, 1])
    # exact law of leader 2's cell: leader 1's cell loses one member before leader 2 is drawn
    counts = np.array([1.0, 2.0, 3.0])
    p1 = counts**-beta / np.sum(counts**-beta)
    p2 = np.zeros(3)
    for c1 in range(3):
        reduced = counts.copy()
        reduced[c1] -= 1
        w = np.where(reduced > 0, np.maximum(reduced, 1) ** -beta, 0.0)
        p2 += p1[c1] * w / w.sum()
    assert_frequencies(cells[leaders[:, 1]], dict(enumerate(p2)), N_DRAWS)


def test_members_skipped_by_the_exclusion_leave_the_rest_uniform():
    # one cell of four: (leader 1, leader 2, leader 3) must be uniform over the 24 orderings of distinct members
    cells = np.array([5, 5, 5, 5])
    leaders = select_leaders(cells, N_DRAWS, 3, inverse_power_weight(4.0), np.random.default_rng(11))
    codes = leaders[:, 0] * 16 + leaders[:, 1] * 4 + leaders[:, 2]
    orderings = [a * 16 + b * 4 + c for a in range(4) for b in range(4) for c in range(4) if len({a, b, c}) == 3]
    assert_frequencies(codes, {code: 1 / 24 for code in orderings}, N_DRAWS)


def test_small_archives_repeat_leaders_as_mogwo_does():
    rng = np.random.default_rng(5)
    one = select_leaders(np.array([4]), 10, 3, inverse_power_weight(4.0), rng)
    assert np.all(one == 0)
    two = select_leaders(np.array([4, 5]), 2000, 3, inverse_power_weight(4.0), rng)
    assert np.all(two[:, 0] != two[:, 1])
    # with two members leader 3 comes from the whole archive, so it sometimes repeats leader 1
    assert np.any(two[:, 2] == two[:, 0]) and np.any(two[:, 2] == two[:, 1])


# ---------------------------------------------------------------------------------------------- deletion
def test_deletion_of_one_member_follows_n_to_the_gamma():
    cells = np.array([0, 1, 1, 1, 2, 2, 2, 2, 2, 2])  # 1, 3 and 6 members
    rng = np.random.default_rng(6)
    n = 40_000
    deleted_cell = np.empty(n, dtype=int)
    deleted_member = np.empty(n, dtype=int)
    for i in range(n):
        keep = deletion_mask(cells, 1, power_weight(2.0), rng)
        (gone,) = np.flatnonzero(~keep)
        deleted_cell[i], deleted_member[i] = cells[gone], gone
    assert_frequencies(deleted_cell, {0: 1 / 46, 1: 9 / 46, 2: 36 / 46}, n)
    in_one = deleted_member[deleted_cell == 1]
    assert_frequencies(in_one, {1: 1 / 3, 2: 1 / 3, 3: 1 / 3}, len(in_one))


def test_sequential_deletion_updates_counts_after_each_member():
    # counts (1, 2), delete 2 with gamma = 2: first pick cell 0 w.p. 1/5 (then cell 1 surely), or cell 1
    # w.p. 4/5 (then 50/50): P(cell 0 survives) = 4/5 * 1/2 = 2/5
    cells = np.array([0, 1, 1])
    rng = np.random.default_rng(7)
    n = 40_000
    survivor_cell = np.empty(n, dtype=int)
    for i in range(n):
        keep = deletion_mask(cells, 2, power_weight(2.0), rng)
        assert keep.sum() == 1
        survivor_cell[i] = cells[keep][0]
    assert_frequencies(survivor_cell, {0: 2 / 5, 1: 3 / 5}, n)


def test_deletion_removes_exactly_the_extra_members():
    cells = np.random.default_rng(8).integers(0, 12, size=80)
    for k in (0, 1, 30, 79):
        keep = deletion_mask(cells, k, power_weight(2.0), np.random.default_rng(k))
        assert keep.sum() == 80 - k
    keep = deletion_mask(cells, 79, exp_weight(2.0), np.random.default_rng(9))
    assert keep.sum() == 1


def test_exp_weights_do_not_overflow():
    w = exp_weight(2.0)(np.array([0.0, 400.0, 401.0]))
    assert np.all(np.isfinite(w)) and w[0] == 0 and w[2] > w[1] > 0


# ---------------------------------------------------------------------------------------------- penalty
def test_penalty_adds_p_f_times_the_positive_part_of_each_constraint():
    G = np.array([[-1.0, 0.5], [0.2, 0.3], [-1.0, -2.0], [0.0, 0.0]])
    np.testing.assert_allclose(penalty(G, 1000.0), [500.0, 500.0, 0.0, 0.0])


# ---------------------------------------------------------------------------------------------- filtering
def test_archive_mask_keeps_equal_objectives_but_not_equal_positions():
    X = np.array([[0.0], [1.0], [1.0], [2.0], [3.0]])
    F = np.array([[1.0, 1.0], [1.0, 1.0], [1.0, 1.0], [2.0, 2.0], [0.0, 3.0]])
    # rows 0 and 1: same objectives, different positions -> both; row 2 repeats row 1; row 3 dominated
    np.testing.assert_array_equal(archive_mask(X, F), [True, True, False, False, True])


def test_unique_rows_mask_keeps_first_occurrences():
    X = np.array([[1.0, 2.0], [0.0, 0.0], [1.0, 2.0], [0.0, 0.0], [5.0, 5.0]])
    np.testing.assert_array_equal(unique_rows_mask(X), [True, True, False, False, True])


def test_constrained_dominance_follows_the_feasibility_rule():
    Fa = np.array([[5.0, 5.0], [0.0, 0.0], [0.0, 0.0], [1.0, 1.0]])
    Fb = np.array([[0.0, 0.0], [5.0, 5.0], [5.0, 5.0], [2.0, 2.0]])
    va = np.array([0.0, 1.0, 0.5, 0.0])
    vb = np.array([1.0, 0.0, 1.0, 0.0])
    np.testing.assert_array_equal(constrained_dominates(Fa, va, Fb, vb), [True, False, True, True])
    np.testing.assert_array_equal(dominates(Fa, Fb), [False, True, True, True])


def test_constrained_archive_mask_prefers_feasible_then_least_violation():
    X = np.arange(4.0)[:, None]
    F = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.5], [0.5, 2.0]])
    v = np.array([1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(constrained_archive_mask(X, F, v), [False, True, True, True])
    v = np.array([1.0, 0.5, 0.5, 2.0])
    np.testing.assert_array_equal(constrained_archive_mask(X, F, v), [False, True, True, False])


def test_grid_archive_stays_non_dominated_and_within_capacity():
    rng = np.random.default_rng(10)
    archive = GridArchive(capacity=10, n_grid=30, alpha=0.1, gamma=2.0)
    X = rng.random((50, 2))
    F = np.column_stack([X[:, 0], 1 - X[:, 0] + 0.1 * X[:, 1]])
    archive.start(X, F, np.zeros((50, 0)))
    for _ in range(5):
        X = rng.random((50, 2))
        F = np.column_stack([X[:, 0], 1 - X[:, 0] + 0.1 * X[:, 1]])
        archive.update(X, F, np.zeros((50, 0)), rng)
        assert len(archive.X) <= 10
        assert archive_mask(archive.X, archive.Fc).all()
        assert len(archive.cells) == len(archive.X)
