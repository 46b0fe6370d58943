"""The per-step multi-objective problem every optimizer plugin sees (paper eq. 32; docs/model.md, "The per-step
problem").

Decision vector ``x = (V, omega, delta)``: speed (m/s), turn rate (rad/s) and CBF attenuation rate (1/s).
When delta is fixed by the configuration it is not a decision variable and ``x = (V, omega)``.

Given the UAV state ``(p_U, theta)`` and the planner's target point ``p_tilde``:

- the next state ``(p_U', theta')`` comes from :func:`.kinematics.propagate` over ``horizon`` steps holding
  ``(V, omega)`` (eq. 32 states no time: the literal reading is 1 step, the problem's default 50; a [switch],
  docs/model.md, "Planning horizon");
- ``f1 = R' - R_safe`` (m) and ``f2 = | |lambda'| - pi/2 |`` (rad), both relative to ``p_tilde``; reading
  (docs/model.md, "Objectives"): the printed ``abs(lambda) - pi/2`` would drive lambda to 0, the unobservable case;
- ``G1 = omega sin(2 lambda) - delta sin^2(lambda)`` (the CBF of :mod:`.cbf` at the current state) and
  ``G2 = R_safe - R'`` (m); ``G <= 0`` is feasible.

A :class:`StepSettings` is validated once per episode; each step's :class:`StepProblem` only copies its
fields, so building one per step costs next to nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from harness.api import MOProblem, validated_bounds
from harness.budget import validated_budget

from .cbf import cbf_margin
from .geometry import wrap
from .kinematics import INTEGRATORS, propagate, unit_speed_step

_kernels = None  # .step_kernels, imported at the first evaluation (numba's import is not paid at start-up)


@dataclass(frozen=True)
class StepSettings:
    """What does not change between steps: bounds (SI units, rad), safe range, integrator, horizon and the
    evaluation budget of each step's optimizer call (``max_evals``; ``None``: the optimizer's own settings)."""

    v_min: float
    v_max: float
    omega_min: float
    omega_max: float
    delta_min: float
    delta_max: float
    fixed_delta: float | None
    r_safe: float
    dt: float
    horizon: int = 1
    integrator: str = "exact"
    max_evals: int | None = None

    def __post_init__(self):
        if self.integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {self.integrator!r}")
        object.__setattr__(self, "max_evals", validated_budget(self.max_evals))
        # what the compiled evaluation takes, derived once per episode rather than at every call
        object.__setattr__(self, "integrator_code", INTEGRATORS.index(self.integrator))
        object.__setattr__(self, "kernel_delta", 0.0 if self.fixed_delta is None else float(self.fixed_delta))
        if self.fixed_delta is None:
            xl, xu = [self.v_min, self.omega_min, self.delta_min], [self.v_max, self.omega_max, self.delta_max]
        else:
            xl, xu = [self.v_min, self.omega_min], [self.v_max, self.omega_max]
        # validated once, here, not for each step's problem
        xl, xu = validated_bounds(len(xl), xl, xu)
        object.__setattr__(self, "xl", xl)
        object.__setattr__(self, "xu", xu)

    @property
    def n_var(self) -> int:
        return 3 if self.fixed_delta is None else 2

    @property
    def front_delta(self) -> float:
        """The delta at which the reference front is exact: the largest allowed, or the fixed value."""
        return self.delta_max if self.fixed_delta is None else self.fixed_delta


class StepProblem(MOProblem):
    """One control step's problem at UAV state ``(x, y, theta)`` toward the planner's target point.

    ``separation`` (rad) and ``range`` (m) are the current ones relative to that point.
    """

    n_obj = 2
    n_ieq = 2

    def __init__(self, settings: StepSettings, x: float, y: float, theta: float, target_x: float, target_y: float):
        # bounds were validated in StepSettings; MOProblem.__init__ is skipped on purpose (hot path)
        self.settings = settings
        self.n_var = settings.n_var
        self.xl, self.xu = settings.xl, settings.xu
        self.max_evals = settings.max_evals
        self.x, self.y, self.theta = float(x), float(y), float(theta)
        self.target_x, self.target_y = float(target_x), float(target_y)
        self.range = float(np.hypot(target_x - x, target_y - y))
        self.bearing = float(np.arctan2(target_y - y, target_x - x))
        self.separation = float(wrap(self.bearing - theta))
        self._sin2_sep = float(np.sin(2.0 * self.separation))
        self._sin_sq_sep = float(np.sin(self.separation) ** 2)
        self._cos_theta, self._sin_theta = float(np.cos(theta)), float(np.sin(theta))

    def next_state(self, X: np.ndarray):
        """Predicted ``(x', y', theta')`` of each row of ``X``."""
        s = self.settings
        return propagate(self.x, self.y, self.theta, X[:, 0], X[:, 1], s.dt, s.horizon, s.integrator)

    def objectives(self, speed, turn_rate, delta):
        """``(f1, f2, G1, G2)`` of controls given as broadcastable arrays (the grid passes an outer product)."""
        s = self.settings
        d_x, d_y, cos1, sin1 = unit_speed_step(
            self._cos_theta, self._sin_theta, turn_rate, s.dt, s.horizon, s.integrator
        )
        # r' = r - V d in the frame of the next heading: along = R' cos(lambda'), across = R' sin(lambda');
        # the terms that depend on the turn rate only are formed before V multiplies in
        r_x, r_y = self.target_x - self.x, self.target_y - self.y
        along = (r_x * cos1 + r_y * sin1) - speed * (d_x * cos1 + d_y * sin1)
        across = (r_y * cos1 - r_x * sin1) - speed * (d_y * cos1 - d_x * sin1)
        range1 = np.hypot(along, across)
        # ||lambda'| - pi/2| = atan2(|cos lambda'|, |sin lambda'|): exact, no angle wrapping needed
        f2 = np.arctan2(np.abs(along), np.abs(across))
        g1 = turn_rate * self._sin2_sep - delta * self._sin_sq_sep
        return range1 - s.r_safe, f2, g1, s.r_safe - range1

    def evaluate_numpy(self, X):
        """``F, G`` of the rows of ``X`` by :meth:`objectives`: the numpy form the compiled :meth:`evaluate` is
        tested against (``tests/bearing_only/test_step_kernels.py``, ``benchmarks/step_evaluation.py``)."""
        X = np.asarray(X, dtype=float)
        delta = X[:, 2] if self.settings.fixed_delta is None else self.settings.fixed_delta
        f1, f2, g1, g2 = self.objectives(X[:, 0], X[:, 1], delta)
        return np.column_stack((f1, f2)), np.column_stack((g1, g2))

    def evaluate(self, X):
        """``F, G`` of the rows of ``X``: :meth:`objectives` compiled (:mod:`.step_kernels`, bit for bit the same)."""
        global _kernels
        if _kernels is None:
            from . import step_kernels as _kernels
        s = self.settings
        return _kernels.evaluate_rows(
            np.ascontiguousarray(X, dtype=float), s.kernel_delta, s.fixed_delta is not None, self.x, self.y,
            self._cos_theta, self._sin_theta, self.target_x, self.target_y, self._sin2_sep, self._sin_sq_sep,
            s.r_safe, s.dt, s.horizon, s.integrator_code,
        )

    #: the reference-front grid of a step whose front is scored (set by the episode); None: no reference
    front_grid = None
    _front = None

    def reference(self):
        """The reference front of this step (:mod:`.reference_front`, a ``Front``), computed once, or ``None``
        when the episode scores no front at this step."""
        if self._front is None and self.front_grid is not None:
            self._front = self.front_grid.front(self)
        return self._front

    def has_reference_front(self) -> bool:
        return self.front_grid is not None

    def reference_front(self) -> np.ndarray | None:
        """The reference front's objectives (the framework's anytime quality), ``None`` at a step not scored."""
        front = self.reference()
        return None if front is None else front.F

    def margin(self, turn_rate: float, delta: float) -> float:
        """CBF margin (>= 0 feasible) of a control in this problem's (the planner's) geometry."""
        return float(cbf_margin(self.separation, turn_rate, delta))
