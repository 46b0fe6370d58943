"""The tracking loop's model against closed forms and the stationary loop: the CV transition and its process noise,
the PCRB and the EKF with a motionless target, the step problem and its CBF in the target's frame."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from problems.bearing_only.cbf import cbf_margin as stationary_margin
from problems.bearing_only.crlb import PosteriorCRLB
from problems.bearing_only.ekf import BearingBiasEKF
from problems.bearing_only.kinematics import propagate
from problems.bearing_only.observability import condition_number
from problems.bearing_only.step_problem import StepProblem
from problems.bearing_tracking.crlb import TrackingPCRB
from problems.bearing_tracking.ekf import TrackingEKF
from problems.bearing_tracking.episode import BearingTrackingProblem
from problems.bearing_tracking.motion import cv_process_noise, cv_transition, process_noise, target_track, transition
from problems.bearing_tracking.step_problem import TrackingStepProblem, barrier, cbf_margin, relative_geometry


@pytest.mark.parametrize("dt", [0.1, 1.0, 2.5])
def test_transition_and_process_noise_are_the_continuous_model_discretised(dt):
    """F = expm(A T) and Q = int_0^T expm(A s) L q L^T expm(A s)^T ds (Van Loan's method) for the continuous
    white-noise acceleration model dx = A x dt + L dW, against the closed forms."""
    q = 0.37
    A = np.zeros((4, 4))
    A[0, 2] = A[1, 3] = 1.0
    L = np.zeros((4, 2))
    L[2, 0] = L[3, 1] = 1.0
    van_loan = np.zeros((8, 8))
    van_loan[:4, :4], van_loan[:4, 4:], van_loan[4:, 4:] = -A, q * L @ L.T, A.T
    E = expm(van_loan * dt)
    F = E[4:, 4:].T
    np.testing.assert_allclose(cv_transition(dt), F, atol=1e-12)
    np.testing.assert_allclose(cv_process_noise(dt, q), F @ E[:4, 4:], atol=1e-12)
    per_axis = cv_process_noise(dt, q)[np.ix_([0, 2], [0, 2])]
    np.testing.assert_allclose(per_axis, q * np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]]), rtol=1e-14)
    # the filter's five states: the bias constant, its own variance per step
    assert transition(dt)[4].tolist() == [0, 0, 0, 0, 1] and process_noise(dt, q, 0.25)[4, 4] == 0.25
    np.testing.assert_array_equal(transition(dt)[:4, :4], cv_transition(dt))


def test_target_track_moves_at_constant_velocity_without_process_noise_and_scatters_with_it():
    s0 = [500.0, 500.0, 3.0, -3.0]
    still = target_track(np.random.default_rng(0), s0, 0.1, 0.0, 101)
    np.testing.assert_allclose(still[-1], [530.0, 470.0, 3.0, -3.0], rtol=1e-12)
    # with noise: the velocity's variance after T is q T per axis (Monte Carlo over 2000 tracks)
    ends = np.array([target_track(np.random.default_rng(s), s0, 0.5, 0.2, 21)[-1] for s in range(2000)])
    assert np.var(ends[:, 2]) == pytest.approx(0.2 * 10.0, rel=0.1)
    assert np.var(ends[:, 0]) == pytest.approx(0.2 * 10.0**3 / 3, rel=0.1)


def _random_track(n=80, seed=1):
    rng = np.random.default_rng(seed)
    x, y, theta, track = 20.0, 20.0, 0.5, []
    for _ in range(n):
        track.append((x, y))
        x, y, theta = propagate(x, y, theta, 20.0, rng.uniform(-0.25, 0.25), 0.1)
    return track


def test_pcrb_and_ekf_reduce_to_the_stationary_loops_for_a_motionless_target():
    """v = 0 known exactly (zero prior variance) and Q = 0: the position-and-bias block of the tracking bound and
    filter are the stationary loop's at every step."""
    target, bias, sigma = np.array([500.0, 480.0, 0.0, 0.0]), np.deg2rad(3.0), np.deg2rad(1.0)
    P0_static = np.diag([25.0**2, 25.0**2, 0.1**2])
    P0 = np.diag([25.0**2, 25.0**2, 0.0, 0.0, 0.1**2])
    F, Q = transition(0.1), np.zeros((5, 5))
    static_bound = PosteriorCRLB(P0_static, np.zeros((3, 3)), sigma)
    bound = TrackingPCRB(P0, F, Q, sigma)
    x0 = np.array([470.0, 470.0, 0.0, 0.0, 0.0])
    static_filter = BearingBiasEKF(x0[[0, 1, 4]], P0_static, np.zeros((3, 3)), sigma)
    tracking_filter = TrackingEKF(x0, P0, F, Q, sigma)
    noise = np.random.default_rng(2).normal(0.0, sigma, 80)
    block = np.ix_([0, 1, 4], [0, 1, 4])
    for (x_u, y_u), v in zip(_random_track(), noise):
        static_bound.step(target[0], target[1], x_u, y_u)
        bound.update(np.append(target, bias), x_u, y_u)
        np.testing.assert_allclose(bound.C[block], static_bound.C, rtol=1e-12, atol=1e-18)
        assert np.all(bound.C[2:4, :] == 0.0)
        z = np.arctan2(target[1] - y_u, target[0] - x_u) + bias + v
        static_filter.step(z, x_u, y_u)
        tracking_filter.update(z, x_u, y_u)
        np.testing.assert_allclose(tracking_filter.x[[0, 1, 4]], static_filter.x, rtol=1e-12)
        np.testing.assert_allclose(tracking_filter.P[block], static_filter.P, rtol=1e-10, atol=1e-18)
        bound.predict()
        tracking_filter.predict()
    assert bound.position_bound == pytest.approx(static_bound.position_bound, rel=1e-12)


def test_pcrb_with_process_noise_is_the_information_recursion():
    """C = J^-1 with J_(k+1) = (Q + F J_k^-1 F^T)^-1 + H^T H / sigma^2 (Tichavsky et al. 1998), in information form."""
    problem = BearingTrackingProblem(accel_psd=0.5, q_bias_std=0.01)
    sigma = problem.noise_std
    bound = TrackingPCRB(problem.P0, problem.F, problem.Q, sigma)
    J = np.linalg.inv(problem.P0)
    truth = target_track(np.random.default_rng(4), problem.target0, problem.dt, 0.5, 80)
    for k, (x_u, y_u) in enumerate(_random_track()):
        r = truth[k, :2] - (x_u, y_u)
        H = np.array([-r[1], r[0], 0.0, 0.0, r @ r]) / (r @ r)
        if k:
            J = np.linalg.inv(problem.Q + problem.F @ np.linalg.inv(J) @ problem.F.T)
        J = J + np.outer(H, H) / sigma**2
        bound.update(np.append(truth[k], problem.bias), x_u, y_u)
        np.testing.assert_allclose(bound.C, np.linalg.inv(J), rtol=1e-7, atol=1e-12)
        bound.predict()


def test_step_problem_for_a_motionless_target_is_the_stationary_one():
    problem = BearingTrackingProblem()
    X = np.random.default_rng(5).uniform(problem.settings.xl, problem.settings.xu, (200, 3))
    for state in [(20.0, 20.0, 0.5), (480.0, 410.0, -2.0), (560.0, 500.0, 3.0)]:
        stationary = StepProblem(problem.settings, *state, 500.0, 500.0)
        moving = TrackingStepProblem(problem.settings, *state, 500.0, 500.0, 0.0, 0.0)
        F0, G0 = stationary.evaluate_numpy(X)
        F1, G1 = moving.evaluate(X)
        np.testing.assert_allclose(F1, F0, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(G1, G0, rtol=1e-9, atol=1e-12)
        assert moving.margin(0.1, 0.05, 12.0) == pytest.approx(stationary.margin(0.1, 0.05), rel=1e-12)


def test_cbf_is_the_barrier_rate_along_the_true_motion():
    """(dB/dt + delta B) / (R^2 V^2) against a central difference of B = (r x u)^2 along the unicycle and the CV
    target, and the relative geometry's condition number against the stationary one in the target's frame."""
    x_u, y_u, theta, v, omega, delta = 100.0, 50.0, 0.7, 17.0, 0.2, 0.08
    target = np.array([400.0, 380.0, 4.0, -2.5])

    def b_at(t):
        x, y, th = propagate(x_u, y_u, theta, v, omega, t, 1, "exact") if t else (x_u, y_u, theta)
        r = target[:2] + target[2:] * t - (x, y)
        return barrier(r[0], r[1], v * np.cos(th) - target[2], v * np.sin(th) - target[3])

    h = 1e-4
    rate = (b_at(h) - b_at(-h)) / (2 * h)
    r = target[:2] - (x_u, y_u)
    margin = cbf_margin(r[0], r[1], np.cos(theta), np.sin(theta), v, target[2], target[3], omega, delta)
    assert margin * (r @ r) * v**2 == pytest.approx(rate + delta * b_at(0.0), rel=1e-6)
    # with a motionless target, the stationary margin
    assert cbf_margin(r[0], r[1], np.cos(theta), np.sin(theta), v, 0.0, 0.0, omega, delta) == pytest.approx(
        stationary_margin(np.arctan2(r[1], r[0]) - theta, omega, delta), rel=1e-12)
    # the relative geometry: the UAV's velocity relative to the target, its separation from the line of sight
    u = v * np.array([np.cos(theta), np.sin(theta)]) - target[2:]
    range_, speed, separation = relative_geometry(r[0], r[1], u[0], u[1])
    assert speed == pytest.approx(np.hypot(*u)) and range_ == pytest.approx(np.hypot(*r))
    assert np.sin(separation) * range_ * speed == pytest.approx(u[0] * r[1] - u[1] * r[0])
    assert condition_number(range_, separation, speed) > 1.0
