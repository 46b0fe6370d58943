"""Posterior Cramer-Rao lower bound along the flown trajectory (Tichavsky, Muravchik, Nehorai 1998); docs/model.md,
"Posterior Cramer-Rao bound".

For the random-walk model the EKF assumes (``Phi = I``, process noise ``Q``) and a scalar bearing with
noise ``sigma``, the information recursion is

    ``J_(k+1) = (Q + J_k^-1)^-1 + H_(k+1)^T H_(k+1) / sigma^2``,  ``J_0 = P0^-1``,

with ``H`` evaluated at the *true* target. By the matrix inversion lemma ``C = J^-1`` obeys the Kalman
covariance recursion at the true state, ``C- = C + Q``, ``C = C- - C- H^T H C- / (H C- H^T + sigma^2)``,
which needs no matrix inverse; that is what is computed. The bound on the position RMSE at a step is
``sqrt(trace(C[0:2, 0:2]))`` (m).
"""

from __future__ import annotations

import numpy as np

from .ekf import measurement_jacobian


def information_update(C, H, noise_var: float) -> np.ndarray:
    """``(C^-1 + H^T H / sigma^2)^-1`` by the matrix inversion lemma: one scalar measurement's information added
    to the bound's covariance ``C`` (no matrix inverse)."""
    CH = C @ H
    return C - np.outer(CH, CH) / (float(H @ CH) + noise_var)


class PosteriorCRLB:
    """The bound's covariance ``C = J^-1`` (3, 3); one :meth:`step` per measurement."""

    def __init__(self, P0, Q, noise_std: float):
        self.C = np.array(P0, dtype=float)
        self.Q = np.array(Q, dtype=float)
        self.noise_var = float(noise_std) ** 2

    def step(self, x_target: float, y_target: float, x_uav: float, y_uav: float) -> None:
        """Add one sampling interval and one bearing taken from ``(x_uav, y_uav)`` of the true target."""
        C = self.C + self.Q
        self.C = information_update(C, measurement_jacobian(x_target, y_target, x_uav, y_uav), self.noise_var)

    @property
    def position_bound(self) -> float:
        """Lower bound (m) on the RMSE of the target position estimate."""
        return float(np.sqrt(self.C[0, 0] + self.C[1, 1]))

    @property
    def information(self) -> np.ndarray:
        """The Fisher information matrix ``J`` (its inverse is the bound)."""
        return np.linalg.inv(self.C)
