"""The reference ("true") Pareto front of a step problem, for GD, IGD, IGD+ and hypervolume (SPEC sec. 4).

The objectives do not depend on delta and the CBF constraint only loosens as delta grows, so the exact front
is the non-dominated feasible set over ``(V, omega)`` at the largest allowed delta (or at the fixed delta
when delta is not optimized). It is approximated by a dense ``n_grid x n_grid`` grid over the ``(V, omega)``
box (401 x 401 by default), evaluated on the step problem and filtered for feasibility and non-dominance.

Resolution: grid spacing ``(v_max - v_min) / (n_grid - 1)`` m/s and ``(omega_max - omega_min) / (n_grid - 1)``
rad/s, recorded in the run's metrics as ``front_grid_dv`` and ``front_grid_domega_deg``.

Cost (about 5 ms per front for 401 x 401 on one core): the grid is an outer product, so the step problem's
:meth:`~.step_problem.StepProblem.objectives` is called on broadcast axes and the trigonometry of the turn
runs on 401 values, not 160 801. Before the exact non-dominance filter (moocore), feasible points strictly
dominated by the front of the every-4th-point subgrid are dropped; those points are grid points too, so
the result is the same set, only cheaper to find.
"""

from __future__ import annotations

import numpy as np

from harness.api import Front
from harness.dominance import nondominated_mask

from .step_problem import StepProblem, StepSettings

#: subgrid stride of the pre-filter
_COARSE_STRIDE = 4


def _dominated_by_staircase(F: np.ndarray, stairs: np.ndarray) -> np.ndarray:
    """Rows of ``F`` strictly dominated (no worse in f1, strictly worse in f2) by a point of a 2-D front.

    ``stairs`` is a non-dominated set sorted by f1, so its f2 decreases; the member with the largest
    ``f1 <= F[i, 0]`` has the smallest f2 among all members no worse in f1.
    """
    position = np.searchsorted(stairs[:, 0], F[:, 0], side="right") - 1
    has_step = position >= 0
    best_f2 = np.where(has_step, stairs[np.maximum(position, 0), 1], np.inf)
    return F[:, 1] > best_f2


class ReferenceFrontGrid:
    """A fixed decision grid over ``(V, omega)`` at the front's delta; :meth:`front` filters it per step."""

    def __init__(self, settings: StepSettings, n_grid: int = 401):
        self.settings = settings
        self.n_grid = int(n_grid)
        self.speeds = np.linspace(settings.v_min, settings.v_max, self.n_grid)
        self.turn_rates = np.linspace(settings.omega_min, settings.omega_max, self.n_grid)
        self.speed_step = float(self.speeds[1] - self.speeds[0])
        self.turn_rate_step = float(self.turn_rates[1] - self.turn_rates[0])
        coarse = np.zeros((self.n_grid, self.n_grid), dtype=bool)
        coarse[::_COARSE_STRIDE, ::_COARSE_STRIDE] = True
        self._coarse = coarse.ravel()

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
        f1, f2, g1, g2 = problem.objectives(self.speeds[:, None], self.turn_rates[None, :], self.settings.front_delta)
        feasible = (g2 <= 0.0) & (g1 <= 0.0)  # g1 depends on the turn rate only: (1, n) against (n, n)
        index = np.flatnonzero(feasible)
        F = np.column_stack([f1.ravel()[index], f2.ravel()[index]])
        coarse = self._coarse[index]
        if coarse.any():
            stairs = F[coarse][nondominated_mask(F[coarse])]
            stairs = stairs[np.argsort(stairs[:, 0], kind="stable")]
            kept = ~_dominated_by_staircase(F, stairs)
            index, F = index[kept], F[kept]
        keep = nondominated_mask(F)
        index, F = index[keep], F[keep]
        g1_all = np.broadcast_to(g1, f1.shape).ravel()
        G = np.column_stack([g1_all[index], g2.ravel()[index]])
        return Front(self.decision_vectors(index), F, G)
