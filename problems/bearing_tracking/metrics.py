"""What one tracking episode reports (docs/bearing_tracking.md, "Metrics"): the declarations and their computation
from the trace (angles in degrees there).

The metrics the stationary loop also reports keep its declarations (:data:`problems.bearing_only.metrics.METRIC_INFO`).
"""

from __future__ import annotations

import numpy as np

from harness.api import MetricInfo
from problems.bearing_only.metrics import METRIC_INFO as STATIONARY_INFO

#: the stationary loop's metrics that mean the same here
SHARED = (
    "bias_rmse_deg", "final_pos_err", "final_bias_err_deg", "chatter_v", "chatter_omega_deg", "range_violations",
    "cbf_violations", "infeasible_steps", "cond_median", "unobservable_steps", "tcm_steps", "n_steps",
)

METRIC_INFO: dict[str, MetricInfo] = {
    "pos_rmse": MetricInfo("min", "m", headline=True, label="pos. RMSE",
                           description="RMS over the steps of the target position error"),
    "vel_rmse": MetricInfo("min", "m/s", headline=True, label="vel. RMSE",
                           description="RMS over the steps of the target velocity error"),
    **{key: STATIONARY_INFO[key] for key in SHARED[:1]},
    "min_range": MetricInfo(None, "m", headline=True, label="min. range",
                            description="closest true range to the moving target (R_safe is the floor)"),
    "pos_rmse_over_pcrb": MetricInfo("min", label="pos. RMSE / PCRB",
                                     description="pos_rmse over pcrb_pos_rmse: 1 is an efficient estimator; below 1 "
                                     "is a lucky run (the bound holds for the Monte Carlo mean, x0 = random)"),
    "pcrb_pos_rmse": MetricInfo(None, "m", label="PCRB pos. RMSE",
                                description="RMS over the steps of the posterior CRLB on the position error"),
    "pcrb_vel_rmse": MetricInfo(None, "m/s", label="PCRB vel. RMSE",
                                description="RMS over the steps of the posterior CRLB on the velocity error"),
    "final_pcrb_pos": MetricInfo(None, "m", label="final PCRB pos.", description="the position PCRB at the last step"),
    "final_vel_err": MetricInfo("min", "m/s", label="final vel. error", description="velocity error at the last step"),
    "nees_mean": MetricInfo(None, label="mean NEES",
                            description="mean over the steps of the normalised estimation error squared of "
                                        "[x, y, v_x, v_y] (4 for a consistent filter)"),
    **{key: STATIONARY_INFO[key] for key in SHARED[1:]},
}


def rms(values) -> float:
    return float(np.sqrt(np.mean(np.square(values))))


def mean_step(values) -> float:
    """Mean absolute change between consecutive steps (0 for one step)."""
    return float(np.mean(np.abs(np.diff(values)))) if len(values) > 1 else 0.0


def episode_metrics(trace, r_safe: float) -> dict[str, float]:
    """The metrics of :data:`METRIC_INFO` from an episode's trace."""
    full_rank = trace["rank"].to_numpy() == 2
    cond = trace["cond"].to_numpy()
    ranges = trace["range"].to_numpy()
    pos_rmse, pcrb_pos_rmse = rms(trace["pos_err"]), rms(trace["pcrb_pos"])
    metrics = {
        "pos_rmse": pos_rmse,
        "vel_rmse": rms(trace["vel_err"]),
        "bias_rmse_deg": rms(trace["bias_err_deg"]),
        "min_range": float(ranges.min()),
        "pos_rmse_over_pcrb": pos_rmse / pcrb_pos_rmse,
        "pcrb_pos_rmse": pcrb_pos_rmse,
        "pcrb_vel_rmse": rms(trace["pcrb_vel"]),
        "final_pcrb_pos": float(trace["pcrb_pos"].iloc[-1]),
        "final_vel_err": float(trace["vel_err"].iloc[-1]),
        "nees_mean": float(trace["nees"].mean()),
        "final_pos_err": float(trace["pos_err"].iloc[-1]),
        "final_bias_err_deg": float(abs(trace["bias_err_deg"].iloc[-1])),
        "chatter_v": mean_step(trace["v"].to_numpy()),
        "chatter_omega_deg": mean_step(trace["omega"].to_numpy()),
        "range_violations": float(np.sum(ranges < r_safe)),
        "cbf_violations": float(np.sum(trace["cbf_margin"].to_numpy() < 0.0)),
        "infeasible_steps": float(trace["infeasible"].sum()),
        # over the full-rank steps: a singular step's cond is inf, and it is counted in unobservable_steps
        "cond_median": float(np.median(cond[full_rank])) if full_rank.any() else float("nan"),
        "unobservable_steps": float(np.sum(~full_rank)),
        "tcm_steps": float(np.sum(trace["chosen_by"] == "tcm")),
        "n_steps": float(len(trace)),
    }
    return {key: metrics[key] for key in METRIC_INFO}
