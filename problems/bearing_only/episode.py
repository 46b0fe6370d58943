"""The closed loop of Peng et al. (2024, Figure 7) as a benchmark problem: ``problem=bearing_only``.

At every control step ``k`` (``t = k dt``):

1. The UAV at ``(p_U,k, theta_k)`` measures ``h_k`` (:mod:`.measurement`).
2. The planner's geometry is built from the estimate *before* this measurement, ``X_hat_(k-1)``, and ``h_k``
   (eq. 50 writes ``b_hat(t-1)``; docs/model.md, "Guidance"): planner bearing ``alpha_p = h_k - b_hat_(k-1)`` in closed
   mode, ``alpha_p = h_k`` (biased) in open mode; planner range ``R_hat = |p_hat_(k-1) - p_U|``; target point
   ``p_tilde = p_U + R_hat [cos alpha_p, sin alpha_p]``. [switch ``planner_target``: ``truth`` uses the true
   target (oracle), ``estimate`` uses ``p_hat_(k-1)`` directly.]
3. The EKF (:mod:`.ekf`) predicts and updates with ``h_k`` (raw; [switch ``ekf_input: compensated``] feeds
   ``h_k - b_hat_(k-1)`` in closed mode, the literal eq. 50), and the posterior CRLB (:mod:`.crlb`) takes the
   same step at the true target.
4. A :class:`.step_problem.StepProblem` is built and handed to the optimizer plugin; the returned front is
   re-evaluated on the step problem (so the choice never trusts a plugin's own objective values) and the
   control is chosen by :mod:`.selection`.
5. Every ``front_every`` steps and at t = 10 s and 50 s the reference front (:mod:`.reference_front`) is
   computed and the optimizer's feasible non-dominated set is scored against it.
6. ``(V, omega)`` is applied to the true UAV with the configured integrator; delta is recorded.

:class:`Episode` holds one run's state and takes these steps by name (:meth:`~Episode.plan`,
:meth:`~Episode.estimate`, :meth:`~Episode.score_fronts`, :meth:`~Episode.record`, :meth:`~Episode.apply`);
:class:`BearingOnlyProblem` is the configuration, its declarations to the framework, and ``run``.

The trace row of step ``k`` holds the state at ``t_k`` before the control, the control applied at ``k``,
the measurement ``h_k`` and the estimate *after* the update with ``h_k``. Angles in the trace are degrees.
Observability (``cond``, ``rank``) and the CBF value and margin are in the true geometry at ``t_k`` with
the applied speed (and turn rate, delta); ``cbf_margin_planner`` is the margin in the planner's geometry,
the one the optimizer was constrained by.

Configuration values are in the paper's units: degrees (angles, turn rates in deg/s), metres, seconds.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from harness.api import ArchiveColumn, ErrorCurve, Figures, NullProgress, Reference, RunResult
from harness.checks import require

from .cbf import barrier, cbf_margin
from .crlb import PosteriorCRLB
from .ekf import BearingBiasEKF
from .geometry import bearing, distance, separation_angle, wrap
from .kinematics import propagate
from .loop_config import check_loop_keys, step_settings
from .measurement import draw_noise, measure_bearing
from .observability import (
    DEFAULT_RANK_RTOL,
    bias_observability_matrix,
    condition_number,
    matrix_rank,
)
from .metrics import FRONT_TIMES, METRIC_INFO, episode_metrics, score_front
from .readings import PRIORS, X0
from .reference_front import ReferenceFrontGrid
from .selection import Choice, choose
from .step_problem import StepProblem, StepSettings

MODES = ("open", "closed")
EKF_INPUTS = ("raw", "compensated")
PLANNER_TARGETS = ("measured", "truth", "estimate")

TRACE_COLUMNS = (
    "t", "x_u", "y_u", "theta", "v", "omega", "delta", "bearing_meas", "x_hat", "y_hat", "b_hat",
    "pos_err", "bias_err_deg", "range", "separation_angle", "cond", "rank", "cbf_value", "crlb_pos",
    "n_front", "chosen_by",
    # the paper's quantities above; below, what the figures, the planner's checks and the tests need
    "bearing_true", "planner_range", "planner_separation", "cbf_margin", "cbf_margin_planner", "rank_bias",
    "n_candidates", "infeasible", "gd", "igd",
)
#: trace columns in radians inside the loop, written in degrees
DEGREE_COLUMNS = ("theta", "omega", "bearing_meas", "bearing_true", "b_hat", "separation_angle", "planner_separation")
INTEGER_COLUMNS = ("rank", "rank_bias", "n_front", "n_candidates")
#: the paper's reported values, one reference per table (``harness.report --reference peng2024-table5``)
REFERENCES = {
    f"peng2024-table{table}": Reference(
        "problems.bearing_only.paper", "reported-results.csv", {"table": table},
        f"Table {table} of Peng et al. (2024), Biomimetics 9(9) 510",
    )
    for table in (2, 3, 5, 6)
}


_HALF, _SINGLE, _DOUBLE = ArchiveColumn("float16"), ArchiveColumn("float32"), ArchiveColumn("float64")
#: what the archive keeps of a run besides its record (harness.results.archive; docs/archive.md): the error curves at every
#: step (the Monte Carlo statistics, Figure 12) in half precision, which the tables' three significant digits
#: never see; the curves only the sweep figures draw every 5th step (0.5 s); the fronts stored at 10 s and 50 s
#: (Figure 13 and the GD/IGD scale) in single precision; times exactly
ARCHIVE = {
    "trace": {
        "t": _DOUBLE, "pos_err": _HALF, "bias_err_deg": _HALF, "crlb_pos": _HALF,
        "x_u": ArchiveColumn("float16", 5), "y_u": ArchiveColumn("float16", 5),
        "range": ArchiveColumn("float16", 5), "separation_angle": ArchiveColumn("float16", 5),
        "cond": ArchiveColumn("float32", 5),  # unbounded near an unobservable geometry: past float16's range
    },
    "fronts": {"t": _DOUBLE, "kind": ArchiveColumn("category"), "f1": _SINGLE, "f2_deg": _SINGLE},
}


class BearingOnlyProblem:
    """Bearing-only localization of a stationary target with a biased sensor, one UAV episode per run.

    Every argument is a key of ``conf/problem/bearing_only.yaml``; defaults are the paper's Table 1 and the
    readings of docs/model.md. Angles in degrees, turn rates in deg/s, distances in m, times in s.

    Parameters
    ----------
    duration : episode length (s); not stated in the paper, read as 100 s (docs/model.md, "Episode length").
    dt : sampling and control interval (s).
    theta0 : initial heading (deg), within [-180, 180] (a value past a turn is refused, not wrapped); not stated
        for the main runs, read as 30 deg (45 deg heads straight at the target; docs/model.md, "Initial heading").
    mode : ``closed`` (guidance sees ``h - b_hat``) or ``open`` (guidance sees the biased ``h``).
    delta : CBF attenuation rate (1/s); ``None`` optimizes it in ``[delta_min, delta_max]``.
    selection : ``two_stage`` (min f1 above ``r_switch``, TCM below), ``tcm`` or ``min_f1`` throughout.
    noise_std : bearing noise standard deviation (deg); not stated, read as 1 deg (docs/model.md, "Measurement").
    bias : true bearing bias (deg).
    target_x, target_y : target position (m).
    uav_x0, uav_y0 : initial UAV position (m).
    v_min, v_max : speed range (m/s).
    omega_min, omega_max : turn-rate range (deg/s).
    delta_min, delta_max : range of the optimized delta (1/s).
    r_safe : minimum safe range (m).
    r_switch : planner range below which ``two_stage`` switches from min f1 to TCM (m).
    estimate_x0, estimate_y0 : initial target estimate (m) of a ``fixed`` x0.
    prior : the reading of the bias prior, ``printed``, ``zero_deg`` or ``radians`` (:data:`.readings.PRIORS`) [switch].
    bias0 : initial bias estimate (deg); ``None``: as the prior reading says.
    p0_pos_std, p0_bias_std : initial estimate standard deviations (m, deg); ``p0_bias_std`` ``None``: the prior's.
    q_pos_std, q_bias_std : the filter's process noise standard deviations per step (m, deg); ``q_bias_std``
        ``None``: the prior's. The truth is static: Q is the filter's tuning, not part of the simulated system.
    x0 : ``fixed`` (the estimate above every run) or ``random`` (drawn per seed from N(truth, P0)) [switch].
    topsis : TOPSIS normalisation, ``vector`` or ``minmax`` (:data:`.readings.TOPSIS`) [switch].
    integrator : ``exact`` (zero-order-hold arc) or ``euler`` [switch].
    horizon : prediction horizon of the step problem, in control steps, holding the control [switch].
    ekf_input : ``raw`` (the EKF always sees ``h``) or ``compensated`` (literal eq. 50, closed mode) [switch].
    planner_target : ``measured`` (the reading of docs/model.md, "Guidance"), ``truth`` (oracle) or ``estimate``
        [switch].
    front_every : score the optimizer's front against the reference every this many steps (0: only at
        t = 10 s and 50 s).
    front_grid : reference-front grid points per axis over ``(V, omega)``.
    rank_rtol : relative singular-value tolerance of the numerical rank of the observability matrices.
    budget : evaluations each control step's optimizer call may spend (the step problem's ``max_evals``),
        the same for every optimizer; Tables 1 and 4: population 100 x (10 iterations + the initial
        population) = 1100 (docs/model.md, "Optimizers and the evaluation budget"). ``None`` leaves it to each
        optimizer's own settings (an unequal comparison).
    """

    name = "bearing_only"
    #: the behaviour's version (harness.api.BenchmarkProblem.version): raise it with any change of the dynamics,
    #: the noise streams or the metrics, so that the archive refuses runs made before
    version = "1"
    metric_info = METRIC_INFO
    figures = Figures(run="problems.bearing_only.figures:draw_run", sweep="problems.bearing_only.sweep_figures:draw_sweep")
    references = REFERENCES
    archive = ARCHIVE
    study = "problems.bearing_only.paper.study:main"
    claims = "problems.bearing_only.paper.claims:folder_claims"

    def __init__(
        self,
        duration: float = 100.0,
        dt: float = 0.1,
        theta0: float = 30.0,
        mode: str = "closed",
        delta: float | None = None,
        selection: str = "two_stage",
        noise_std: float = 1.0,
        bias: float = 3.0,
        target_x: float = 500.0,
        target_y: float = 500.0,
        uav_x0: float = 20.0,
        uav_y0: float = 20.0,
        v_min: float = 5.0,
        v_max: float = 30.0,
        omega_min: float = -15.0,
        omega_max: float = 15.0,
        delta_min: float = 0.01,
        delta_max: float = 0.2,
        r_safe: float = 50.0,
        r_switch: float = 300.0,
        estimate_x0: float = 470.0,
        estimate_y0: float = 470.0,
        prior: str = "radians",
        bias0: float | None = None,
        p0_pos_std: float = 25.0,
        p0_bias_std: float | None = None,
        q_pos_std: float = 0.1,
        q_bias_std: float | None = None,
        x0: str = "fixed",
        topsis: str = "minmax",
        integrator: str = "exact",
        horizon: int = 50,
        ekf_input: str = "raw",
        planner_target: str = "measured",
        front_every: int = 20,
        front_grid: int = 401,
        rank_rtol: float = DEFAULT_RANK_RTOL,
        budget: int | None = 1100,
    ):
        arguments = dict(locals())  # the constructor's arguments by name, for the checks both loops share
        check_loop_keys(arguments)
        require(mode in MODES, "mode", f"must be one of {', '.join(MODES)}, got {mode!r}")
        require(ekf_input in EKF_INPUTS, "ekf_input", f"must be one of {', '.join(EKF_INPUTS)}, got {ekf_input!r}")
        require(
            planner_target in PLANNER_TARGETS,
            "planner_target",
            f"must be one of {', '.join(PLANNER_TARGETS)}, got {planner_target!r}",
        )
        require(prior in PRIORS, "prior", f"must be one of {', '.join(PRIORS)}, got {prior!r}")
        reading = PRIORS[prior]
        bias0 = reading.bias0_deg if bias0 is None else bias0
        p0_bias_std = reading.std_deg if p0_bias_std is None else p0_bias_std
        q_bias_std = reading.process_std_deg if q_bias_std is None else q_bias_std
        require(p0_pos_std > 0, "p0_pos_std", f"must be > 0 m, got {p0_pos_std}")
        require(p0_bias_std > 0, "p0_bias_std", f"must be > 0 deg, got {p0_bias_std}")
        require(q_pos_std >= 0, "q_pos_std", f"must be >= 0 m, got {q_pos_std}")
        require(q_bias_std >= 0, "q_bias_std", f"must be >= 0 deg, got {q_bias_std}")
        require(x0 in X0, "x0", f"must be one of {', '.join(X0)}, got {x0!r}")
        require(front_every >= 0, "front_every", f"must be >= 0 steps (0: only at t = 10 s, 50 s), got {front_every}")
        require(front_grid >= 2, "front_grid", f"must be >= 2 points per axis, got {front_grid}")
        require(
            (uav_x0, uav_y0) != (target_x, target_y), "uav_x0", "the UAV must not start on the target"
        )

        self.duration, self.dt = float(duration), float(dt)
        self.n_steps = int(round(self.duration / self.dt))
        self.theta0 = float(np.deg2rad(theta0))
        self.mode, self.selection = mode, selection
        self.noise_std = float(np.deg2rad(noise_std))
        self.bias = float(np.deg2rad(bias))
        self.target = (float(target_x), float(target_y))
        self.uav0 = (float(uav_x0), float(uav_y0))
        self.r_safe, self.r_switch = float(r_safe), float(r_switch)
        self.prior, self.x0_mode, self.topsis = prior, x0, topsis
        self.x0 = np.array([estimate_x0, estimate_y0, np.deg2rad(bias0)], dtype=float)
        self.P0 = np.diag([p0_pos_std**2, p0_pos_std**2, np.deg2rad(p0_bias_std) ** 2])
        self.Q = np.diag([q_pos_std**2, q_pos_std**2, np.deg2rad(q_bias_std) ** 2])
        self.integrator, self.horizon = integrator, int(horizon)
        self.ekf_input, self.planner_target = ekf_input, planner_target
        self.front_every, self.front_grid = int(front_every), int(front_grid)
        self.rank_rtol = float(rank_rtol)
        self.settings = step_settings(arguments)
        #: step index -> time (s) of the always-scored fronts (paper Fig. 13) that fall inside the episode
        self.front_steps_fixed = {int(round(t / self.dt)): t for t in FRONT_TIMES if round(t / self.dt) < self.n_steps}
        self.scores_fronts = self.front_every > 0 or bool(self.front_steps_fixed)
        self._grid: ReferenceFrontGrid | None = None

    @property
    def error_curves(self) -> dict[str, ErrorCurve]:
        """The trace's error columns for the sweep's Monte Carlo statistics; the posterior CRLB is a bound on the
        position RMSE(t) only when the initial estimate is drawn from the prior (``x0 = random``)."""
        return {
            "pos_err": ErrorCurve("pos_rmse", bound="crlb_pos", bound_holds=self.x0_mode == "random", unit="m"),
            "bias_err_deg": ErrorCurve("bias_rmse_deg", unit="deg"),
        }

    @property
    def reference_grid(self) -> ReferenceFrontGrid:
        """The reference-front grid, built on first use and kept for every episode of this problem."""
        if self._grid is None:
            self._grid = ReferenceFrontGrid(self.settings, self.front_grid)
        return self._grid

    def is_front_step(self, k: int) -> bool:
        return k in self.front_steps_fixed or (self.front_every > 0 and k % self.front_every == 0)

    def initial_estimate(self, rng: np.random.Generator) -> np.ndarray:
        """The filter's first estimate: the configured one (``fixed``), or a draw from N(truth, P0) on the
        problem's stream (``random``: after the episode's noise, so the noise is the same in both modes, and the
        same draw for every optimizer of a seed)."""
        if self.x0_mode == "fixed":
            return self.x0.copy()
        truth = np.array([*self.target, self.bias])
        return truth + np.linalg.cholesky(self.P0) @ rng.standard_normal(3)

    def planner_point(self, x_u: float, y_u: float, z: float, prior: np.ndarray) -> tuple[float, float, float]:
        """The planner's target point and its range ``(x, y, R_hat)`` from the measurement and the prior estimate.

        ``R_hat`` is what the two-stage rule compares with ``r_switch``: the distance to the point the planner
        steers by (the true range for the ``truth`` oracle).
        """
        if self.planner_target == "truth":
            x_t, y_t = self.target
            return x_t, y_t, float(np.hypot(x_t - x_u, y_t - y_u))
        planner_range = float(np.hypot(prior[0] - x_u, prior[1] - y_u))
        if self.planner_target == "estimate":
            return float(prior[0]), float(prior[1]), planner_range
        alpha = z - prior[2] if self.mode == "closed" else z
        return x_u + planner_range * np.cos(alpha), y_u + planner_range * np.sin(alpha), planner_range

    def run(self, optimizer, rng: np.random.Generator, progress=NullProgress()) -> RunResult:
        """Fly one episode; ``optimizer`` is the runner's measured wrapper, ``rng`` the problem's own stream."""
        return Episode(self, optimizer, rng).fly(progress)

    def benchmark_steps(self, optimizer, rng: np.random.Generator, n_states: int = 20) -> list[StepProblem]:
        """The step problems of ``n_states`` steps spread over one episode flown by ``optimizer`` (a measured
        optimizer) without front scoring: what ``python -m harness.bench`` times the optimizers on."""
        keeping = StepProblemRecorder(optimizer, set(np.linspace(0, self.n_steps - 1, n_states).astype(int).tolist()))
        episode = Episode(self, keeping, rng)
        episode.grid = None
        episode.fly(NullProgress())
        return keeping.kept


class StepProblemRecorder:
    """A measured optimizer that also records the step problems of the chosen steps (the benchmark's states)."""

    def __init__(self, optimizer, steps: set[int]):
        self.optimizer, self.steps, self.kept, self.step = optimizer, steps, [], 0

    def minimize(self, problem):
        if self.step in self.steps:
            self.kept.append(problem)
        self.step += 1
        return self.optimizer.minimize(problem)


@dataclass
class Decision:
    """One step's planning: the step problem, the optimizer's front (re-evaluated), the choice."""

    problem: StepProblem
    X: np.ndarray
    F: np.ndarray
    G: np.ndarray
    choice: Choice
    planner_range: float

    @property
    def control(self) -> np.ndarray:
        return self.X[self.choice.index]


class Episode:
    """One run of a :class:`BearingOnlyProblem`: the true UAV, the filter, the bound, the trace being filled."""

    def __init__(self, problem: BearingOnlyProblem, optimizer, rng: np.random.Generator):
        self.problem, self.optimizer = problem, optimizer
        n = problem.n_steps
        self.noise = draw_noise(rng, problem.noise_std, n)
        self.ekf = BearingBiasEKF(problem.initial_estimate(rng), problem.P0, problem.Q, problem.noise_std)
        # the bound of the simulated system: the truth is static, so no process noise (docs/model.md, "Posterior
        # Cramer-Rao bound")
        self.bound = PosteriorCRLB(problem.P0, np.zeros_like(problem.Q), problem.noise_std)
        self.grid = problem.reference_grid if problem.scores_fronts else None
        self.x, self.y = problem.uav0
        self.theta = float(wrap(problem.theta0))
        self.columns = {c: np.full(n, np.nan) for c in TRACE_COLUMNS if c != "chosen_by"}
        self.chosen_by = np.empty(n, dtype=object)
        self.front_rows: list = []
        self.front_scores: list[dict[str, float]] = []
        self.fixed_scores: dict[float, dict[str, float]] = {}
        self.seconds = {"ekf_s": 0.0, "fronts_s": 0.0}

    def fly(self, progress) -> RunResult:
        progress.start(self.problem.n_steps)
        try:
            for k in range(self.problem.n_steps):
                z = float(measure_bearing(self.x, self.y, *self.problem.target, self.problem.bias, self.noise[k]))
                prior = self.ekf.x.copy()
                self.estimate(z, prior)
                decision = self.plan(k, z, prior)
                if self.grid is not None and self.problem.is_front_step(k):
                    self.score_fronts(k, decision)
                self.record(k, z, decision)
                self.apply(decision)
                progress.advance(pos_err=self.columns["pos_err"][k])
        finally:
            progress.close()
        return self.result()

    def estimate(self, z: float, prior: np.ndarray) -> None:
        """The EKF's predict and update with ``z`` (raw, or compensated by the prior bias: the literal eq. 50),
        and the CRLB's step at the true target."""
        tick = time.perf_counter()
        p = self.problem
        compensated = p.ekf_input == "compensated" and p.mode == "closed"
        self.ekf.step(float(wrap(z - prior[2])) if compensated else z, self.x, self.y)
        self.bound.step(*p.target, self.x, self.y)
        self.seconds["ekf_s"] += time.perf_counter() - tick

    def plan(self, k: int, z: float, prior: np.ndarray) -> Decision:
        """The planner's geometry from ``z`` and the prior estimate, the step problem (carrying the reference
        grid at a step ``k`` whose front is scored), the optimizer's front re-evaluated on it, and the choice of
        the control."""
        p = self.problem
        tx, ty, planner_range = p.planner_point(self.x, self.y, z, prior)
        problem = StepProblem(p.settings, self.x, self.y, self.theta, tx, ty)
        if self.grid is not None and p.is_front_step(k):
            problem.front_grid = self.grid
        front = self.optimizer.minimize(problem)
        F, G = problem.evaluate(front.X)
        choice = choose(F, G, planner_range, p.r_switch, p.selection, p.topsis)
        return Decision(problem, front.X, F, G, choice, planner_range)

    def score_fronts(self, k: int, decision: Decision) -> None:
        """The reference front of the step and the scores of the optimizer's feasible non-dominated set."""
        tick = time.perf_counter()
        p, choice = self.problem, decision.choice
        reference = decision.problem.reference()
        obtained_X, obtained = decision.X[choice.candidates], decision.F[choice.candidates]
        if choice.feasible and len(reference):
            scores = score_front(obtained, reference.F)
            self.columns["gd"][k], self.columns["igd"][k] = scores["gd"], scores["igd"]
            if p.front_every > 0 and k % p.front_every == 0:
                self.front_scores.append(scores)
            if k in p.front_steps_fixed:
                self.fixed_scores[p.front_steps_fixed[k]] = scores
        if k in p.front_steps_fixed:
            t = p.front_steps_fixed[k]
            self.front_rows.append(_front_table(t, "obtained", obtained_X, obtained, choice.feasible, p.settings))
            self.front_rows.append(_front_table(t, "reference", reference.X, reference.F, True, p.settings))
        self.seconds["fronts_s"] += time.perf_counter() - tick

    def record(self, k: int, z: float, decision: Decision) -> None:
        """Row ``k`` of the trace: the state before the control, the control, the estimate after ``z``, and
        observability and the CBF in the true geometry."""
        p, row, choice = self.problem, self.columns, decision.choice
        x_t, y_t = p.target
        v, omega = float(decision.control[0]), float(decision.control[1])
        delta = float(decision.control[2]) if p.settings.fixed_delta is None else p.settings.fixed_delta
        alpha_true = float(bearing(self.x, self.y, x_t, y_t))
        range_true = float(distance(self.x, self.y, x_t, y_t))
        separation = float(separation_angle(alpha_true, self.theta))
        est = self.ekf.x
        cond = float(condition_number(range_true, separation, v))
        row["t"][k] = k * p.dt
        row["x_u"][k], row["y_u"][k], row["theta"][k] = self.x, self.y, self.theta
        row["v"][k], row["omega"][k], row["delta"][k] = v, omega, delta
        row["bearing_meas"][k], row["bearing_true"][k] = z, alpha_true
        row["x_hat"][k], row["y_hat"][k], row["b_hat"][k] = est[0], est[1], est[2]
        row["pos_err"][k] = float(np.hypot(est[0] - x_t, est[1] - y_t))
        row["bias_err_deg"][k] = np.rad2deg(est[2] - p.bias)
        row["range"][k], row["separation_angle"][k] = range_true, separation
        row["cond"][k] = cond
        row["rank"][k] = 2 if cond * p.rank_rtol < 1.0 else 1  # as observability_rank
        row["rank_bias"][k] = matrix_rank(
            bias_observability_matrix(self.x, self.y, self.theta, v, omega, x_t, y_t), p.rank_rtol
        )
        row["cbf_value"][k] = barrier(range_true, v, separation)
        row["cbf_margin"][k] = cbf_margin(separation, omega, delta)
        row["cbf_margin_planner"][k] = decision.problem.margin(omega, delta)
        row["planner_range"][k], row["planner_separation"][k] = decision.planner_range, decision.problem.separation
        row["crlb_pos"][k] = self.bound.position_bound
        row["n_front"][k], row["n_candidates"][k] = len(decision.X), choice.n_candidates
        row["infeasible"][k] = not choice.feasible
        self.chosen_by[k] = choice.chosen_by

    def apply(self, decision: Decision) -> None:
        """Fly the chosen ``(V, omega)`` for one step with the configured integrator."""
        p = self.problem
        v, omega = float(decision.control[0]), float(decision.control[1])
        state = propagate(self.x, self.y, self.theta, v, omega, p.dt, 1, p.integrator)
        self.x, self.y, self.theta = (float(a) for a in state)

    def trace(self):
        return trace_table(self.columns, self.chosen_by, TRACE_COLUMNS, DEGREE_COLUMNS, INTEGER_COLUMNS)

    def result(self) -> RunResult:
        import pandas as pd

        trace = self.trace()
        metrics = episode_metrics(trace, self.problem.r_safe, self.front_scores, self.fixed_scores, self.grid)
        tables = {"fronts": pd.concat(self.front_rows, ignore_index=True)} if self.front_rows else {}
        return RunResult(metrics=metrics, trace=trace, tables=tables, timings=dict(self.seconds))


def trace_table(columns: dict, chosen_by: np.ndarray, order, degree_columns, integer_columns):
    """The trace as a table in ``order``: the radian columns in degrees, counts as integers, the flags as booleans."""
    import pandas as pd

    trace = pd.DataFrame(columns)
    trace["chosen_by"] = chosen_by
    for c in degree_columns:
        trace[c] = np.rad2deg(trace[c])
    for c in integer_columns:
        trace[c] = trace[c].astype(int)
    trace["infeasible"] = trace["infeasible"].astype(bool)
    return trace[list(order)]


def _front_table(t: float, kind: str, X: np.ndarray, F: np.ndarray, feasible: bool, settings: StepSettings):
    """Rows of the ``fronts`` table: one per front member; f2 in rad and deg, turn rate in deg/s."""
    import pandas as pd

    delta = X[:, 2] if X.shape[1] == 3 else np.full(len(X), settings.fixed_delta)
    return pd.DataFrame(
        {
            "t": t,
            "kind": kind,
            "f1": F[:, 0],
            "f2": F[:, 1],
            "f2_deg": np.rad2deg(F[:, 1]),
            "v": X[:, 0],
            "omega": np.rad2deg(X[:, 1]),
            "delta": delta,
            "feasible": feasible,
        }
    )
