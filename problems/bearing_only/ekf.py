"""Extended Kalman filter on ``X = [x_t, y_t, b]`` (target position in m, bearing bias in rad); paper eq. 2-3 and
sec. 5.1; docs/model.md, "Estimator".

- Stationary target: ``Phi = I``, so the prediction is ``P- = P + Q`` and the state does not move.
- Measurement ``h(X) = atan2(y_t - y_U, x_t - x_U) + b``, Jacobian
  ``H = [-r_y / R^2, r_x / R^2, 1]`` at the predicted estimate; innovation ``nu = wrap(z - h(X-))``.
- ``S = H P- H^T + sigma^2``, ``K = P- H^T / S``; the covariance update is in Joseph form,
  ``P = (I - K H) P- (I - K H)^T + sigma^2 K K^T``, which stays symmetric positive definite under rounding.

Reading (docs/model.md, "The EKF input (eq. 50)"): the filter always runs on the raw bearing ``h`` (which
carries ``+ b``); the modes differ only in what guidance sees (see :mod:`.episode`). Feeding ``h - b_hat``
instead, the literal eq. 50, is the [switch] ``ekf_input: compensated``; it double-counts the bias.
"""

from __future__ import annotations

import numpy as np

from .geometry import wrap


def measurement_jacobian(x_target, y_target, x_uav, y_uav) -> np.ndarray:
    """``dh / d[x_t, y_t, b]`` (1/m, 1/m, 1) at a target position seen from the UAV."""
    r_x, r_y = x_target - x_uav, y_target - y_uav
    range_sq = r_x * r_x + r_y * r_y
    return np.array([-r_y / range_sq, r_x / range_sq, 1.0])


def predicted_bearing(state: np.ndarray, x_uav: float, y_uav: float) -> float:
    """``h(X)`` without noise (rad): bearing of the estimated target plus the estimated bias."""
    return float(np.arctan2(state[1] - y_uav, state[0] - x_uav) + state[2])


def joseph_update(x, P, H, innovation: float, noise_var: float, eye) -> tuple[np.ndarray, np.ndarray, float]:
    """The Kalman update of a scalar measurement: ``(x + K nu, Joseph-form P, S)`` from the predicted ``x``, ``P``,
    the Jacobian row ``H``, the innovation ``nu``, the noise variance and the identity of ``P``'s size."""
    PH = P @ H
    S = float(H @ PH) + noise_var
    K = PH / S
    A = eye - np.outer(K, H)
    return x + K * innovation, A @ P @ A.T + noise_var * np.outer(K, K), S


class BearingBiasEKF:
    """The filter's state ``x`` (3,) and covariance ``P`` (3, 3); one :meth:`step` per measurement.

    Parameters
    ----------
    x0 : initial estimate ``[x_t (m), y_t (m), b (rad)]``.
    P0 : initial covariance (m^2, rad^2).
    Q : process noise covariance added at every prediction.
    noise_std : measurement noise standard deviation (rad).
    """

    def __init__(self, x0, P0, Q, noise_std: float):
        self.x = np.array(x0, dtype=float)
        self.P = np.array(P0, dtype=float)
        self.Q = np.array(Q, dtype=float)
        self.noise_var = float(noise_std) ** 2
        self._eye = np.eye(3)
        self.last_innovation = 0.0
        self.last_innovation_var = 0.0

    def step(self, z: float, x_uav: float, y_uav: float) -> None:
        """Predict one sampling interval, then update with the bearing ``z`` (rad) taken from ``(x_uav, y_uav)``."""
        P = self.P + self.Q
        H = measurement_jacobian(self.x[0], self.x[1], x_uav, y_uav)
        innovation = float(wrap(z - predicted_bearing(self.x, x_uav, y_uav)))
        self.x, self.P, S = joseph_update(self.x, P, H, innovation, self.noise_var, self._eye)
        self.last_innovation = innovation
        self.last_innovation_var = S
