"""SQP: a multi-objective baseline from scalarised single-objective SLSQP runs (scipy).

The multi-objective problem is turned into ``n_points`` single-objective subproblems, each solved by
``scipy.optimize.minimize(method="SLSQP")`` from its own uniformly random start point, with the problem's
inequality constraints ``G <= 0`` passed to SLSQP as real constraints and the box as bounds:

- ``scalarization = "epsilon"`` (default): first one anchor per objective, ``min f_j``, started from the
  random start point best in ``f_j`` (least constraint violation first); then
  ``min f_1  s.t.  f_j <= eps_j`` for the other objectives, with ``eps`` swept evenly between the
  anchors' values of ``f_2`` (two objectives) or drawn uniformly in the anchors' ideal-nadir box (more).
- ``scalarization = "weighted_sum"``: ``min sum_j w_j f_j / s_j`` with ``w`` evenly spread over the
  simplex for two objectives (the two anchors included), anchors then Dirichlet(1) weights for more.

Objectives are divided by their spread ``s_j`` over the random start points, so that SLSQP's tolerance
means the same for every objective, and every subproblem adds ``augmentation * sum_j f_j / s_j`` (the
augmented epsilon-constraint method; default 0.01) so that its optimum is Pareto optimal and not merely
weakly Pareto optimal. The answer is the non-dominated set of the subproblems' final
iterates (feasible ones first, see :func:`optimizers.archive.constrained_archive_mask`).

Evaluation counting: SLSQP is given its gradients (objective and constraint Jacobians) by forward
differences computed here, in one batched ``problem.evaluate`` call per gradient (``n_var`` rows, or
``n_var + 1`` when the base point is new); function values and constraints at a point share one
evaluation through a cache. Every row SLSQP's iterations, line searches and differences need is thus
evaluated by ``problem.evaluate`` and seen by the runner's counter; nothing is evaluated outside it.

Budget: when the task sets one (``problem.max_evals``) it is spent exactly. The start points, the
subproblems' iterations, line searches and differences all count against it; the request that would pass
it is cut to what is left (those rows are evaluated), the subproblem under way ends at the last point SLSQP
was given a value at, and no further subproblem starts. When the sweep of ``n_points`` subproblems ends with
budget left (SLSQP stops early when it converges), further sweeps run from new random start points at random
epsilon levels (random weights for ``weighted_sum``) until the budget is spent: at the bearing-only problem's
1100 per step that is about 78 subproblems at horizon 1 (at the default 50 the budget ends inside the first
sweep, after about 31). Without a budget one sweep runs and the count varies from call to call: on the
3-variable step problem typically 650-750 per call (the 50 start points included).

Readings:

- Peng et al. (2024) give no algorithmic detail for their SQP beyond Table 4's "alpha = 1, rho = 0.5",
  read (docs/optimizers.md, "SQP") as the line search's initial step and backtracking factor. SLSQP (Kraft 1988)
  starts its line search at step 1 as well; it contracts by a safeguarded quadratic-interpolation factor
  in [0.1, 1) rather than a fixed 0.5, and scipy exposes neither, so they are not parameters here.
- Table 4's common "iteration time 10" is SLSQP's iteration limit per subproblem (``n_iter``);
  ``n_points = 50`` subproblems, one per slot of Table 4's archive of 50. A gradient method has no
  population, so ``pop_size`` has no counterpart.
- Warm start (``warm_start=true``, our addition): up to half the start points are the previous call's front
  (:mod:`optimizers.warm_start`), so the anchors and subproblems start from last step's answers.
- The search runs in the unit box (``x = xl + u (xu - xl)``) so that the difference step ``fd_step`` and
  SLSQP's steps are relative to each variable's range; points are clipped to the box before evaluation.
"""

from __future__ import annotations

import warnings

import numpy as np

from harness.api import Front, MOProblem, violation
from harness.checks import require
from optimizers.archive import constrained_archive_mask
from optimizers.warm_start import warm_seeds

SCALARIZATIONS = ("epsilon", "weighted_sum")


def scipy_minimize(*args, **kwargs):
    """``scipy.optimize.minimize``, imported at the first subproblem (building the plugin imports no scipy)."""
    from scipy.optimize import minimize

    return minimize(*args, **kwargs)


class _BudgetSpent(Exception):
    """The task's budget cannot pay for the evaluations asked for (what it could pay for was evaluated)."""


