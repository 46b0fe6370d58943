"""The compiled (numba) form of :meth:`.step_problem.StepProblem.evaluate`: ``F`` and ``G`` of a batch of rows in
one pass, imported at the first evaluation (numba costs half a second to import; cached on disk, see
:mod:`harness.indicators.dominance_kernels`).

Why: an optimizer that evaluates a point or a finite-difference stencil at a time (SQP: about 650 calls of
1 to 4 rows a step) pays numpy's fixed cost per ufunc call about thirty times per call, more than the
arithmetic. The kernel performs the very operations of :func:`.kinematics.unit_speed_step` and
:meth:`.step_problem.StepProblem.objectives`, in the same order, with the same libm functions and no
fast-math, so its results are bit for bit numpy's wherever numpy's float64 sin, cos, arctan2 and hypot are the
C library's, as on every x86-64 CPU with AVX2 once the harness has pinned numpy's kernels (its own AVX-512
versions, which the harness turns off, may differ in the last bits; docs/archive.md, "Validity"; ``tests/bearing_only/test_step_kernels.py`` checks which and holds the forms to that). The numpy
form (``StepProblem.evaluate_numpy``) stays the one the reference-front grid broadcasts over.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from harness.compiled import announce

from .kinematics import INTEGRATORS

announce(__file__)

#: the integrator codes ``StepSettings.integrator_code`` passes: positions in ``kinematics.INTEGRATORS``
EXACT = INTEGRATORS.index("exact")


@njit(cache=True)
def evaluate_rows(X, fixed_delta, has_fixed_delta, x, y, cos_theta, sin_theta, target_x, target_y,
                  sin2_sep, sin_sq_sep, r_safe, dt, horizon, integrator):
    """``(F, G)`` of the rows of ``X`` (speed m/s, turn rate rad/s[, delta 1/s]); see ``StepProblem``.
    ``integrator``: ``EXACT``, else Euler."""
    n = X.shape[0]
    F = np.empty((n, 2))
    G = np.empty((n, 2))
    r_x, r_y = target_x - x, target_y - y
    duration = horizon * dt
    for i in range(n):
        speed, turn_rate = X[i, 0], X[i, 1]
        delta = fixed_delta if has_fixed_delta else X[i, 2]
        if integrator == EXACT:
            half_turn = 0.5 * turn_rate * duration
            s, c = np.sin(half_turn), np.cos(half_turn)
            chord = duration * (s / half_turn if half_turn != 0.0 else 1.0)
            cos_mid = cos_theta * c - sin_theta * s
            sin_mid = sin_theta * c + cos_theta * s
            d_x, d_y = chord * cos_mid, chord * sin_mid
            cos1, sin1 = cos_mid * c - sin_mid * s, sin_mid * c + cos_mid * s
        else:
            turn = turn_rate * dt
            cw, sw = np.cos(turn), np.sin(turn)
            d_x = d_y = 0.0
            cos1, sin1 = cos_theta, sin_theta
            for _ in range(horizon):
                d_x, d_y = d_x + dt * cos1, d_y + dt * sin1
                cos1, sin1 = cos1 * cw - sin1 * sw, sin1 * cw + cos1 * sw
        along = (r_x * cos1 + r_y * sin1) - speed * (d_x * cos1 + d_y * sin1)
        across = (r_y * cos1 - r_x * sin1) - speed * (d_y * cos1 - d_x * sin1)
        range1 = np.hypot(along, across)
        F[i, 0] = range1 - r_safe
        F[i, 1] = np.arctan2(np.abs(along), np.abs(across))
        G[i, 0] = turn_rate * sin2_sep - delta * sin_sq_sep
        G[i, 1] = r_safe - range1
    return F, G
