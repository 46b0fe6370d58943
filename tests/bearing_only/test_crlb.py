"""The posterior CRLB of the simulated system (static truth: no process noise, J0 = P0^-1) is a bound on the
EKF's Monte Carlo RMSE when the initial estimate is drawn from the prior: an EKF-only Monte Carlo along a fixed
track stays at or above it within its Monte Carlo error. The old bound (with the filter's Q) is beaten."""

from __future__ import annotations

import numpy as np
import pytest

from problems.bearing_only.crlb import PosteriorCRLB
from problems.bearing_only.ekf import BearingBiasEKF
from problems.bearing_only.episode import BearingOnlyProblem
from problems.bearing_only.measurement import measure_bearing

RUNS = 400


def _track(n_steps: int = 400):
    """A fixed track: a 200 m circle about the target at 10 m/s, from the paper's initial range direction."""
    t = np.arange(n_steps) * 0.1
    angle = 0.05 * t + np.pi
    return 500.0 + 200.0 * np.cos(angle), 500.0 + 200.0 * np.sin(angle)


def _monte_carlo(problem: BearingOnlyProblem, runs: int = RUNS):
    xs, ys = _track()
    squared = np.zeros(len(xs))
    rng = np.random.default_rng(12)
    for _ in range(runs):
        ekf = BearingBiasEKF(problem.initial_estimate(rng), problem.P0, problem.Q, problem.noise_std)
        noise = rng.normal(0.0, problem.noise_std, len(xs))
        for k, (x, y) in enumerate(zip(xs, ys)):
            ekf.step(float(measure_bearing(x, y, *problem.target, problem.bias, noise[k])), x, y)
            squared[k] += (ekf.x[0] - problem.target[0]) ** 2 + (ekf.x[1] - problem.target[1]) ** 2
    rmse = np.sqrt(squared / runs)

    def bound(Q):
        crlb, values = PosteriorCRLB(problem.P0, Q, problem.noise_std), []
        for x, y in zip(xs, ys):
            crlb.step(*problem.target, x, y)
            values.append(crlb.position_bound)
        return np.array(values)

    return rmse, bound(np.zeros_like(problem.Q)), bound(problem.Q)


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_the_static_truth_bound_holds_for_an_ekf_started_from_the_prior():
    problem = BearingOnlyProblem(x0="random", prior="radians")
    rmse, bound, with_q = _monte_carlo(problem)
    ratio = rmse / bound
    # the RMSE estimate from RUNS runs has a relative standard error of about 1 / sqrt(2 RUNS) (3.5 %)
    tolerance = 3.0 / np.sqrt(2 * RUNS)
    assert ratio.min() >= 1.0 - tolerance, ratio.min()
    assert np.median(ratio) > 1.0
    # the bound that adds the filter's Q to a static truth is no bound: the filter beats it late in the run
    assert (rmse / with_q)[-50:].max() < 1.0


def test_random_x0_is_drawn_from_the_prior_on_the_problems_stream():
    problem = BearingOnlyProblem(x0="random")
    draws = np.array([problem.initial_estimate(np.random.default_rng(seed)) for seed in range(2000)])
    truth = np.array([*problem.target, problem.bias])
    assert np.all(np.abs(draws.mean(axis=0) - truth) < 4 * np.sqrt(np.diag(problem.P0) / 2000))
    np.testing.assert_allclose(draws.std(axis=0), np.sqrt(np.diag(problem.P0)), rtol=0.05)
    fixed = BearingOnlyProblem(x0="fixed").initial_estimate(np.random.default_rng(0))
    np.testing.assert_array_equal(fixed, [470.0, 470.0, 0.0])
