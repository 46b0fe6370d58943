"""What one bearing-only episode reports (docs/model.md, "Episode metrics"): the metric declarations and their
computation.

:data:`METRIC_INFO` is what :class:`~.episode.BearingOnlyProblem` declares to the framework (direction, unit,
headline); :func:`episode_metrics` computes them from the episode's trace and front scores.
"""

from __future__ import annotations

import numpy as np

from harness.api import MetricInfo
from harness.indicators.metrics import INDICATOR_INFO, front_quality, hypervolume, igd_plus, normalise

#: times (s) at which the fronts are always scored and stored (paper Fig. 13)
FRONT_TIMES = (10.0, 50.0)
#: the end of an episode (s) whose range and separation angle say where the UAV orbits (Figs. 8 and 11)
TAIL_S = 10.0
FRONT_QUALITY_KEYS = ("gd", "igd", "gd_mean", "igd_mean", "igd_plus", "igd_plus_norm", "hv", "hv_ratio", "hv_raw")

_fixed_time_info = {
    f"{key}_t{int(t)}": MetricInfo(
        INDICATOR_INFO[key].direction, label=f"{INDICATOR_INFO[key].label} (t = {t:g} s)",
        description=f"{key} of the front at t = {t:g} s",
    )
    for t in FRONT_TIMES
    for key in ("gd", "igd", "igd_plus", "hv")
}

#: ``label``: the short name a table's header shows (the unit goes beside it)
METRIC_INFO: dict[str, MetricInfo] = {
    "pos_rmse": MetricInfo("min", "m", headline=True, label="pos. RMSE",
                           description="RMS over the steps of the target position error"),
    "bias_rmse_deg": MetricInfo("min", "deg", headline=True, label="bias RMSE",
                                description="RMS over the steps of the bias error"),
    "final_pos_err": MetricInfo("min", "m", label="final pos. error", description="position error at the last step"),
    "final_bias_err_deg": MetricInfo("min", "deg", label="final bias error", description="|bias error| at the last step"),
    "crlb_pos_rmse": MetricInfo(None, "m", label="CRLB pos. RMSE",
                                description="RMS over the steps of the posterior CRLB on the position error along "
                                "this run's track (a bound on the Monte Carlo RMSE only with x0 = random)"),
    "final_crlb_pos": MetricInfo(None, "m", label="final CRLB", description="the posterior CRLB at the last step"),
    "chatter_v": MetricInfo("min", "m/s", label="speed chatter",
                            description="mean |V_k - V_(k-1)| per step: control chatter in speed"),
    "chatter_omega_deg": MetricInfo("min", "deg/s", label="turn-rate chatter",
                                    description="mean |omega_k - omega_(k-1)| per step"),
    "min_range": MetricInfo(None, "m", label="min. range", description="closest true range to the target"),
    "tail_range_min": MetricInfo(None, "m", label="tail min. range",
                                 description=f"smallest true range over the last {TAIL_S:g} s"),
    "tail_range_max": MetricInfo(None, "m", label="tail max. range",
                                 description=f"largest true range over the last {TAIL_S:g} s"),
    "tail_separation_deg": MetricInfo(None, "deg", label="tail separation",
                                      description=f"mean separation angle over the last {TAIL_S:g} s "
                                      "(+90: counter-clockwise orbit, -90: clockwise)"),
    "tail_omega_deg": MetricInfo(None, "deg/s", label="tail turn rate",
                                 description=f"mean turn rate over the last {TAIL_S:g} s"),
    "range_violations": MetricInfo("min", "steps", label="range violations", description="steps with true range < R_safe"),
    "cbf_violations": MetricInfo("min", "steps", label="CBF violations",
                                 description="steps whose applied control violates the CBF"),
    "infeasible_steps": MetricInfo("min", "steps", label="infeasible steps",
                                   description="steps where no returned member was feasible"),
    "cond_median": MetricInfo("min", label="median cond(O)", description="median cond(O) over the full-rank steps"),
    "cond_max": MetricInfo("min", label="max. cond(O)", description="largest cond(O) over the full-rank steps"),
    "unobservable_steps": MetricInfo("min", "steps", label="unobservable steps", description="steps with rank O < 2"),
    "unobservable_bias_steps": MetricInfo("min", "steps", label="bias-unobservable steps",
                                          description="steps with rank O3 < 3"),
    "tcm_steps": MetricInfo(None, "steps", label="TCM steps", description="steps chosen by TCM"),
    "n_steps": MetricInfo(None, "steps", label="steps"),
    "front_steps": MetricInfo(None, "steps", label="scored fronts", description="steps whose front was scored"),
    "front_grid_dv": MetricInfo(None, "m/s", label="grid speed step", description="reference-front grid spacing in speed"),
    "front_grid_domega_deg": MetricInfo(None, "deg/s", label="grid turn-rate step",
                                        description="reference-front grid spacing in turn rate"),
    **INDICATOR_INFO,
    "gd": MetricInfo("min", headline=True, label="GD", description=INDICATOR_INFO["gd"].description),
    "igd": MetricInfo("min", headline=True, label="IGD", description=INDICATOR_INFO["igd"].description),
    "igd_plus_norm": MetricInfo("min", label="norm. IGD+",
                                description="IGD+ on objectives normalised by the reference front"),
    "hv_raw": MetricInfo("max", label="raw HV", description="hypervolume in raw units"),
    **_fixed_time_info,
}


