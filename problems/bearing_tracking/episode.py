"""The bearing-only tracking loop of a constant-velocity target as a benchmark problem: ``problem=bearing_tracking``
(docs/bearing_tracking.md).

At every control step ``k`` (``t = k dt``), with the filter's prior ``X_k^-`` for this step:

1. The UAV at ``(p_U,k, theta_k)`` measures ``h_k`` of the target at ``p_T,k``
   (:func:`problems.bearing_only.measurement.measure_bearing`).
2. The planner's point and velocity from ``h_k`` and the prior: ``p_tilde = p_U + R_hat [cos(h_k - b_hat^-),
   sin(h_k - b_hat^-)]`` with ``R_hat = |p_hat^- - p_U|``, and ``v_tilde = v_hat^-`` [switch ``planner_target``:
   ``estimate`` uses ``p_hat^-``, ``truth`` the true target].
3. The EKF (:mod:`.ekf`) updates with ``h_k``; the PCRB (:mod:`.crlb`) takes the same step at the true state.
4. A :class:`.step_problem.TrackingStepProblem` goes to the optimizer; its front is re-evaluated and the control
   chosen by :func:`problems.bearing_only.selection.choose`.
5. The trace row: the state at ``t_k``, the control, ``h_k``, the estimate after ``h_k``.
6. The UAV flies ``(V, omega)`` for ``dt``; the target moves on its drawn track; the filter and the bound predict.

Configuration values are in degrees (angles, turn rates in deg/s), metres, seconds; inside, radians.
"""

from __future__ import annotations

import time

import numpy as np

from harness.api import ErrorCurve, Figures, NullProgress, RunResult
from harness.checks import require
from problems.bearing_only.episode import Decision, trace_table
from problems.bearing_only.geometry import bearing, separation_angle, wrap
from problems.bearing_only.kinematics import propagate
from problems.bearing_only.loop_config import check_loop_keys, step_settings
from problems.bearing_only.measurement import draw_noise, measure_bearing
from problems.bearing_only.observability import DEFAULT_RANK_RTOL, condition_number
from problems.bearing_only.readings import X0
from problems.bearing_only.selection import choose

from .crlb import TrackingPCRB
from .ekf import TrackingEKF
from .metrics import METRIC_INFO, episode_metrics
from .motion import BIAS, POSITION, VELOCITY, process_noise, target_track, transition
from .step_problem import TrackingStepProblem, barrier, cbf_margin, relative_geometry

PLANNER_TARGETS = ("measured", "estimate", "truth")

TRACE_COLUMNS = (
    "t", "x_u", "y_u", "theta", "v", "omega", "delta", "x_t", "y_t", "vx_t", "vy_t", "bearing_true", "bearing_meas",
    "x_hat", "y_hat", "vx_hat", "vy_hat", "b_hat", "pos_err", "vel_err", "bias_err_deg", "pcrb_pos", "pcrb_vel",
    "pcrb_bias_deg", "nees", "range", "separation_angle", "rel_speed", "rel_separation", "cond", "rank",
    "cbf_value", "cbf_margin", "cbf_margin_planner", "planner_range", "n_front", "n_candidates", "infeasible",
    "chosen_by",
)
#: trace columns in radians inside the loop, written in degrees
DEGREE_COLUMNS = ("theta", "omega", "bearing_true", "bearing_meas", "b_hat", "separation_angle", "rel_separation")
INTEGER_COLUMNS = ("rank", "n_front", "n_candidates")


