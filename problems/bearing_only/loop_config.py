"""The configuration keys every bearing-only closed loop shares (this package's loop and
:mod:`problems.bearing_tracking`): their checks, each naming its key, and the step settings built from them.

Values in the configuration's units: degrees (angles, turn rates in deg/s), metres, seconds.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from harness.checks import require, require_range

from .kinematics import INTEGRATORS
from .readings import TOPSIS
from .selection import SELECTIONS
from .step_problem import StepSettings


def check_loop_keys(config: Mapping[str, Any]) -> None:
    """Refuse a bad shared key of ``config`` (a loop's constructor arguments, by name) with
    :class:`harness.checks.ConfigError` naming it."""
    duration, dt, theta0 = config["duration"], config["dt"], config["theta0"]
    selection, integrator, topsis = config["selection"], config["integrator"], config["topsis"]
    v_min, v_max, omega_min, omega_max = config["v_min"], config["v_max"], config["omega_min"], config["omega_max"]
    delta, delta_min, delta_max = config["delta"], config["delta_min"], config["delta_max"]
    noise_std, r_safe, r_switch = config["noise_std"], config["r_safe"], config["r_switch"]
    horizon, rank_rtol, budget = config["horizon"], config["rank_rtol"], config["budget"]
    require(np.isfinite(dt) and dt > 0, "dt", f"must be > 0 s, got {dt}")
    require(np.isfinite(duration) and duration > 0, "duration", f"must be > 0 s, got {duration}")
    require(duration >= dt, "duration", f"must be at least one step (dt = {dt} s), got {duration}")
    require(selection in SELECTIONS, "selection", f"must be one of {', '.join(SELECTIONS)}, got {selection!r}")
    require(integrator in INTEGRATORS, "integrator", f"must be one of {', '.join(INTEGRATORS)}, got {integrator!r}")
    require(topsis in TOPSIS, "topsis", f"must be one of {', '.join(TOPSIS)}, got {topsis!r}")
    # an initial heading past a full turn would be wrapped without a word: the documented range is one turn
    require(-180.0 <= theta0 <= 180.0, "theta0", f"must be within [-180, 180] deg, got {theta0:g}")
    require(v_min > 0, "v_min", f"must be > 0 m/s (the CBF and observability need V > 0), got {v_min}")
    require_range(v_min, v_max, "v_min")
    require_range(omega_min, omega_max, "omega_min")
    require(delta_min >= 0, "delta_min", f"must be >= 0 1/s, got {delta_min}")
    require_range(delta_min, delta_max, "delta_min")
    require(delta is None or delta > 0, "delta", f"must be null (optimized) or > 0 1/s, got {delta}")
    require(noise_std > 0, "noise_std", f"must be > 0 deg, got {noise_std}")
    require(r_safe >= 0, "r_safe", f"must be >= 0 m, got {r_safe}")
    require(r_switch >= 0, "r_switch", f"must be >= 0 m, got {r_switch}")
    require(horizon >= 1, "horizon", f"must be >= 1 step, got {horizon}")
    require(0 < rank_rtol < 1, "rank_rtol", f"must be in (0, 1), got {rank_rtol}")
    require(budget is None or budget >= 1, "budget", f"must be >= 1 evaluation per step or null, got {budget}")


def step_settings(config: Mapping[str, Any]) -> StepSettings:
    """The step problems' :class:`.step_problem.StepSettings` from checked keys (turn rates converted to rad/s)."""
    delta = config["delta"]
    return StepSettings(
        v_min=float(config["v_min"]),
        v_max=float(config["v_max"]),
        omega_min=float(np.deg2rad(config["omega_min"])),
        omega_max=float(np.deg2rad(config["omega_max"])),
        delta_min=float(config["delta_min"]),
        delta_max=float(config["delta_max"]),
        fixed_delta=None if delta is None else float(delta),
        r_safe=float(config["r_safe"]),
        dt=float(config["dt"]),
        horizon=int(config["horizon"]),
        integrator=config["integrator"],
        max_evals=config["budget"],
    )
