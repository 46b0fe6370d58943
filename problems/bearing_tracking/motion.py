"""The target's constant-velocity motion (docs/bearing_tracking.md, "Target motion").

State ``s = [x, y, v_x, v_y]`` (m, m, m/s, m/s). Over an interval ``T`` (s) the position integrates the velocity
and the velocity takes a white-noise acceleration of power spectral density ``q`` (m^2/s^3) on each axis:

    ``s_(k+1) = F(T) s_k + w_k``,   ``F(T) = [[I, T I], [0, I]]``,
    ``w_k ~ N(0, Q(T))``,   ``Q(T) = q [[T^3/3 I, T^2/2 I], [T^2/2 I, T I]]``

(Bar-Shalom, Li, Kirubarajan 2001, sec. 6.2.2, the continuous white-noise acceleration model; Stone Soup's
``ConstantVelocity`` per axis). The filter's state appends the bearing bias ``b`` (rad), which is constant:
:func:`transition` and :func:`process_noise` take the bias's own random-walk variance per step.
"""

from __future__ import annotations

import numpy as np

#: the indices of position, velocity and bias in the filter's state ``[x, y, v_x, v_y, b]``
POSITION, VELOCITY, BIAS = slice(0, 2), slice(2, 4), 4


def cv_transition(dt: float) -> np.ndarray:
    """``F(T)`` (4, 4) of ``[x, y, v_x, v_y]`` over ``dt`` s."""
    F = np.eye(4)
    F[0, 2] = F[1, 3] = dt
    return F


def cv_process_noise(dt: float, accel_psd: float) -> np.ndarray:
    """``Q(T)`` (4, 4) of ``[x, y, v_x, v_y]``: white-noise acceleration of density ``accel_psd`` (m^2/s^3)."""
    per_axis = accel_psd * np.array([[dt**3 / 3.0, dt**2 / 2.0], [dt**2 / 2.0, dt]])
    Q = np.zeros((4, 4))
    Q[np.ix_([0, 2], [0, 2])] = per_axis
    Q[np.ix_([1, 3], [1, 3])] = per_axis
    return Q


def transition(dt: float) -> np.ndarray:
    """The filter's ``F`` (5, 5) of ``[x, y, v_x, v_y, b]``: constant velocity, constant bias."""
    F = np.eye(5)
    F[:4, :4] = cv_transition(dt)
    return F


def process_noise(dt: float, accel_psd: float, bias_var: float = 0.0) -> np.ndarray:
    """The filter's ``Q`` (5, 5): :func:`cv_process_noise` and the bias's variance per step (rad^2)."""
    Q = np.zeros((5, 5))
    Q[:4, :4] = cv_process_noise(dt, accel_psd)
    Q[BIAS, BIAS] = bias_var
    return Q


def target_track(rng: np.random.Generator, s0, dt: float, accel_psd: float, n_steps: int) -> np.ndarray:
    """The true target states ``(n_steps, 4)`` at ``t_k = k dt`` from ``s0``, with the process noise drawn up front
    (``n_steps - 1`` draws of ``w_k``, so one seed gives every optimizer the same target)."""
    chol = np.linalg.cholesky(cv_process_noise(dt, accel_psd)) if accel_psd > 0 else np.zeros((4, 4))
    w = rng.standard_normal((max(n_steps - 1, 0), 4)) @ chol.T
    F = cv_transition(dt)
    states = np.empty((n_steps, 4))
    states[0] = s0
    for k in range(1, n_steps):
        states[k] = F @ states[k - 1] + w[k - 1]
    return states
