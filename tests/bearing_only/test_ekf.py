"""The EKF's Jacobian, its consistency (NEES) over many seeds, and the posterior CRLB recursion."""

import numpy as np
import pytest
from scipy.stats import chi2

from problems.bearing_only.crlb import PosteriorCRLB
from problems.bearing_only.ekf import BearingBiasEKF, measurement_jacobian, predicted_bearing
from problems.bearing_only.geometry import wrap

DEG = np.pi / 180
P0 = np.diag([25.0**2, 25.0**2, (0.1 * DEG) ** 2])
Q = np.diag([0.1**2, 0.1**2, (0.001 * DEG) ** 2])
SIGMA = 1.0 * DEG


@pytest.mark.parametrize("seed", range(5))
def test_measurement_jacobian_by_finite_differences(seed):
    rng = np.random.default_rng(seed)
    state = np.array([*rng.uniform(300, 700, 2), rng.uniform(-0.1, 0.1)])
    x_u, y_u = rng.uniform(0, 1000, 2)
    eps = np.array([1e-4, 1e-4, 1e-7])
    numeric = [
        wrap(predicted_bearing(state + e, x_u, y_u) - predicted_bearing(state - e, x_u, y_u)) / (2 * e[i])
        for i, e in enumerate(np.diag(eps))
    ]
    np.testing.assert_allclose(measurement_jacobian(state[0], state[1], x_u, y_u), numeric, rtol=1e-6, atol=1e-12)


def circle_trajectory(n_steps, radius=150.0, speed=15.0, dt=0.1):
    angle = np.arange(n_steps) * speed * dt / radius
    return 500 + radius * np.cos(angle), 500 + radius * np.sin(angle)


def test_nees_inside_chi_square_band_over_many_seeds():
    """Average NEES over N seeds at several times lies in its 99.9 % two-sided chi-square band.

    The truth follows the filter's own model (initial state drawn from P0, random-walk target with Q), on a
    fixed trajectory circling the target at 300 m, so a consistent filter must pass. (At 150 m the 25 m prior
    is too wide for the linearisation: the average NEES at step 10 is about 5.5, the usual early
    overconfidence of a bearings-only EKF.)
    """
    n_seeds, n_steps = 150, 300
    checkpoints = (10, 50, 150, 299)
    xs, ys = circle_trajectory(n_steps, radius=300.0)
    truth0 = np.array([500.0, 500.0, 3 * DEG])
    nees = np.zeros((n_seeds, len(checkpoints)))
    for seed in range(n_seeds):
        rng = np.random.default_rng(seed)
        truth = truth0.copy()
        ekf = BearingBiasEKF(truth0 + np.linalg.cholesky(P0) @ rng.standard_normal(3), P0, Q, SIGMA)
        for k in range(n_steps):
            truth = truth + np.sqrt(np.diag(Q)) * rng.standard_normal(3)
            z = wrap(np.arctan2(truth[1] - ys[k], truth[0] - xs[k]) + truth[2] + SIGMA * rng.standard_normal())
            ekf.step(z, xs[k], ys[k])
            if k in checkpoints:
                e = ekf.x - truth
                nees[seed, checkpoints.index(k)] = e @ np.linalg.solve(ekf.P, e)
    low, high = chi2.ppf([0.0005, 0.9995], 3 * n_seeds) / n_seeds
    average = nees.mean(axis=0)
    assert np.all((average > low) & (average < high)), (average, low, high)


def test_joseph_covariance_stays_symmetric_positive_definite():
    xs, ys = circle_trajectory(1000)
    ekf = BearingBiasEKF([470.0, 470.0, 0.0], P0, Q, SIGMA)
    for k in range(1000):
        ekf.step(np.arctan2(500 - ys[k], 500 - xs[k]), xs[k], ys[k])
    np.testing.assert_allclose(ekf.P, ekf.P.T, rtol=0, atol=1e-15 * np.abs(ekf.P).max())
    assert np.all(np.linalg.eigvalsh(ekf.P) > 0)


def test_crlb_recursion_equals_the_information_form():
    """C = J^-1 from the Kalman form against the literal J_(k+1) = (Q + J_k^-1)^-1 + H^T H / sigma^2."""
    xs, ys = circle_trajectory(200, radius=300.0)
    bound = PosteriorCRLB(P0, Q, SIGMA)
    J = np.linalg.inv(P0)
    for k in range(200):
        bound.step(500.0, 500.0, xs[k], ys[k])
        H = measurement_jacobian(500.0, 500.0, xs[k], ys[k])
        J = np.linalg.inv(Q + np.linalg.inv(J)) + np.outer(H, H) / SIGMA**2
        if k in (0, 9, 199):
            np.testing.assert_allclose(bound.C, np.linalg.inv(J), rtol=1e-6)
    C = np.linalg.inv(J)
    assert bound.position_bound == pytest.approx(np.sqrt(C[0, 0] + C[1, 1]), rel=1e-6)


def test_crlb_bounds_the_ekf_covariance_at_the_truth():
    # the EKF linearised at the true target is the Kalman filter whose covariance the bound is
    xs, ys = circle_trajectory(300)
    bound = PosteriorCRLB(P0, Q, SIGMA)
    ekf = BearingBiasEKF([500.0, 500.0, 3 * DEG], P0, Q, SIGMA)
    for k in range(300):
        bound.step(500.0, 500.0, xs[k], ys[k])
        ekf.step(np.arctan2(500 - ys[k], 500 - xs[k]) + 3 * DEG, xs[k], ys[k])
    np.testing.assert_allclose(ekf.P, bound.C, rtol=1e-8)