class BearingTrackingProblem:
    """Bearing-only tracking of a constant-velocity target with a biased sensor, one UAV episode per run.

    Every argument is a key of ``conf/problem/bearing_tracking.yaml``; the keys shared with ``problem=bearing_only``
    mean what they mean there (docs/bearing_only.md). Angles in degrees, turn rates in deg/s, distances in m,
    speeds in m/s, times in s.

    Parameters
    ----------
    target_x, target_y, target_vx, target_vy : the target's state at t = 0 (m, m/s).
    accel_psd : power spectral density of the target's white-noise acceleration (m^2/s^3, per axis): the simulated
        system's process noise, and the filter's unless ``filter_accel_psd`` is given.
    filter_accel_psd : the filter's density (m^2/s^3); ``None``: ``accel_psd`` (a matched filter).
    bias, noise_std : true bearing bias and noise standard deviation (deg).
    x0 : ``random`` (the first estimate drawn per seed from N(truth, P0), where the PCRB is a bound) or ``fixed``.
    estimate_x0, estimate_y0, estimate_vx0, estimate_vy0, bias0 : the first estimate of a ``fixed`` x0 (m, m/s, deg).
    p0_pos_std, p0_vel_std, p0_bias_std : prior standard deviations (m, m/s, deg); ``p0_bias_std = 0``: the bias known.
    q_bias_std : the filter's bias random walk per step (deg); the true bias is constant.
    planner_target : ``measured`` (the stationary loop's planner point), ``estimate`` or ``truth`` (oracle).
    duration, dt, theta0, uav_x0, uav_y0, v_min, v_max, omega_min, omega_max, delta, delta_min, delta_max,
    r_safe, r_switch, selection, topsis, integrator, horizon, rank_rtol, budget : as for ``problem=bearing_only``.
    """

    name = "bearing_tracking"
    #: the behaviour's version (harness.api.BenchmarkProblem.version)
    version = "1"
    metric_info = METRIC_INFO
    figures = Figures(run="problems.bearing_tracking.figures:draw_run")
    references: dict = {}

    def __init__(
        self,
        duration: float = 100.0,
        dt: float = 0.1,
        theta0: float = 30.0,
        uav_x0: float = 20.0,
        uav_y0: float = 20.0,
        target_x: float = 500.0,
        target_y: float = 500.0,
        target_vx: float = 3.0,
        target_vy: float = -3.0,
        accel_psd: float = 0.01,
        filter_accel_psd: float | None = None,
        bias: float = 3.0,
        noise_std: float = 1.0,
        x0: str = "random",
        estimate_x0: float = 470.0,
        estimate_y0: float = 470.0,
        estimate_vx0: float = 0.0,
        estimate_vy0: float = 0.0,
        bias0: float = 0.0,
        p0_pos_std: float = 25.0,
        p0_vel_std: float = 5.0,
        p0_bias_std: float = float(np.rad2deg(0.1)),
        q_bias_std: float = 0.0,
        planner_target: str = "measured",
        v_min: float = 5.0,
        v_max: float = 30.0,
        omega_min: float = -15.0,
        omega_max: float = 15.0,
        delta: float | None = None,
        delta_min: float = 0.01,
        delta_max: float = 0.2,
        r_safe: float = 50.0,
        r_switch: float = 300.0,
        selection: str = "two_stage",
        topsis: str = "minmax",
        integrator: str = "exact",
        horizon: int = 50,
        rank_rtol: float = DEFAULT_RANK_RTOL,
        budget: int | None = 1100,
    ):
        arguments = dict(locals())  # the constructor's arguments by name, for the checks both loops share
        check_loop_keys(arguments)
        require(np.isfinite(accel_psd) and accel_psd >= 0, "accel_psd", f"must be >= 0 m^2/s^3, got {accel_psd}")
        require(filter_accel_psd is None or filter_accel_psd >= 0, "filter_accel_psd",
                f"must be null (accel_psd) or >= 0 m^2/s^3, got {filter_accel_psd}")
        require(x0 in X0, "x0", f"must be one of {', '.join(X0)}, got {x0!r}")
        require(p0_pos_std > 0, "p0_pos_std", f"must be > 0 m, got {p0_pos_std}")
        require(p0_vel_std > 0, "p0_vel_std", f"must be > 0 m/s, got {p0_vel_std}")
        require(p0_bias_std >= 0, "p0_bias_std", f"must be >= 0 deg (0: the bias known), got {p0_bias_std}")
        require(q_bias_std >= 0, "q_bias_std", f"must be >= 0 deg, got {q_bias_std}")
        require(planner_target in PLANNER_TARGETS, "planner_target",
                f"must be one of {', '.join(PLANNER_TARGETS)}, got {planner_target!r}")
        require((uav_x0, uav_y0) != (target_x, target_y), "uav_x0", "the UAV must not start on the target")

        self.duration, self.dt = float(duration), float(dt)
        self.n_steps = int(round(self.duration / self.dt))
        self.theta0 = float(np.deg2rad(theta0))
        self.uav0 = (float(uav_x0), float(uav_y0))
        self.target0 = np.array([target_x, target_y, target_vx, target_vy], dtype=float)
        self.accel_psd = float(accel_psd)
        self.filter_accel_psd = self.accel_psd if filter_accel_psd is None else float(filter_accel_psd)
        self.bias, self.noise_std = float(np.deg2rad(bias)), float(np.deg2rad(noise_std))
        self.x0_mode, self.planner_target = x0, planner_target
        self.x0 = np.array([estimate_x0, estimate_y0, estimate_vx0, estimate_vy0, np.deg2rad(bias0)], dtype=float)
        self.P0 = np.diag([p0_pos_std**2, p0_pos_std**2, p0_vel_std**2, p0_vel_std**2, np.deg2rad(p0_bias_std) ** 2])
        self.F = transition(self.dt)
        self.Q = process_noise(self.dt, self.filter_accel_psd, np.deg2rad(q_bias_std) ** 2)
        #: the simulated system's process noise: the target's acceleration; the bias is constant
        self.Q_true = process_noise(self.dt, self.accel_psd)
        self.r_safe, self.r_switch = float(r_safe), float(r_switch)
        self.selection, self.topsis, self.integrator = selection, topsis, integrator
        self.rank_rtol = float(rank_rtol)
        self.settings = step_settings(arguments)

    @property
    def error_curves(self) -> dict[str, ErrorCurve]:
        """The trace's error columns for a sweep's Monte Carlo statistics; the PCRB bounds the RMSE(t) over runs
        when the first estimate is drawn from the prior (``x0 = random``) and the filter's model is the truth's."""
        holds = self.x0_mode == "random" and self.filter_accel_psd == self.accel_psd
        return {
            "pos_err": ErrorCurve("pos_rmse", bound="pcrb_pos", bound_holds=holds, unit="m"),
            "vel_err": ErrorCurve("vel_rmse", bound="pcrb_vel", bound_holds=holds, unit="m/s"),
            "bias_err_deg": ErrorCurve("bias_rmse_deg", bound="pcrb_bias_deg", bound_holds=holds, unit="deg"),
        }

    def initial_estimate(self, rng: np.random.Generator) -> np.ndarray:
        """The filter's first estimate: the configured one (``fixed``) or truth + a draw from N(0, P0) (``random``;
        P0 is diagonal, so a known bias, variance 0, is drawn exactly)."""
        draw = rng.standard_normal(5)  # drawn in both modes, so the modes share every other stream
        if self.x0_mode == "fixed":
            return self.x0.copy()
        truth = np.append(self.target0, self.bias)
        return truth + np.sqrt(np.diag(self.P0)) * draw

    def planner_point(self, x_u: float, y_u: float, z: float, prior: np.ndarray, truth: np.ndarray):
        """The planner's target point, its velocity and its range ``(x, y, v_x, v_y, R_hat)``."""
        if self.planner_target == "truth":
            return (*truth, float(np.hypot(truth[0] - x_u, truth[1] - y_u)))
        planner_range = float(np.hypot(prior[0] - x_u, prior[1] - y_u))
        if self.planner_target == "estimate":
            return (*prior[:4], planner_range)
        alpha = z - prior[BIAS]
        return (x_u + planner_range * np.cos(alpha), y_u + planner_range * np.sin(alpha), *prior[VELOCITY],
                planner_range)

    def run(self, optimizer, rng: np.random.Generator, progress=NullProgress()) -> RunResult:
        """Fly one episode; ``optimizer`` is the runner's measured wrapper, ``rng`` the problem's own stream."""
        return TrackingEpisode(self, optimizer, rng).fly(progress)


