"""The reference ("true") Pareto front of a step problem, for GD, IGD, IGD+ and hypervolume (paper sec. 5.5;
docs/model.md, "Reference front").

The objectives do not depend on delta and the CBF constraint only loosens as delta grows, so the exact front
is the non-dominated feasible set over ``(V, omega)`` at the largest allowed delta (or at the fixed delta
when delta is not optimized). It is approximated by a dense ``n_grid x n_grid`` grid over the ``(V, omega)``
box (401 x 401 by default), evaluated on the step problem and filtered for feasibility and non-dominance.

Resolution: grid spacing ``(v_max - v_min) / (n_grid - 1)`` m/s and ``(omega_max - omega_min) / (n_grid - 1)``
rad/s, recorded in the run's metrics as ``front_grid_dv`` and ``front_grid_domega_deg``.

Cost (about 5 ms per front for 401 x 401 on one core): the grid is an outer product, so the step problem's
:meth:`~.step_problem.StepProblem.objectives` is called on broadcast axes and the trigonometry of the turn
runs on 401 values, not 160 801. The points are then picked in one compiled pass
(:mod:`.reference_front_kernels`): before the exact non-dominance filter (:mod:`harness.indicators.dominance`'s),
feasible points strictly dominated by the front of the every-4th-point subgrid are dropped; those points are
grid points too, so the result is the same set, only cheaper to find.
"""

from __future__ import annotations

import numpy as np

from harness.api import Front
from .step_problem import StepProblem, StepSettings

#: subgrid stride of the pre-filter
_COARSE_STRIDE = 4


class ReferenceFrontGrid:
    """A fixed decision grid over ``(V, omega)`` at the front's delta; :meth:`front` filters it per step."""

    def __init__(self, settings: StepSettings, n_grid: int = 401):
        self.settings = settings
        self.n_grid = int(n_grid)
        self.speeds = np.linspace(settings.v_min, settings.v_max, self.n_grid)
        self.turn_rates = np.linspace(settings.omega_min, settings.omega_max, self.n_grid)
        self.speed_step = float(self.speeds[1] - self.speeds[0])
        self.turn_rate_step = float(self.turn_rates[1] - self.turn_rates[0])

    @property
    def X(self) -> np.ndarray:
        """All grid points as decision vectors (rows ordered speed-major)."""
        return self.decision_vectors(np.arange(self.n_grid * self.n_grid))

    def decision_vectors(self, flat_index: np.ndarray) -> np.ndarray:
        """Decision vectors of grid points given by flat (speed-major) index."""
        columns = [self.speeds[flat_index // self.n_grid], self.turn_rates[flat_index % self.n_grid]]
        if self.settings.n_var == 3:
            columns.append(np.full(len(flat_index), self.settings.front_delta))
        return np.column_stack(columns)

    def front(self, problem: StepProblem) -> Front:
        """Non-dominated feasible grid points of ``problem`` (possibly empty)."""
        from . import reference_front_kernels

        f1, f2, g1, g2 = problem.objectives(self.speeds[:, None], self.turn_rates[None, :], self.settings.front_delta)
        g1 = np.ascontiguousarray(np.broadcast_to(g1, (1, self.n_grid))[0], dtype=float)  # by turn rate only
        index, ok = reference_front_kernels.front_indices(f1, f2, g1, g2, _COARSE_STRIDE)
        if not ok:
            raise ValueError("the reference front's objectives are NaN: the step's state is not finite")
        F = np.column_stack([f1.ravel()[index], f2.ravel()[index]])
        G = np.column_stack([g1[index % self.n_grid], g2.ravel()[index]])
        return Front(self.decision_vectors(index), F, G)
