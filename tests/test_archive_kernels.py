"""The compiled archive machinery against its numpy reference (tests/archive_reference.py): the same masks on
random inputs, the same selections given the same random numbers, the same fronts from the same seed; the
deletion at population 400 (no overflow); numba loaded only on use, and its cache reused by a new process."""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest

from harness.api import MOProblem
from harness.indicators.dominance import nondominated_mask
from harness.indicators.standard_problems import standard_problem
from optimizers import archive
from optimizers.moaoa import MOAOA
from optimizers.mopso import MOPSO
from optimizers.ncmogwo import NCMOGWO
from tests import archive_reference as reference
from tests.test_optimizers import QuarterCircle, Recording

K = archive.kernels()


def tricky_objectives(rng: np.random.Generator, n: int, m: int = 2) -> np.ndarray:
    """Few distinct values (ties and identical rows are common), some infinities and negative zeros."""
    F = rng.integers(-3, 4, size=(n, m)).astype(float)
    F[rng.random(F.shape) < 0.05] = np.inf
    F[rng.random(F.shape) < 0.05] = -np.inf
    F[F == 0] *= np.where(rng.random(np.sum(F == 0)) < 0.5, -1.0, 1.0)
    return F


# ---------------------------------------------------------------------------------------------- masks
def test_two_objective_filter_matches_the_numpy_sort_and_moocore():
    import moocore

    rng = np.random.default_rng(0)
    for trial in range(300):
        F = tricky_objectives(rng, int(rng.integers(1, 60)))
        for keep in (False, True):
            compiled = nondominated_mask(F, keep)
            np.testing.assert_array_equal(compiled, reference.two_objective_mask(F, keep), err_msg=f"trial {trial}")
            np.testing.assert_array_equal(compiled, moocore.is_nondominated(F, keep_weakly=keep))


def test_lexicographic_order_is_numpys_lexsort():
    from harness.indicators.dominance_kernels import lexicographic_order

    rng = np.random.default_rng(1)
    for _ in range(200):
        A = tricky_objectives(rng, int(rng.integers(1, 300)), int(rng.integers(1, 4)))
        A[rng.random(A.shape) < 0.03] = np.nan
        np.testing.assert_array_equal(lexicographic_order(A), np.lexsort(A.T[::-1]))


def test_archive_masks_match_the_reference():
    rng = np.random.default_rng(2)
    for trial in range(300):
        n = int(rng.integers(1, 80))
        X = rng.integers(0, 3, size=(n, 3)).astype(float)  # repeated positions
        F = tricky_objectives(rng, n)
        v = np.where(rng.random(n) < 0.5, 0.0, rng.integers(0, 3, size=n).astype(float))
        np.testing.assert_array_equal(archive.unique_rows_mask(X), reference.unique_rows_mask(X))
        np.testing.assert_array_equal(archive.archive_mask(X, F), reference.archive_mask(X, F), err_msg=f"trial {trial}")
        np.testing.assert_array_equal(archive.constrained_archive_mask(X, F, v), reference.constrained_archive_mask(X, F, v))
        G = tricky_objectives(rng, n)
        np.testing.assert_array_equal(archive.dominates(F, G), reference.dominates(F, G))
        np.testing.assert_array_equal(archive.constrained_dominates(F, v, G, v[::-1].copy()),
                                      reference.constrained_dominates(F, v, G, v[::-1]))


def test_more_objectives_go_to_moocore_through_harness_dominance():
    rng = np.random.default_rng(3)
    X, F = rng.random((40, 2)), rng.random((40, 3))
    X[5] = X[1]
    expected = nondominated_mask(F, keep_duplicates=True) & reference.unique_rows_mask(X)
    expected[5] = expected[5] and not expected[1]
    np.testing.assert_array_equal(archive.archive_mask(X, F), expected)