class TrackingEpisode:
    """One run: the true UAV and target, the filter, the bound, the trace being filled.

    The problem's stream is drawn in a fixed order (the bearing noise, the target's process noise, the first
    estimate), so one seed gives every optimizer the same target and the same noise."""

    def __init__(self, problem: BearingTrackingProblem, optimizer, rng: np.random.Generator):
        self.problem, self.optimizer = problem, optimizer
        n = problem.n_steps
        self.noise = draw_noise(rng, problem.noise_std, n)
        self.targets = target_track(rng, problem.target0, problem.dt, problem.accel_psd, n)
        self.ekf = TrackingEKF(problem.initial_estimate(rng), problem.P0, problem.F, problem.Q, problem.noise_std)
        self.bound = TrackingPCRB(problem.P0, problem.F, problem.Q_true, problem.noise_std)
        self.x, self.y = problem.uav0
        self.theta = float(wrap(problem.theta0))
        self.columns = {c: np.full(n, np.nan) for c in TRACE_COLUMNS if c != "chosen_by"}
        self.chosen_by = np.empty(n, dtype=object)
        self.seconds = {"ekf_s": 0.0}

    def fly(self, progress) -> RunResult:
        p = self.problem
        progress.start(p.n_steps)
        try:
            for k in range(p.n_steps):
                truth = self.targets[k]
                z = float(measure_bearing(self.x, self.y, truth[0], truth[1], p.bias, self.noise[k]))
                prior = self.ekf.x.copy()
                tick = time.perf_counter()
                self.ekf.update(z, self.x, self.y)
                self.bound.update(np.append(truth, p.bias), self.x, self.y)
                self.seconds["ekf_s"] += time.perf_counter() - tick
                decision = self.plan(z, prior, truth)
                self.record(k, z, truth, decision)
                v, omega = float(decision.control[0]), float(decision.control[1])
                state = propagate(self.x, self.y, self.theta, v, omega, p.dt, 1, p.integrator)
                self.x, self.y, self.theta = (float(a) for a in state)
                tick = time.perf_counter()
                self.ekf.predict()
                self.bound.predict()
                self.seconds["ekf_s"] += time.perf_counter() - tick
                progress.advance(pos_err=self.columns["pos_err"][k])
        finally:
            progress.close()
        return self.result()

    def plan(self, z: float, prior: np.ndarray, truth: np.ndarray) -> Decision:
        """The step problem toward the planner's target, the optimizer's front re-evaluated on it, the choice."""
        p = self.problem
        tx, ty, tvx, tvy, planner_range = p.planner_point(self.x, self.y, z, prior, truth)
        step = TrackingStepProblem(p.settings, self.x, self.y, self.theta, tx, ty, tvx, tvy)
        front = self.optimizer.minimize(step)
        F, G = step.evaluate(front.X)
        choice = choose(F, G, planner_range, p.r_switch, p.selection, p.topsis)
        return Decision(step, front.X, F, G, choice, planner_range)

    def record(self, k: int, z: float, truth: np.ndarray, decision: Decision) -> None:
        """Row ``k``: the state before the control, the control, the estimate after ``z``, the bound, observability
        and the CBF in the true geometry."""
        p, row, choice, control = self.problem, self.columns, decision.choice, decision.control
        v, omega = float(control[0]), float(control[1])
        delta = float(control[2]) if p.settings.fixed_delta is None else p.settings.fixed_delta
        est, P = self.ekf.x, self.ekf.P
        r_x, r_y = truth[0] - self.x, truth[1] - self.y
        cos_t, sin_t = np.cos(self.theta), np.sin(self.theta)
        u_x, u_y = v * cos_t - truth[2], v * sin_t - truth[3]
        range_, rel_speed, rel_separation = (float(a) for a in relative_geometry(r_x, r_y, u_x, u_y))
        cond = float(condition_number(range_, rel_separation, rel_speed))
        error = est[:4] - truth
        row["t"][k] = k * p.dt
        row["x_u"][k], row["y_u"][k], row["theta"][k] = self.x, self.y, self.theta
        row["v"][k], row["omega"][k], row["delta"][k] = v, omega, delta
        row["x_t"][k], row["y_t"][k], row["vx_t"][k], row["vy_t"][k] = truth
        row["bearing_true"][k] = alpha = float(bearing(self.x, self.y, truth[0], truth[1]))
        row["bearing_meas"][k] = z
        row["x_hat"][k], row["y_hat"][k], row["vx_hat"][k], row["vy_hat"][k], row["b_hat"][k] = est
        row["pos_err"][k] = float(np.hypot(*error[POSITION]))
        row["vel_err"][k] = float(np.hypot(*error[VELOCITY]))
        row["bias_err_deg"][k] = np.rad2deg(est[BIAS] - p.bias)
        row["pcrb_pos"][k], row["pcrb_vel"][k] = self.bound.position_bound, self.bound.velocity_bound
        row["pcrb_bias_deg"][k] = np.rad2deg(self.bound.bias_bound)
        row["nees"][k] = float(error @ np.linalg.solve(P[:4, :4], error))
        row["range"][k], row["separation_angle"][k] = range_, float(separation_angle(alpha, self.theta))
        row["rel_speed"][k], row["rel_separation"][k] = rel_speed, rel_separation
        row["cond"][k] = cond
        row["rank"][k] = 2 if cond * p.rank_rtol < 1.0 else 1  # as bearing_only.observability.observability_rank
        row["cbf_value"][k] = barrier(r_x, r_y, u_x, u_y)
        row["cbf_margin"][k] = cbf_margin(r_x, r_y, cos_t, sin_t, v, truth[2], truth[3], omega, delta)
        row["cbf_margin_planner"][k] = decision.problem.margin(omega, delta, v)
        row["planner_range"][k] = decision.planner_range
        row["n_front"][k], row["n_candidates"][k] = len(decision.X), choice.n_candidates
        row["infeasible"][k] = not choice.feasible
        self.chosen_by[k] = choice.chosen_by

    def trace(self):
        return trace_table(self.columns, self.chosen_by, TRACE_COLUMNS, DEGREE_COLUMNS, INTEGER_COLUMNS)

    def result(self) -> RunResult:
        trace = self.trace()
        return RunResult(metrics=episode_metrics(trace, self.problem.r_safe), trace=trace, timings=dict(self.seconds))
