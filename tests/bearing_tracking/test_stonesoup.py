"""Our EKF against Stone Soup's on the same bearings from the same moving sensor.

Stone Soup's ``ExtendedKalmanPredictor`` with two ``ConstantVelocity`` models (state ``[x, v_x, y, v_y]``) and its
``ExtendedKalmanUpdater`` (Joseph form, as ours) with a ``Cartesian2DToBearing`` model whose ``translation_offset``
is the UAV's position at each bearing, fed the measurements of one of our runs (the UAV's track and the bearings
from its ``trace.csv``). Stone Soup's model has no bias: the run is flown with the bias *known* (``p0_bias_std = 0``,
``q_bias_std = 0``: our filter's bias state stays at the true bias, with zero variance) and Stone Soup is given the
bearings with that bias subtracted, so both filters estimate the same four states from the same information. Stone
Soup's ``Cartesian2DToBearing`` takes its Jacobian by forward differences (steps of about 1e-8 relative), ours is
analytic: with Stone Soup's model the estimates agree to about 3e-6 relative, and with the same model given the
analytic Jacobian (a subclass overriding ``jacobian``, Stone Soup's extension point) to about 1e-13, which shows the
whole difference is the finite difference.
"""

from __future__ import annotations

import datetime

import numpy as np
import pytest

stonesoup = pytest.importorskip("stonesoup")

from stonesoup.models.measurement.nonlinear import Cartesian2DToBearing  # noqa: E402
from stonesoup.models.transition.linear import (  # noqa: E402
    CombinedLinearGaussianTransitionModel,
    ConstantVelocity,
)
from stonesoup.predictor.kalman import ExtendedKalmanPredictor  # noqa: E402
from stonesoup.types.angle import Bearing  # noqa: E402
from stonesoup.types.detection import Detection  # noqa: E402
from stonesoup.types.hypothesis import SingleHypothesis  # noqa: E402
from stonesoup.types.state import GaussianState, StateVector  # noqa: E402
from stonesoup.updater.kalman import ExtendedKalmanUpdater  # noqa: E402

from problems.bearing_tracking.ekf import TrackingEKF  # noqa: E402

from .helpers import fly  # noqa: E402

#: our state [x, y, v_x, v_y] in Stone Soup's order [x, v_x, y, v_y]
TO_STONESOUP = [0, 2, 1, 3]


class AnalyticBearing(Cartesian2DToBearing):
    """``Cartesian2DToBearing`` with the analytic Jacobian ``[-r_y / R^2, 0, r_x / R^2, 0]``."""

    def jacobian(self, state, **kwargs):
        x = np.asarray(state.state_vector, dtype=float).ravel()
        r_x, r_y = x[0] - self.translation_offset[0, 0], x[2] - self.translation_offset[1, 0]
        range_sq = r_x * r_x + r_y * r_y
        return np.array([[-r_y / range_sq, 0.0, r_x / range_sq, 0.0]])


@pytest.mark.parametrize(
    "model_class, rtol",
    [(Cartesian2DToBearing, 2e-5), (AnalyticBearing, 1e-10)],
    ids=["finite-difference-jacobian", "analytic-jacobian"],
)
def test_stonesoup_ekf_gives_our_estimates(model_class, rtol):
    problem, x0, result = fly(seed=3, duration=30.0, p0_bias_std=0.0, q_bias_std=0.0)
    trace = result.trace
    bearings = np.deg2rad(trace["bearing_meas"].to_numpy())
    uav = trace[["x_u", "y_u"]].to_numpy()
    assert x0[4] == problem.bias and problem.P0[4, 4] == 0.0

    ours = TrackingEKF(x0, problem.P0, problem.F, problem.Q, problem.noise_std)
    start = datetime.datetime(2026, 1, 1)
    cv = ConstantVelocity(problem.accel_psd)
    predictor = ExtendedKalmanPredictor(CombinedLinearGaussianTransitionModel([cv, cv]))
    updater = ExtendedKalmanUpdater(measurement_model=None, use_joseph_cov=True)
    order = np.ix_(TO_STONESOUP, TO_STONESOUP)
    state = GaussianState(StateVector(x0[TO_STONESOUP]), problem.P0[:4, :4][order], timestamp=start)
    for k, (z, (x_u, y_u)) in enumerate(zip(bearings, uav)):
        timestamp = start + datetime.timedelta(seconds=k * problem.dt)
        model = model_class(ndim_state=4, mapping=(0, 2), noise_covar=np.array([[problem.noise_std**2]]),
                                     translation_offset=StateVector([x_u, y_u]))
        detection = Detection(StateVector([Bearing(z - problem.bias)]), timestamp=timestamp, measurement_model=model)
        prediction = predictor.predict(state, timestamp=timestamp)
        state = updater.update(SingleHypothesis(prediction, detection))
        ours.update(z, x_u, y_u)
        # the run's own estimates are this replay's (the trace holds the bearings in degrees: a rounding apart)
        np.testing.assert_allclose(ours.x[:4], trace.loc[k, ["x_hat", "y_hat", "vx_hat", "vy_hat"]].to_numpy(),
                                   rtol=1e-9, atol=1e-9)
        theirs_x = np.asarray(state.state_vector, dtype=float).ravel()
        theirs_P = np.asarray(state.covar, dtype=float)
        np.testing.assert_allclose(ours.x[:4][TO_STONESOUP], theirs_x, rtol=rtol)
        # covariance entries near zero (cross terms) compared on the scale of the diagonal
        np.testing.assert_allclose(ours.P[:4, :4][order], theirs_P, rtol=rtol, atol=rtol * np.abs(np.diag(theirs_P)).min())
        assert ours.x[4] == problem.bias and ours.P[4, 4] == 0.0
        ours.predict()
    # the filters moved: the estimate converged from its prior, so agreement is not agreement at the start alone
    assert trace["pos_err"].iloc[-1] < 0.5 * trace["pos_err"].iloc[0] or trace["pos_err"].iloc[-1] < 5.0


@pytest.mark.parametrize("dt", [0.1, 2.0])
def test_transition_and_process_noise_are_stonesoups_constant_velocity(dt):
    from problems.bearing_tracking.motion import cv_process_noise, cv_transition

    cv = ConstantVelocity(0.3)
    model = CombinedLinearGaussianTransitionModel([cv, cv])
    interval = datetime.timedelta(seconds=dt)
    order = np.ix_(TO_STONESOUP, TO_STONESOUP)
    np.testing.assert_allclose(cv_transition(dt)[order], model.matrix(time_interval=interval), rtol=1e-14)
    np.testing.assert_allclose(cv_process_noise(dt, 0.3)[order], model.covar(time_interval=interval), rtol=1e-14)
