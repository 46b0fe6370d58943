"""Extended Kalman filter on ``X = [x_t, y_t, v_x, v_y, b]`` (m, m, m/s, m/s, rad); docs/bearing_tracking.md,
"Estimator".

- Prediction over ``dt``: ``X- = F X``, ``P- = F P F^T + Q`` (:mod:`.motion`).
- Update with a bearing ``z`` taken from the UAV at ``p_U``: the stationary loop's measurement model, Jacobian and
  Joseph-form update (:mod:`problems.bearing_only.ekf`), with the Jacobian row placed on the position and the
  bias, ``H = [-r_y / R^2, r_x / R^2, 0, 0, 1]``; the bearing does not depend on the velocity.

The filter holds the *prior* of the next measurement: :meth:`update` at step ``k``, then :meth:`predict` to
``k + 1``; the first prior is ``X0, P0`` at ``t = 0``.
"""

from __future__ import annotations

import numpy as np

from problems.bearing_only.ekf import joseph_update, measurement_jacobian, predicted_bearing
from problems.bearing_only.geometry import wrap

from .motion import BIAS, POSITION

#: where the stationary model's ``[x_t, y_t, b]`` sit in the tracking state
STATIC_INDICES = np.array([0, 1, BIAS])


def tracking_jacobian(state: np.ndarray, x_uav: float, y_uav: float) -> np.ndarray:
    """``dh / d[x_t, y_t, v_x, v_y, b]`` (5,) at ``state``'s target position seen from the UAV."""
    H = np.zeros(5)
    H[STATIC_INDICES] = measurement_jacobian(state[0], state[1], x_uav, y_uav)
    return H


class TrackingEKF:
    """The filter's state ``x`` (5,) and covariance ``P`` (5, 5).

    Parameters
    ----------
    x0, P0 : the prior at ``t = 0`` (m, m/s, rad and their squares).
    F, Q : the transition and process noise of one step (:func:`.motion.transition`, :func:`.motion.process_noise`).
    noise_std : measurement noise standard deviation (rad).
    """

    def __init__(self, x0, P0, F, Q, noise_std: float):
        self.x = np.array(x0, dtype=float)
        self.P = np.array(P0, dtype=float)
        self.F, self.Q = np.array(F, dtype=float), np.array(Q, dtype=float)
        self.noise_var = float(noise_std) ** 2
        self._eye = np.eye(5)
        self.last_innovation = 0.0
        self.last_innovation_var = 0.0

    def update(self, z: float, x_uav: float, y_uav: float) -> None:
        """The update with the bearing ``z`` (rad) taken from ``(x_uav, y_uav)``."""
        H = tracking_jacobian(self.x, x_uav, y_uav)
        innovation = float(wrap(z - predicted_bearing(self.x[STATIC_INDICES], x_uav, y_uav)))
        self.x, self.P, S = joseph_update(self.x, self.P, H, innovation, self.noise_var, self._eye)
        self.last_innovation, self.last_innovation_var = innovation, S

    def predict(self) -> None:
        """One sampling interval ahead."""
        self.x = self.F @ self.x
        self.P = self.F @ self.P @ self.F.T + self.Q

    @property
    def position(self) -> np.ndarray:
        return self.x[POSITION]