def score_front(obtained: np.ndarray, reference: np.ndarray, hv_margin: float = 0.1) -> dict[str, float]:
    """:func:`harness.indicators.metrics.front_quality` plus IGD+ on normalised objectives and hypervolume in raw units.

    The raw hypervolume's reference point is the reference front's nadir pushed out by ``hv_margin`` of its
    span (the same point the normalised ``hv`` uses, in raw units).
    """
    scores = front_quality(obtained, reference, hv_margin=hv_margin)
    ideal, nadir = reference.min(axis=0), reference.max(axis=0)
    scores["igd_plus_norm"] = igd_plus(normalise(obtained, ideal, nadir), normalise(reference, ideal, nadir))
    scores["hv_raw"] = hypervolume(obtained, nadir + hv_margin * (nadir - ideal))
    return scores


def episode_metrics(
    trace, r_safe: float, front_scores: list[dict], fixed_scores: dict[float, dict], grid=None
) -> dict[str, float]:
    """The metrics of :data:`METRIC_INFO` from a trace (angles in degrees) and the scored fronts: those of the
    regular steps (``front_scores``) and those at :data:`FRONT_TIMES` (``fixed_scores``, by time)."""
    pos_err = trace["pos_err"].to_numpy()
    bias_err = trace["bias_err_deg"].to_numpy()
    crlb = trace["crlb_pos"].to_numpy()
    cond = trace["cond"].to_numpy()
    speed, turn_rate = trace["v"].to_numpy(), trace["omega"].to_numpy()
    t = trace["t"].to_numpy()
    tail = t >= t[-1] - TAIL_S + 1e-9
    full_rank = trace["rank"].to_numpy() == 2
    # over the full-rank steps: a singular step's cond is inf, and it is counted in unobservable_steps
    cond_observable = cond[full_rank] if full_rank.any() else np.array([np.inf])
    metrics = {
        "pos_rmse": float(np.sqrt(np.mean(pos_err**2))),
        "bias_rmse_deg": float(np.sqrt(np.mean(bias_err**2))),
        "final_pos_err": float(pos_err[-1]),
        "final_bias_err_deg": float(abs(bias_err[-1])),
        "crlb_pos_rmse": float(np.sqrt(np.mean(crlb**2))),
        "final_crlb_pos": float(crlb[-1]),
        "chatter_v": float(np.mean(np.abs(np.diff(speed)))) if len(speed) > 1 else 0.0,
        "chatter_omega_deg": float(np.mean(np.abs(np.diff(turn_rate)))) if len(turn_rate) > 1 else 0.0,
        "min_range": float(trace["range"].min()),
        "tail_range_min": float(trace["range"].to_numpy()[tail].min()),
        "tail_range_max": float(trace["range"].to_numpy()[tail].max()),
        "tail_separation_deg": float(trace["separation_angle"].to_numpy()[tail].mean()),
        "tail_omega_deg": float(turn_rate[tail].mean()),
        "range_violations": float(np.sum(trace["range"].to_numpy() < r_safe)),
        "cbf_violations": float(np.sum(trace["cbf_margin"].to_numpy() < 0.0)),
        "infeasible_steps": float(trace["infeasible"].sum()),
        "cond_median": float(np.median(cond_observable)),
        "cond_max": float(np.max(cond_observable)),
        "unobservable_steps": float(np.sum(~full_rank)),
        "unobservable_bias_steps": float(np.sum(trace["rank_bias"].to_numpy() < 3)),
        "tcm_steps": float(np.sum(trace["chosen_by"] == "tcm")),
        "n_steps": float(len(trace)),
        "front_steps": float(len(front_scores)),
        "front_grid_dv": grid.speed_step if grid else float("nan"),
        "front_grid_domega_deg": float(np.rad2deg(grid.turn_rate_step)) if grid else float("nan"),
    }
    for key in FRONT_QUALITY_KEYS:
        values = [s[key] for s in front_scores]
        metrics[key] = float(np.mean(values)) if values else float("nan")
    for t in FRONT_TIMES:
        scores = fixed_scores.get(t, {})
        for key in ("gd", "igd", "igd_plus", "hv"):
            metrics[f"{key}_t{int(t)}"] = float(scores.get(key, np.nan))
    return metrics
