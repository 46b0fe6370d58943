"""The posterior Cramer-Rao bound with process noise (Tichavsky, Muravchik, Nehorai 1998), along the flown track at
the true target; docs/bearing_tracking.md, "Posterior Cramer-Rao bound".

For a linear-Gaussian transition ``X_(k+1) = F X_k + w_k``, ``w ~ N(0, Q)``, and a scalar bearing with additive
noise ``sigma``, the information recursion is

    ``J_(k+1) = (Q + F J_k^-1 F^T)^-1 + H_(k+1)^T H_(k+1) / sigma^2``

with ``H`` at the true state. The bound's covariance ``C = J^-1`` follows the Kalman recursion at the true state,
``C- = F C F^T + Q`` and the stationary loop's :func:`problems.bearing_only.crlb.information_update`, which needs no
inverse and allows a singular ``C`` (a state known exactly). ``J_0^-1 = P0`` is the prior before the first bearing.
"""

from __future__ import annotations

import numpy as np

from problems.bearing_only.crlb import information_update

from .ekf import tracking_jacobian
from .motion import BIAS, POSITION, VELOCITY


class TrackingPCRB:
    """The bound's covariance ``C`` (5, 5): :meth:`update` with each bearing, :meth:`predict` between them."""

    def __init__(self, P0, F, Q, noise_std: float):
        self.C = np.array(P0, dtype=float)
        self.F, self.Q = np.array(F, dtype=float), np.array(Q, dtype=float)
        self.noise_var = float(noise_std) ** 2

    def update(self, true_state: np.ndarray, x_uav: float, y_uav: float) -> None:
        """Add one bearing of the true state ``[x, y, v_x, v_y, b]`` taken from ``(x_uav, y_uav)``."""
        self.C = information_update(self.C, tracking_jacobian(true_state, x_uav, y_uav), self.noise_var)

    def predict(self) -> None:
        self.C = self.F @ self.C @ self.F.T + self.Q

    @property
    def position_bound(self) -> float:
        """Lower bound (m) on the RMSE of the target position."""
        return float(np.sqrt(np.trace(self.C[POSITION, POSITION])))

    @property
    def velocity_bound(self) -> float:
        """Lower bound (m/s) on the RMSE of the target velocity."""
        return float(np.sqrt(np.trace(self.C[VELOCITY, VELOCITY])))

    @property
    def bias_bound(self) -> float:
        """Lower bound (rad) on the RMSE of the bias."""
        return float(np.sqrt(self.C[BIAS, BIAS]))