# ---------------------------------------------------------------------------------------------- grid
@pytest.mark.parametrize("n_obj", [1, 2, 3, 14])
def test_grid_edges_and_cells_match_the_reference(n_obj):
    rng = np.random.default_rng(4)
    for _ in range(50):
        F = rng.random((int(rng.integers(1, 60)), n_obj)) * rng.integers(1, 100)
        grid = archive.HypercubeGrid.build(F, 29, 0.1)
        edges = reference.grid_edges(F, 29, 0.1)
        np.testing.assert_array_equal(grid.edges, edges)
        probe = np.vstack([F, rng.normal(0.5, 2.0, size=(20, n_obj)), edges[:, :5].T])  # outside, on edges
        np.testing.assert_array_equal(grid.subindex(probe), reference.subindex(probe, edges))
        np.testing.assert_array_equal(grid.cell(probe), reference.cell_labels(probe, edges))


# ---------------------------------------------------------------------------------------------- selection
WEIGHTS = [archive.inverse_power_weight(4.0), archive.inverse_power_weight(0.0), archive.exp_weight(-2.0),
           archive.exp_weight(-40.0)]


@pytest.mark.parametrize("weight", WEIGHTS, ids=lambda w: f"{w.kind}({w.parameter:g})")
def test_leaders_are_identical_given_the_same_uniforms(weight):
    rng = np.random.default_rng(5)
    for trial in range(150):
        n_members = int(rng.integers(1, 60))
        cells = rng.integers(0, int(rng.integers(1, 20)), size=n_members) * 7
        n_draws, n_leaders = int(rng.integers(1, 120)), int(rng.integers(1, 5))
        u = rng.random((n_leaders, 2, n_draws))
        table = archive.log_weights(weight, n_members)
        np.testing.assert_array_equal(
            K.select_leaders(cells, n_draws, n_leaders, table, u),
            reference.select_leaders(cells, n_draws, n_leaders, table, u), err_msg=f"trial {trial}")


def test_leaders_in_crowded_cells_follow_the_weights_without_underflow():
    # exp(-2 n) with every cell holding hundreds of members: relative to the lightest occupied cell
    cells = np.repeat([0, 1], [380, 400])
    leaders = archive.select_leaders(cells, 100_000, 1, archive.exp_weight(-2.0), np.random.default_rng(6))[:, 0]
    p_first = 1.0 / (1.0 + np.exp(-40.0))
    assert abs(np.mean(cells[leaders] == 0) - p_first) < 1e-3


@pytest.mark.parametrize("weight", [archive.power_weight(2.0), archive.power_weight(0.0), archive.exp_weight(2.0)],
                         ids=lambda w: f"{w.kind}({w.parameter:g})")
