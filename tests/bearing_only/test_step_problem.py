"""The per-step problem's objectives and constraints, and the reference front it is scored against."""

import numpy as np
import pytest

from harness.indicators.dominance import nondominated_mask
from problems.bearing_only.cbf import cbf_margin
from problems.bearing_only.geometry import bearing, distance, separation_angle
from problems.bearing_only.kinematics import exact_step
from problems.bearing_only.reference_front import ReferenceFrontGrid
from problems.bearing_only.step_problem import StepProblem, StepSettings

DEG = np.pi / 180


def settings(**overrides):
    values = dict(
        v_min=5.0, v_max=30.0, omega_min=-15 * DEG, omega_max=15 * DEG, delta_min=0.01, delta_max=0.2,
        fixed_delta=None, r_safe=50.0, dt=0.1,
    )
    values.update(overrides)
    return StepSettings(**values)


#: UAV states (x, y, theta) for the front tests: far approach, near orbit, inside R_safe, behind, on the line
STATES = [
    (20.0, 20.0, 30 * DEG), (300.0, 500.0, 80 * DEG), (500.0, 440.0, 0.0),
    (700.0, 650.0, 10 * DEG), (100, 100, 45 * DEG),
]


def test_objectives_and_constraints_from_their_definitions():
    s = settings()
    rng = np.random.default_rng(0)
    X = np.column_stack([rng.uniform(5, 30, 200), rng.uniform(-0.26, 0.26, 200), rng.uniform(0.01, 0.2, 200)])
    for x, y, theta in STATES:
        problem = StepProblem(s, x, y, theta, 500.0, 500.0)
        F, G = problem.evaluate(X)
        x1, y1, th1 = exact_step(x, y, theta, X[:, 0], X[:, 1], 0.1)
        R1 = distance(x1, y1, 500.0, 500.0)
        lam1 = separation_angle(bearing(x1, y1, 500.0, 500.0), th1)
        lam0 = separation_angle(bearing(x, y, 500.0, 500.0), theta)
        np.testing.assert_allclose(F[:, 0], R1 - 50.0, atol=1e-9)
        np.testing.assert_allclose(F[:, 1], np.abs(np.abs(lam1) - np.pi / 2), atol=1e-9)
        np.testing.assert_allclose(G[:, 0], -cbf_margin(lam0, X[:, 1], X[:, 2]), atol=1e-12)
        np.testing.assert_allclose(G[:, 1], 50.0 - R1, atol=1e-9)


def test_fixed_delta_removes_the_variable():
    s = settings(fixed_delta=0.06)
    problem = StepProblem(s, 300.0, 500.0, 80 * DEG, 500.0, 500.0)
    assert problem.n_var == 2 and problem.xl.shape == (2,)
    F2, G2 = problem.evaluate(np.array([[20.0, 0.1]]))
    F3, G3 = StepProblem(settings(), 300.0, 500.0, 80 * DEG, 500.0, 500.0).evaluate(np.array([[20.0, 0.1, 0.06]]))
    np.testing.assert_allclose(F2, F3)
    np.testing.assert_allclose(G2, G3)


def test_bad_bounds_are_rejected_once():
    with pytest.raises(ValueError, match="empty bounds"):
        settings(v_min=40.0)


@pytest.mark.parametrize("state", STATES)
def test_grid_front_equals_brute_force_filter(state):
    s = settings()
    grid = ReferenceFrontGrid(s, 101)
    problem = StepProblem(s, *state, 500.0, 500.0)
    front = grid.front(problem)
    F, G = problem.evaluate(grid.X)
    feasible = np.flatnonzero(np.all(G <= 0, axis=1))
    keep = feasible[nondominated_mask(F[feasible])]
    assert sorted(map(tuple, front.X)) == sorted(map(tuple, grid.X[keep]))
    np.testing.assert_allclose(front.F, problem.evaluate(front.X)[0])


@pytest.mark.parametrize("state", STATES[:4])
def test_reference_front_not_dominated_by_random_feasible_samples(state):
    """No feasible random sample beats a reference point in both objectives by more than the grid resolution."""
    s = settings()
    n_grid = 401
    grid = ReferenceFrontGrid(s, n_grid)
    problem = StepProblem(s, *state, 500.0, 500.0)
    reference = grid.front(problem)
    if len(reference) == 0:
        pytest.skip("no feasible control at this state")
    # resolution: the largest change of each objective between neighbouring grid points
    F_grid = problem.evaluate(grid.X)[0].reshape(n_grid, n_grid, 2)
    resolution = np.maximum(
        np.abs(np.diff(F_grid, axis=0)).max(axis=(0, 1)), np.abs(np.diff(F_grid, axis=1)).max(axis=(0, 1))
    )
    rng = np.random.default_rng(1)
    n = 20000
    X = np.column_stack([rng.uniform(5, 30, n), rng.uniform(s.omega_min, s.omega_max, n), rng.uniform(0.01, 0.2, n)])
    F, G = problem.evaluate(X)
    samples = F[np.all(G <= 0, axis=1)]
    shifted = samples + 2 * resolution  # two cells: the feasible boundary can cut a cell
    beaten = np.any(np.all(shifted[:, None, :] < reference.F[None, :, :], axis=2), axis=0)
    assert not beaten.any(), reference.F[beaten][:5]
    # and the tolerance is tight enough to fail: shifted the other way, samples beat a real front somewhere
    better = (samples - 2 * resolution)[:, None, :] < reference.F[None, :, :]
    assert len(reference) == 1 or np.any(np.all(better, axis=2))


def test_reference_front_is_the_front_at_delta_max():
    s = settings()
    problem = StepProblem(s, 20.0, 20.0, 30 * DEG, 500.0, 500.0)
    front = ReferenceFrontGrid(s, 51).front(problem)
    assert np.all(front.X[:, 2] == s.delta_max) and np.all(front.G <= 0)