class _Evaluations:
    """Function values and forward-difference Jacobians in the unit box, every row through ``problem.evaluate``.

    Values are cached per point (a function value and the constraints at the same point cost one
    evaluation); Jacobians are cached for the last point asked. ``left`` is what is left of the task's
    budget (``None``: no budget); a request larger than that evaluates the rows it can pay for, sets
    ``spent`` and raises :class:`_BudgetSpent`, so that the budget is spent exactly and never exceeded.
    """

    def __init__(self, problem: MOProblem, fd_step: float):
        self.problem = problem
        self.xl, self.width = problem.xl, problem.xu - problem.xl
        self.fd_step = fd_step
        self.left: int | None = problem.max_evals
        self.spent = False
        self.values: dict[bytes, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self.last_value: bytes | None = None  # the last point whose value SLSQP was given
        self._jac_key: bytes | None = None
        self._jac: tuple[np.ndarray, np.ndarray] | None = None

    def evaluate(self, U: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Evaluate the unit-box points ``U (n, n_var)`` (inside the box) in one call; returns ``X, F, G`` and
        caches each row."""
        short = self.left is not None and len(U) > self.left
        if short:
            U = U[: self.left]
        if len(U):
            X = self.xl + U * self.width
            F, G = self.problem.evaluate(X)
            F, G = np.asarray(F, dtype=float), np.asarray(G, dtype=float)
            for u, x, f, g in zip(U, X, F, G):
                self.values[u.tobytes()] = (x, f, g)
            if self.left is not None:
                self.left -= len(U)
        if short:
            self.spent = True
            raise _BudgetSpent
        return X, F, G

    def evaluated(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``X, F, G`` of every point evaluated so far."""
        return tuple(np.array(column) for column in zip(*self.values.values()))

    @staticmethod
    def _in_box(u: np.ndarray) -> tuple[np.ndarray, bytes]:
        """``u`` clipped to the unit box (SLSQP can step a rounding error outside) and its cache key."""
        u = np.minimum(np.maximum(u, 0.0), 1.0)
        return u, u.tobytes()

    def at(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        key = u.tobytes()  # a point inside the box is its own key: no clipping on a cache hit
        if key not in self.values:
            u, key = self._in_box(u)
            if key not in self.values:
                self.evaluate(u[None, :])
        self.last_value = key
        return self.values[key]

    def jacobians(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(dF/du (n_obj, n_var), dG/du (n_ieq, n_var))`` by forward differences (backward at the upper bound)."""
        if u.tobytes() == self._jac_key:
            return self._jac
        u, key = self._in_box(u)
        if key == self._jac_key:
            return self._jac
        d = len(u)
        step = np.where(u + self.fd_step <= 1.0, self.fd_step, -self.fd_step)
        shifted = np.repeat(u[None, :], d, axis=0)
        shifted[np.arange(d), np.arange(d)] += step
        base_new = key not in self.values
        _, F, G = self.evaluate(np.vstack((u[None, :], shifted)) if base_new else shifted)
        if base_new:
            F, G = F[1:], G[1:]
        _, f0, g0 = self.values[key]
        self._jac_key = key
        self._jac = ((F - f0).T / step, (G - g0).T / step)
        return self._jac


class SQP:
    """Scalarised SLSQP from random start points.

    Parameters
    ----------
    n_points : number of scalarised subproblems (each with its own random start), >= 2.
    n_iter : SLSQP iteration limit per subproblem, >= 1.
    tol : SLSQP's ``ftol`` on the scaled objective, > 0.
    fd_step : forward-difference step in the unit box, in (0, 0.5).
    scalarization : ``"epsilon"`` (epsilon-constraint sweep) or ``"weighted_sum"``.
    augmentation : weight added to every scaled objective in every subproblem, in [0, 1) (augmented
        epsilon-constraint), so that solutions are Pareto optimal rather than weakly Pareto optimal.
    """

    def __init__(
        self,
        n_points: int = 50,
        n_iter: int = 10,
        tol: float = 1e-6,
        fd_step: float = 1.4901161193847656e-08,
        scalarization: str = "epsilon",
        augmentation: float = 1e-2,
    ):
        require(n_points >= 2, "n_points", f"must be >= 2, got {n_points}")
        require(n_iter >= 1, "n_iter", f"must be >= 1, got {n_iter}")
        require(tol > 0, "tol", f"must be > 0, got {tol}")
        require(0 < fd_step < 0.5, "fd_step", f"must be in (0, 0.5), got {fd_step}")
        require(
            scalarization in SCALARIZATIONS,
            "scalarization",
            f"must be one of {', '.join(SCALARIZATIONS)}, got {scalarization!r}",
        )
        require(0 <= augmentation < 1, "augmentation", f"must be in [0, 1), got {augmentation}")
        self.n_points = int(n_points)
        self.n_iter = int(n_iter)
        self.tol = float(tol)
        self.fd_step = float(fd_step)
        self.scalarization = scalarization
        self.augmentation = float(augmentation)

    def _solve(self, ev: _Evaluations, u0: np.ndarray, weights: np.ndarray, eps: np.ndarray | None, scale: np.ndarray):
        """One SLSQP run: ``min weights . F / scale`` s.t. ``G <= 0`` and ``F_j <= eps_j`` (``eps`` NaN = free)."""
        problem = ev.problem
        # every objective gets a small weight too, so that a subproblem's optimum is Pareto optimal rather
        # than only weakly (an anchor ``min f_1`` alone is indifferent to f_2 wherever f_1 is minimal)
        w = (weights + self.augmentation) / scale
        constraints = []
        if problem.n_ieq:
            constraints.append(
                {"type": "ineq", "fun": lambda u: -ev.at(u)[2], "jac": lambda u: -ev.jacobians(u)[1]}
            )
        bound = np.flatnonzero(np.isfinite(eps)) if eps is not None else np.zeros(0, dtype=int)
        if bound.size:
            constraints.append(
                {
                    "type": "ineq",
                    "fun": lambda u: (eps[bound] - ev.at(u)[1][bound]) / scale[bound],
                    "jac": lambda u: -ev.jacobians(u)[0][bound] / scale[bound, None],
                }
            )
        try:
            result = scipy_minimize(
                lambda u: float(ev.at(u)[1] @ w),
                u0,
                jac=lambda u: ev.jacobians(u)[0].T @ w,
                method="SLSQP",
                bounds=[(0.0, 1.0)] * problem.n_var,
                constraints=constraints,
                options={"maxiter": self.n_iter, "ftol": self.tol},
            )
        except _BudgetSpent:  # stopped by the budget: the last point SLSQP was given a value at, if any
            return ev.values[ev.last_value] if ev.last_value is not None else None
        return ev.at(result.x)

    #: the first start points are the previous call's front (optimizers.warm_start)
    supports_warm_start = True

    def minimize(self, problem: MOProblem, rng: np.random.Generator, warm_start: Front | None = None) -> Front:
        m = problem.n_obj
        n_runs = max(self.n_points, m)
        ev = _Evaluations(problem, self.fd_step)
        starts = rng.random((n_runs, problem.n_var))
        if warm_start is not None:  # the seeds in the unit box the search runs in
            width = problem.xu - problem.xl
            seeds = warm_seeds(Front(np.clip(warm_start.X, problem.xl, problem.xu), warm_start.F, warm_start.G), n_runs)
            starts[: len(seeds)] = np.divide(seeds - problem.xl, width, out=np.zeros_like(seeds), where=width > 0)
        if ev.left is not None and ev.left <= n_runs:  # the budget pays for the start points at most
            return _front(*ev.evaluate(starts[: ev.left]))
        _, F0, G0 = ev.evaluate(starts)
        scale = np.ptp(F0, axis=0)
        scale = np.where(scale > 0, scale, 1.0)
        # anchor j starts from the start point best in f_j, least violation first
        v0 = violation(G0)
        anchor_starts = [starts[np.lexsort((F0[:, j], v0))[0]] for j in range(m)]

        finals = []

        def solve(start, weights, eps=None):
            if not ev.spent:
                final = self._solve(ev, start, weights, eps, scale)
                if final is not None:
                    finals.append(final)

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # SLSQP's "clipping to bounds" notices
            if self.scalarization == "epsilon":
                for j in range(m):
                    solve(anchor_starts[j], np.eye(m)[j])
                if len(finals) < m:  # the budget ran out in the anchors
                    return _front(*ev.evaluated())
                anchors_F = np.array([f for _, f, _ in finals])
                ideal, nadir = anchors_F.min(axis=0), anchors_F.max(axis=0)
                n_rest = n_runs - m
                if m == 2:
                    levels = np.linspace(ideal[1], nadir[1], n_rest + 2)[1:-1, None]
                else:
                    levels = self._random_levels(rng, n_rest, ideal, nadir)
                for k in range(n_rest):
                    solve(starts[m + k], np.eye(m)[0], np.concatenate(([np.nan], levels[k])))
                # budget left over: further sweeps from new random starts at random levels, until it is spent
                while ev.left:
                    for level in self._random_levels(rng, n_rest, ideal, nadir):
                        solve(rng.random(problem.n_var), np.eye(m)[0], np.concatenate(([np.nan], level)))
            else:
                if m == 2:
                    a = np.linspace(0.0, 1.0, n_runs)
                    weights = np.column_stack((a, 1.0 - a))
                else:
                    weights = np.vstack((np.eye(m), rng.dirichlet(np.ones(m), size=n_runs - m)))
                anchored: set[int] = set()
                for k in range(n_runs):
                    start, j = starts[k], int(np.argmax(weights[k]))
                    if weights[k, j] == 1.0 and j not in anchored:  # the anchor of objective j
                        start = anchor_starts[j]
                        anchored.add(j)
                    solve(start, weights[k])
                while ev.left:  # budget left over: random weights from new random starts
                    for w in rng.dirichlet(np.ones(m), size=n_runs):
                        solve(rng.random(problem.n_var), w)

        if not finals:  # the budget ran out in the first subproblem: what was evaluated
            return _front(*ev.evaluated())
        return _front(*(np.array(a) for a in zip(*finals)))

    @staticmethod
    def _random_levels(rng: np.random.Generator, n: int, ideal: np.ndarray, nadir: np.ndarray) -> np.ndarray:
        """``n`` epsilon levels for objectives 2.. drawn uniformly in the anchors' ideal-nadir box."""
        return ideal[1:] + rng.random((n, len(ideal) - 1)) * (nadir[1:] - ideal[1:])


def _front(X: np.ndarray, F: np.ndarray, G: np.ndarray) -> Front:
    """The constrained non-dominated set of evaluated points (feasible ones first)."""
    G = G.reshape(len(X), -1)
    keep = constrained_archive_mask(X, F, violation(G))
    return Front(X[keep], F[keep], G[keep])