def test_deletions_are_identical_given_the_same_thresholds(weight):
    rng = np.random.default_rng(7)
    for trial in range(200):
        n = int(rng.integers(1, 500 if weight.kind == "exp" else 150))
        cells = rng.integers(0, int(rng.integers(1, 30)), size=n)
        if trial % 3 == 0:  # a crowded cell: exponential weights then take the logarithmic clocks
            cells[: n // 2] = 5
        threshold = rng.standard_exponential(n)
        n_delete = int(rng.integers(0, n + 1))
        table = archive.log_time_per_unit(weight, n)
        np.testing.assert_array_equal(K.deletion_mask(cells, n_delete, table, threshold),
                                      reference.deletion_mask(cells, n_delete, table, threshold), err_msg=f"trial {trial}")


def test_deletion_at_population_400_does_not_overflow_and_empties_the_crowded_cell_first():
    # exp(2 n) at 400 members: rates e^800 apart; with linear clocks the sparse cells' times overflowed to inf
    cells = np.r_[np.zeros(396, dtype=np.int64), [1, 2, 3, 4]]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        keep = archive.deletion_mask(cells, 350, archive.exp_weight(2.0), np.random.default_rng(8))
    assert keep.sum() == 50 and keep[396:].all(), "every deletion comes from the crowded cell"


class CrowdedFront(MOProblem):
    """A linear front whose points crowd at one end (``f1 = x^8``): most of MOPSO's repository in one cell."""

    def __init__(self):
        super().__init__(2, 2, 0, [0.0, 0.0], [1.0, 1.0])

    def evaluate(self, X):
        f1 = X[:, 0] ** 8
        return np.column_stack([f1, 1.0 - f1]), np.zeros((len(X), 0))


def test_mopso_at_population_400_raises_no_warning_and_returns_a_finite_front():
    # the numpy form before the logarithmic clocks raised "RuntimeWarning: overflow encountered in divide" here
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        front = MOPSO(pop_size=400, n_iter=3).minimize(CrowdedFront(), np.random.default_rng(0))
    assert len(front) == 50 and np.isfinite(front.F).all()


# ---------------------------------------------------------------------------------------------- optimizers
PROBLEMS = {"recording": Recording, "quarter_circle": QuarterCircle, "zdt1": lambda: standard_problem("zdt1", n_var=4),
            "dtlz2": lambda: standard_problem("dtlz2", n_var=5, n_obj=3)}
OPTIMIZERS = {
    "ncmogwo": (NCMOGWO(pop_size=40, n_iter=6, archive_size=15), reference.ncmogwo),
    "moaoa": (MOAOA(pop_size=40, n_iter=6, archive_size=15), reference.moaoa),
    "mopso": (MOPSO(pop_size=40, n_iter=6, archive_size=15), reference.mopso),
    "mopso_population_400": (MOPSO(pop_size=400, n_iter=4, archive_size=300), reference.mopso),
}
PROBLEMS["crowded_front"] = CrowdedFront


@pytest.mark.parametrize("problem", list(PROBLEMS))
@pytest.mark.parametrize("name", list(OPTIMIZERS))
def test_same_seed_gives_the_reference_front_bit_for_bit(name, problem):
    compiled, loop = OPTIMIZERS[name]
    for seed in range(3):
        got = compiled.minimize(PROBLEMS[problem](), np.random.default_rng(seed))
        want = loop(compiled, PROBLEMS[problem](), np.random.default_rng(seed))
        for label in "XFG":
            np.testing.assert_array_equal(getattr(got, label), getattr(want, label), err_msg=f"seed {seed}: {label}")


def test_bearing_only_steps_give_the_reference_fronts():
    from problems.bearing_only.episode import BearingOnlyProblem
    from harness.running.measure import MeasuredOptimizer

    problem = BearingOnlyProblem(duration=5.0, budget=None)  # the reference loops know no budget
    steps = problem.benchmark_steps(MeasuredOptimizer(NCMOGWO(), np.random.default_rng(0)), np.random.default_rng(1), 4)
    for compiled, loop in [(NCMOGWO(), reference.ncmogwo), (MOPSO(), reference.mopso), (MOAOA(), reference.moaoa)]:
        for step in steps:
            got, want = compiled.minimize(step, np.random.default_rng(2)), loop(compiled, step, np.random.default_rng(2))
            np.testing.assert_array_equal(got.X, want.X)


# ---------------------------------------------------------------------------------------------- loading
def test_importing_the_optimizers_and_the_framework_does_not_load_numba():
    code = ("import sys, harness, harness.running.app, harness.indicators.dominance, optimizers.ncmogwo, optimizers.mopso, optimizers.moaoa\n"
            "print('numba' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip() == "False"


def test_a_new_process_loads_the_compiled_kernels_from_the_cache():
    code = (
        "import numpy as np\n"
        "from optimizers.ncmogwo import NCMOGWO\nfrom optimizers.mopso import MOPSO\n"
        "from tests.test_optimizers import Recording\n"
        "for opt in (NCMOGWO(pop_size=60, n_iter=2, archive_size=10), MOPSO(pop_size=60, n_iter=2, archive_size=10)):\n"
        "    opt.minimize(Recording(), np.random.default_rng(0))\n"
        "from optimizers import archive_kernels as k, ncmogwo_kernels as g, mopso_kernels as p\n"
        "kernels = [g.gwo_positions, k.grid_archive_merge, k.trim, p.pso_move, p.pso_select, p.repository_merge]\n"
        "print(sum(sum(f.stats.cache_misses.values()) for f in kernels), sum(sum(f.stats.cache_hits.values()) for f in kernels))\n"
    )
    run = lambda: subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    run()  # compiles and writes the cache if no earlier process did
    misses, hits = map(int, run())
    assert misses == 0 and hits >= 6, f"{misses} kernels compiled again, {hits} loaded from the cache"
