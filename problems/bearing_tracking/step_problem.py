"""The per-step problem of the tracking loop (docs/bearing_tracking.md, "The per-step problem"): the stationary
loop's objectives and CBF (:mod:`problems.bearing_only.step_problem`) in the target's frame.

Decision vector ``x = (V, omega, delta)`` (m/s, rad/s, 1/s; ``(V, omega)`` when delta is fixed), the same box,
horizon, integrator and budget (:class:`problems.bearing_only.step_problem.StepSettings`). Given the UAV state
``(p_U, theta)``, the planner's target point ``p_tilde`` and its velocity estimate ``v_tilde``, with
``T = N_h dt`` and the UAV's displacement ``V d(omega)`` and heading ``theta'`` from
:func:`problems.bearing_only.kinematics.unit_speed_step`:

- relative position and the UAV's velocity relative to the target at the end of the horizon,
  ``r' = p_tilde + v_tilde T - (p_U + V d)``, ``u' = V [cos theta', sin theta'] - v_tilde``;
- ``f1 = |r'| - R_safe`` (m) and ``f2 = | |lambda_r'| - pi/2 |`` (rad), ``lambda_r'`` the angle from ``u'`` to
  ``r'``: the separation angle of the observability matrix in the target's frame (:func:`relative_geometry`);
- ``G1 = -(dB/dt + delta B) / (R^2 V^2)`` with ``B = (r x u)^2`` at the current state (:func:`cbf_margin`) and
  ``G2 = R_safe - |r'|``; ``G <= 0`` is feasible.

With ``v_tilde = 0`` each is the stationary loop's (tests/test_bearing_tracking.py).
"""

from __future__ import annotations

import numpy as np

from problems.bearing_only.geometry import wrap
from problems.bearing_only.kinematics import unit_speed_step
from problems.bearing_only.step_problem import StepProblem, StepSettings


def relative_geometry(r_x, r_y, u_x, u_y):
    """Range ``R`` (m), relative speed ``W = |u|`` (m/s) and relative separation ``lambda_r`` (rad, the angle from
    ``u`` to ``r``) of the target at ``r = p_T - p_U`` seen by a UAV moving at ``u = v_U - v_T`` relative to it.

    In the target's frame the bearing's first Lie derivative is ``W sin(lambda_r) / R``: the observability matrix
    of :mod:`problems.bearing_only.observability` with ``V -> W`` and ``lambda -> lambda_r``."""
    range_ = np.hypot(r_x, r_y)
    speed = np.hypot(u_x, u_y)
    separation = wrap(np.arctan2(r_y, r_x) - np.arctan2(u_y, u_x))
    return range_, speed, separation


def barrier(r_x, r_y, u_x, u_y):
    """``B = (r x u)^2`` (m^4/s^2): ``(R V sin lambda)^2`` for a stationary target; zero when the UAV moves along
    the line of sight in the target's frame."""
    return np.square(r_x * u_y - r_y * u_x)


def cbf_margin(r_x, r_y, cos_heading, sin_heading, speed, v_tx, v_ty, turn_rate, delta):
    """``(dB/dt + delta B) / (R^2 V^2)`` (1/s), feasible when ``>= 0``; broadcasts.

    With ``u = V [cos theta, sin theta] - v_T``, ``c = r x u`` and a constant-velocity target, ``dc/dt = r x du/dt =
    V omega (r . [cos theta, sin theta])``, so ``dB/dt = 2 c V omega R cos(lambda)``; for ``v_T = 0`` this is
    :func:`problems.bearing_only.cbf.cbf_margin`."""
    u_x, u_y = speed * cos_heading - v_tx, speed * sin_heading - v_ty
    cross = r_x * u_y - r_y * u_x
    along = r_x * cos_heading + r_y * sin_heading
    range_sq = r_x * r_x + r_y * r_y
    return delta * cross * cross / (range_sq * speed * speed) + 2.0 * cross * turn_rate * along / (range_sq * speed)


class TrackingStepProblem(StepProblem):
    """One control step's problem at UAV state ``(x, y, theta)`` toward the planner's moving target: the stationary
    step problem (its current ``range`` and ``separation`` relative to ``p_tilde``) with the target's velocity."""

    def __init__(self, settings: StepSettings, x: float, y: float, theta: float, target_x: float, target_y: float,
                 target_vx: float, target_vy: float):
        super().__init__(settings, x, y, theta, target_x, target_y)
        self.target_vx, self.target_vy = float(target_vx), float(target_vy)
        self.r_x, self.r_y = self.target_x - self.x, self.target_y - self.y

    def objectives(self, speed, turn_rate, delta):
        """``(f1, f2, G1, G2)`` of controls given as broadcastable arrays."""
        s = self.settings
        d_x, d_y, cos1, sin1 = unit_speed_step(self._cos_theta, self._sin_theta, turn_rate, s.dt, s.horizon, s.integrator)
        duration = s.horizon * s.dt
        r_x = self.r_x + self.target_vx * duration - speed * d_x
        r_y = self.r_y + self.target_vy * duration - speed * d_y
        u_x, u_y = speed * cos1 - self.target_vx, speed * sin1 - self.target_vy
        range1 = np.hypot(r_x, r_y)
        along, across = r_x * u_x + r_y * u_y, r_x * u_y - r_y * u_x
        # ||lambda_r'| - pi/2| = atan2(|cos|, |sin|); no relative motion (u' = 0) is the unobservable extreme, pi/2
        f2 = np.where((along == 0.0) & (across == 0.0), 0.5 * np.pi, np.arctan2(np.abs(along), np.abs(across)))
        g1 = -cbf_margin(self.r_x, self.r_y, self._cos_theta, self._sin_theta, speed, self.target_vx, self.target_vy,
                         turn_rate, delta)
        return range1 - s.r_safe, f2, g1, s.r_safe - range1

    def evaluate(self, X):
        """``F, G`` of the rows of ``X`` by :meth:`objectives` (numpy; the stationary compiled kernel is for its own
        objectives)."""
        return self.evaluate_numpy(X)

    def margin(self, turn_rate: float, delta: float, speed: float) -> float:
        """CBF margin (>= 0 feasible) of a control in this problem's (the planner's) geometry; the speed matters at a
        moving target."""
        return float(cbf_margin(self.r_x, self.r_y, self._cos_theta, self._sin_theta, speed, self.target_vx,
                                self.target_vy, turn_rate, delta))
