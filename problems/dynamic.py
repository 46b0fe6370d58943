"""The dynamic DF problems of the CEC 2018 competition as closed loops: ``problem=dynamic problem.name=df1 ... df14``.

A run is a sequence of environments. Call ``c = 1, 2, ...`` of the optimizer sees the problem frozen at the time
:func:`time_of_call` gives (the official code's formula on a clock that counts calls), with the task's budget
``max_evals``; its front is scored against that environment's true front (:func:`true_front`), and the run
reports the means over the environments: ``migd`` (IGD, the mean-distance form the competition uses) and
``mhv`` (hypervolume of the normalised front, reference point 1.1, as :func:`harness.indicators.metrics.front_quality`).

The objectives (:func:`objectives`) follow the technical report (S. Jiang, S. Yang, X. Yao, K. C. Tan,
M. Kaiser, N. Krasnogor, "Benchmark Problems for CEC2018 Competition on Dynamic Multiobjective Optimisation",
Newcastle University, 2018), written here, not taken from pymoo: pymoo's DF10 uses ``sin(4 pi (x1 + x2))``
(the authors' MATLAB code) where the report has ``2 pi``, and its DF12 has ``k = 10 sin(pi t)``, ``r = 1`` and
a product over the whole population instead of per row. ``docs/dynamic.md`` lists the sources and the choices.

The true front of an environment is the image of a fine sample of its Pareto set (known in closed form for every
DF problem, :func:`optimal_set`), non-dominated points only: it respects the box (DF4's set leaves ``[-2, 2]``
for some ``t``, where the analytic curve pymoo draws does not) and the disconnected fronts (DF5, DF9, DF12, DF13)
come out of the filter.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from harness.api import ArchiveColumn, Figures, MetricInfo, MOProblem, NullProgress, RunResult
from harness.checks import require
from harness.indicators.dominance import nondominated_mask

#: the problems and their numbers of objectives
N_OBJ = {f"df{i}": 2 if i <= 9 else 3 for i in range(1, 15)}
NAMES = tuple(N_OBJ)
#: the official code's first change: "the first change occurs after T0 generations" (cec2018_DF.m, T0=50)
OFFICIAL_T0 = 50
#: environments whose obtained and true fronts a run keeps (``RunResult.tables["fronts"]``), evenly spread
N_KEPT_FRONTS = 4
#: true-front points kept per environment in that table (the figure's line; the scores use the whole front)
N_KEPT_TRUE = 300

_SINGLE, _DOUBLE = ArchiveColumn("float32"), ArchiveColumn("float64")


# ----------------------------------------------------------------------------------------------- time
def official_time(tau: int, tau_t: int, n_t: int, t0: int = OFFICIAL_T0) -> float:
    """The authors' code (cec2018_DF.m and its C++ twin): ``tau_tmp = max(tau + taut - (T0 + 1), 0)``,
    ``t = 1/nt floor(tau_tmp / taut)``; ``tau`` counts generations from 1, the first change comes at ``T0 + 1``."""
    return math.floor(max(tau + tau_t - (t0 + 1), 0) / tau_t) / n_t


def pymoo_time(tau: int, tau_t: int, n_t: int) -> float:
    """pymoo's ``DynamicTestProblem.time``: ``1 / nt * (tau // taut)`` (the report's ``t = 1/nt floor(tau/taut)``,
    no ``T0``; pymoo's counter starts at ``tau = 1``)."""
    return 1 / n_t * (tau // tau_t)


def time_of_call(call: int, n_t: int, t0_calls: int = 1) -> float:
    """The time of optimizer call ``call`` (from 1): :func:`official_time` on a clock that counts calls, one
    call per environment (``taut = 1``) and the first change after ``t0_calls`` calls (``T0 = t0_calls``), so
    call ``t0_calls + k`` sees ``t = k / n_t``."""
    return official_time(call, 1, n_t, t0_calls)


# ------------------------------------------------------------------------------------------- problems
def bounds(name: str, n_var: int) -> tuple[np.ndarray, np.ndarray]:
    """The box of DF ``name`` with ``n_var`` variables (the report's)."""
    xl, xu = np.zeros(n_var), np.ones(n_var)
    if name == "df3":
        xl[1:], xu[1:] = -1.0, 2.0
    elif name == "df4":
        xl[:], xu[:] = -2.0, 2.0
    elif name in ("df5", "df6", "df8", "df9"):
        xl[1:] = -1.0
    elif name == "df7":
        xl[0], xu[0] = 1.0, 4.0
    elif name in ("df10", "df12", "df13", "df14"):
        xl[2:] = -1.0
    return xl, xu


def objectives(name: str, X: np.ndarray, t: float) -> np.ndarray:
    """``F (n, n_obj)`` of DF ``name`` at time ``t`` for the rows of ``X (n, n_var)`` (the report's formulas;
    ``x[:, 0]`` is the report's ``x_1``)."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    x1, n = X[:, 0], X.shape[1]
    s = math.sin(0.5 * math.pi * t)
    G = s
    if name == "df1":
        G, H = abs(s), 0.75 * s + 1.25
        g = 1 + ((X[:, 1:] - G) ** 2).sum(axis=1)
        return np.column_stack([x1, g * (1 - (x1 / g) ** H)])
    if name == "df2":
        G = abs(s)
        r = int(math.floor((n - 1) * G))  # the report's r = 1 + floor((n - 1) G), 1-based
        xr = X[:, r]
        g = 1 + ((np.delete(X, r, axis=1) - G) ** 2).sum(axis=1)
        return np.column_stack([xr, g * (1 - (xr / g) ** 0.5)])
    if name == "df3":
        H = G + 1.5
        g = 1 + ((X[:, 1:] - G - x1[:, None] ** H) ** 2).sum(axis=1)
        return np.column_stack([x1, g * (1 - (x1 / g) ** H)])
    if name == "df4":
        a, b = s, 1 + abs(math.cos(0.5 * math.pi * t))
        c, H = max(abs(a), a + b), 1.5 + a
        i = np.arange(2, n + 1)
        g = 1 + ((X[:, 1:] - a * (x1[:, None] / c) ** 2 / i) ** 2).sum(axis=1)
        return np.column_stack([g * np.abs(x1 - a) ** H, g * np.abs(x1 - a - b) ** H])
    if name == "df5":
        w = math.floor(10 * G)
        g = 1 + ((X[:, 1:] - G) ** 2).sum(axis=1)
        ripple = 0.02 * np.sin(w * math.pi * x1)
        return np.column_stack([g * (x1 + ripple), g * (1 - x1 + ripple)])
    if name == "df6":
        a = 0.2 + 2.8 * abs(G)
        y = X[:, 1:] - G
        g = 1 + (abs(G) * y**2 - 10 * np.cos(2 * math.pi * y) + 10).sum(axis=1)
        ripple = 0.1 * np.sin(3 * math.pi * x1)
        return np.column_stack([g * (x1 + ripple) ** a, g * (1 - x1 + ripple) ** a])
    if name == "df7":
        a = 5 * math.cos(0.5 * math.pi * t)
        g = 1 + ((X[:, 1:] - 1 / (1 + np.exp(a * (x1[:, None] - 2.5)))) ** 2).sum(axis=1)
        return np.column_stack([g * (1 + t) / x1, g * x1 / (1 + t)])
    if name == "df8":
        a, beta = 2.25 + 2 * math.cos(2 * math.pi * t), 1.0  # the report's recommended beta (100 G^2: diversity)
        g = 1 + ((X[:, 1:] - (G * np.sin(4 * math.pi * x1**beta) / (1 + abs(G)))[:, None]) ** 2).sum(axis=1)
        ripple = 0.1 * np.sin(3 * math.pi * x1)
        return np.column_stack([g * (x1 + ripple), g * (1 - x1 + ripple) ** a])
    if name == "df9":
        N = 1 + math.floor(10 * abs(s))
        g = 1 + ((X[:, 1:] - np.cos(4 * t + x1[:, None] + X[:, :-1])) ** 2).sum(axis=1)
        m = np.maximum(0.0, (0.1 + 0.5 / N) * np.sin(2 * N * math.pi * x1))
        return np.column_stack([g * (x1 + m), g * (1 - x1 + m)])
    x2 = X[:, 1]
    half1, half2 = 0.5 * math.pi * x1, 0.5 * math.pi * x2
    if name == "df10":
        H = 2.25 + 2 * math.cos(0.5 * math.pi * t)
        g = 1 + ((X[:, 2:] - (np.sin(2 * math.pi * (x1 + x2)) / (1 + abs(G)))[:, None]) ** 2).sum(axis=1)
        return np.column_stack([
            g * np.sin(half1) ** H,
            g * (np.sin(half2) * np.cos(half1)) ** H,
            g * (np.cos(half2) * np.cos(half1)) ** H,
        ])
    if name == "df11":
        G = abs(s)
        g = 1 + G + ((X[:, 2:] - 0.5 * G * x1[:, None]) ** 2).sum(axis=1)
        y1 = math.pi * G / 6 + (math.pi / 2 - math.pi * G / 3) * x1
        y2 = math.pi * G / 6 + (math.pi / 2 - math.pi * G / 3) * x2
        return np.column_stack([g * np.sin(y1), g * np.sin(y2) * np.cos(y1), g * np.cos(y2) * np.cos(y1)])
    if name == "df12":
        k = math.floor(10 * math.sin(math.pi * t))
        r = 1 - k % 2
        steps = np.abs(np.prod(np.sin(np.floor(k * (2 * X[:, :2] - r)) * math.pi / 2), axis=1))
        g = 1 + ((X[:, 2:] - np.sin(t * x1)[:, None]) ** 2).sum(axis=1) + steps
        return np.column_stack([
            g * np.cos(half2) * np.cos(half1), g * np.sin(half2) * np.cos(half1), g * np.sin(half1),
        ])
    if name == "df13":
        p = math.floor(6 * G)
        g = 1 + ((X[:, 2:] - G) ** 2).sum(axis=1)
        f3 = sum(np.sin(h) ** 2 + np.sin(h) * np.cos(p * math.pi * x) ** 2 for h, x in ((half1, x1), (half2, x2)))
        return np.column_stack([g * np.cos(half1) ** 2, g * np.cos(half2) ** 2, g * f3])
    if name == "df14":
        g = 1 + ((X[:, 2:] - G) ** 2).sum(axis=1)
        y = 0.5 + G * (x1 - 0.5)
        wave = y + 0.05 * np.sin(6 * math.pi * y)
        return np.column_stack([
            g * (1 - y + 0.05 * np.sin(6 * math.pi * y)),
            g * (1 - x2 + 0.05 * np.sin(6 * math.pi * x2)) * wave,
            g * (x2 + 0.05 * np.sin(6 * math.pi * x2)) * wave,
        ])
    raise ValueError(f"unknown DF problem {name!r}; available: {', '.join(NAMES)}")


def optimal_set(name: str, t: float, n_var: int, n_points: int) -> np.ndarray:
    """A sample of the Pareto set of DF ``name`` at ``t``: ``n_points`` values of the free variable (two-objective
    problems) or a grid of about ``n_points`` values of the two free ones (three objectives), the other variables
    where the report's ``g`` is smallest (DF4's free variable cut to the box)."""
    s = math.sin(0.5 * math.pi * t)
    if N_OBJ[name] == 2:
        u = np.linspace(0.0, 1.0, n_points)
        X = np.empty((n_points, n_var))
        X[:, 0] = u
        if name == "df1":
            X[:, 1:] = abs(s)
        elif name == "df2":
            r = int(math.floor((n_var - 1) * abs(s)))
            X[:] = abs(s)
            X[:, r] = u
        elif name == "df3":
            X[:, 1:] = s + (u ** (s + 1.5))[:, None]
        elif name == "df4":
            a, b = s, 1 + abs(math.cos(0.5 * math.pi * t))
            X[:, 0] = a + u * (min(a + b, 2.0) - a)
            X[:, 1:] = a * (X[:, [0]] / max(abs(a), a + b)) ** 2 / np.arange(2, n_var + 1)
        elif name in ("df5", "df6"):
            X[:, 1:] = s
        elif name == "df7":
            X[:, 0] = 1 + 3 * u
            X[:, 1:] = (1 / (1 + np.exp(5 * math.cos(0.5 * math.pi * t) * (X[:, 0] - 2.5))))[:, None]
        elif name == "df8":
            X[:, 1:] = (s * np.sin(4 * math.pi * u) / (1 + abs(s)))[:, None]
        elif name == "df9":
            for i in range(1, n_var):
                X[:, i] = np.cos(4 * t + u + X[:, i - 1])
        return X
    side = max(2, math.ceil(math.sqrt(n_points)))
    axis = np.linspace(0.0, 1.0, side)
    u1, u2 = (a.ravel() for a in np.meshgrid(axis, axis, indexing="ij"))
    X = np.empty((len(u1), n_var))
    X[:, 0], X[:, 1] = u1, u2
    if name == "df10":
        X[:, 2:] = (np.sin(2 * math.pi * (u1 + u2)) / (1 + abs(s)))[:, None]
    elif name == "df11":
        X[:, 2:] = (0.5 * abs(s) * u1)[:, None]
    elif name == "df12":
        X[:, 2:] = np.sin(t * u1)[:, None]
    else:  # df13, df14
        X[:, 2:] = s
    return X


def true_front(name: str, t: float, n_var: int = 10, n_points: int = 1000) -> np.ndarray:
    """The non-dominated image of :func:`optimal_set`: the environment's Pareto front, sorted by ``f1``."""
    F = objectives(name, optimal_set(name, t, n_var, n_points), t)
    F = F[nondominated_mask(F)]
    return F[np.argsort(F[:, 0], kind="stable")]


class Environment(MOProblem):
    """DF ``name`` frozen at time ``t``: what one optimizer call minimises."""

    def __init__(self, name: str, n_var: int, t: float, max_evals: int | None = None, n_front_points: int = 1000):
        xl, xu = bounds(name, n_var)
        super().__init__(n_var, N_OBJ[name], 0, xl, xu, max_evals)
        self.name, self.t = name, float(t)
        self.n_front_points = int(n_front_points)
        self._front = None

    def evaluate(self, X):
        F = objectives(self.name, X, self.t)
        return F, np.zeros((len(F), 0))

    def reference_front(self) -> np.ndarray:
        """This environment's true front (:func:`true_front`), computed once."""
        if self._front is None:
            self._front = true_front(self.name, self.t, self.n_var, self.n_front_points)
        return self._front


# -------------------------------------------------------------------------------------------- the loop
class DynamicProblem:
    """A closed loop on a DF problem: one optimizer call per environment, each scored against its true front.

    Parameters
    ----------
    name : ``df1`` ... ``df14`` (two objectives up to DF9, three from DF10).
    n_var : decision variables (the report's 10; at least 2, DF10-DF14 at least 3).
    n_t : severity of change: ``t`` grows by ``1 / n_t`` at each change (the competition's 10).
    changes : environmental changes in a run; the run has ``changes + 1`` environments, ``t = 0, 1/n_t, ...``.
    max_evals : the task's evaluation budget of one call, which is one environment: the frequency of change in
        evaluations (the competition's ``tau_t = 10`` generations of 100 = 1000).
    t0_calls : calls at ``t = 0`` before the first change (the official code's ``T0``, counted in calls; each
        environment is scored by its last call, so more than 1 only repeats the first environment: see
        ``docs/dynamic.md``).
    n_front_points : about the size of each environment's true front.
    """

    #: the behaviour's version (harness.api.BenchmarkProblem.version)
    version = "1"
    metric_info = {
        "migd": MetricInfo("min", headline=True, label="MIGD",
                           description="mean over environments of IGD (mean distance from each true-front point "
                                       "to the nearest obtained point)"),
        "mhv": MetricInfo("max", headline=True, label="MHV",
                          description="mean over environments of the hypervolume of the front normalised by the "
                                      "environment's true front (ideal 0, nadir 1), reference point 1.1"),
        "mhv_ratio": MetricInfo("max", label="MHV ratio",
                                description="mean over environments of HV over the true front's own HV"),
        "migd_plus": MetricInfo("min", label="MIGD+", description="mean over environments of IGD+"),
        "igd_last": MetricInfo("min", label="IGD (last)", description="IGD in the last environment"),
        "n_environments": MetricInfo(None, "environments", description="environments in the run (changes + 1)"),
    }
    figures = Figures(run="problems.dynamic:draw_run", sweep="problems.dynamic:draw_sweep")
    archive = {
        "trace": {"call": ArchiveColumn("int32"), "t": _DOUBLE, "igd": _SINGLE, "igd_plus": _SINGLE, "hv": _SINGLE,
                  "hv_ratio": _SINGLE, "n_front": ArchiveColumn("int32")},
        "fronts": {"call": ArchiveColumn("int32"), "t": _DOUBLE, "kind": ArchiveColumn("category"),
                   "f1": _SINGLE, "f2": _SINGLE, "f3": _SINGLE},
    }

    def __init__(
        self,
        name: str = "df1",
        n_var: int = 10,
        n_t: int = 10,
        changes: int = 30,
        max_evals: int = 1000,
        t0_calls: int = 1,
        n_front_points: int = 1000,
    ):
        require(name in N_OBJ, "name", f"unknown DF problem {name!r}; available: df1 ... df14")
        require(n_var >= N_OBJ[name], "n_var", f"{name} needs at least {N_OBJ[name]} variables, got {n_var}")
        require(n_t >= 1, "n_t", f"must be >= 1, got {n_t}")
        require(changes >= 0, "changes", f"must be >= 0, got {changes}")
        require(max_evals >= 1, "max_evals", f"must be >= 1, got {max_evals}")
        require(t0_calls >= 1, "t0_calls", f"must be >= 1, got {t0_calls}")
        require(n_front_points >= 10, "n_front_points", f"must be >= 10, got {n_front_points}")
        self.name, self.n_var, self.n_t, self.changes = name, int(n_var), int(n_t), int(changes)
        self.max_evals, self.t0_calls, self.n_front_points = int(max_evals), int(t0_calls), int(n_front_points)

    @property
    def n_calls(self) -> int:
        return self.t0_calls + self.changes

    def times(self) -> list[float]:
        """The time of every call of a run."""
        return [time_of_call(c, self.n_t, self.t0_calls) for c in range(1, self.n_calls + 1)]

    def environment(self, t: float) -> Environment:
        return Environment(self.name, self.n_var, t, self.max_evals, self.n_front_points)

    def true_front(self, t: float) -> np.ndarray:
        return true_front(self.name, t, self.n_var, self.n_front_points)

    def run(self, optimizer, rng: np.random.Generator, progress=NullProgress()) -> RunResult:
        import pandas as pd

        from harness.indicators.metrics import front_quality, igd_mean

        times = self.times()
        kept = set(np.linspace(0, len(times) - 1, min(N_KEPT_FRONTS, len(times))).round().astype(int).tolist())
        rows, fronts = [], []
        progress.start(len(times))
        try:
            for index, t in enumerate(times):
                environment = self.environment(t)
                front = optimizer.minimize(environment)
                reference = environment.reference_front()
                quality = front_quality(front.F, reference)
                row = {"call": index + 1, "t": t, "igd": igd_mean(front.F, reference), "igd_plus": quality["igd_plus"],
                       "hv": quality["hv"], "hv_ratio": quality["hv_ratio"], "n_front": len(front)}
                rows.append(row)
                if index in kept:
                    step = max(1, math.ceil(len(reference) / N_KEPT_TRUE))
                    fronts += [_front_rows(index + 1, t, "true", reference[::step]),
                               _front_rows(index + 1, t, "obtained", front.F)]
                progress.advance(igd=row["igd"])
        finally:
            progress.close()
        trace = pd.DataFrame(rows)
        scored = trace.groupby("t", sort=False).last()  # each environment by its last call (the front at the change)
        metrics = {
            "migd": float(scored["igd"].mean()), "mhv": float(scored["hv"].mean()),
            "mhv_ratio": float(scored["hv_ratio"].mean()), "migd_plus": float(scored["igd_plus"].mean()),
            "igd_last": float(scored["igd"].iloc[-1]), "n_environments": float(len(scored)),
        }
        return RunResult(metrics=metrics, trace=trace, tables={"fronts": pd.concat(fronts, ignore_index=True)})


def _front_rows(call: int, t: float, kind: str, F: np.ndarray):
    import pandas as pd

    table = pd.DataFrame({"call": call, "t": t, "kind": kind, "f1": F[:, 0], "f2": F[:, 1]})
    table["f3"] = F[:, 2] if F.shape[1] > 2 else np.nan
    return table


# --------------------------------------------------------------------------------------------- figures
def _read(run_dir: Path, record: dict, name: str):
    import pandas as pd

    path = Path(run_dir) / f"{name}.csv"
    if path.exists():
        return pd.read_csv(path)
    from harness.results.records import run_table

    return run_table(record, name)


def draw_run(run_dir: Path, out_dir: Path, record: dict, formats=("png",)) -> list[Path]:
    """IGD and HV over the environments; the obtained and true fronts of the kept environments."""
    from harness.report.figures import colors, new_figure, save, suptitle

    trace, fronts = _read(run_dir, record, "trace"), _read(run_dir, record, "fronts")
    if trace is None:
        return []
    config = (record.get("config") or {}).get("problem") or {}
    name = config.get("name", record.get("problem", ""))
    three = fronts is not None and fronts["f3"].notna().any()
    calls = sorted(fronts["call"].unique()) if fronts is not None else []
    fig = new_figure(figsize=(3.2 * max(2, len(calls)), 6.4), layout="constrained")
    grid = fig.add_gridspec(2, max(2, len(calls)) * 2)
    half = max(2, len(calls))
    for position, (column, label) in enumerate((("igd", "IGD (mean distance)"), ("hv", "HV (normalised, ref. 1.1)"))):
        ax = fig.add_subplot(grid[0, position * half:(position + 1) * half])
        ax.plot(trace["t"], trace[column], "o-", ms=3, color=f"C{position}")
        ax.set_xlabel("t")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
    tints = colors(max(1, len(calls)))
    for i, call in enumerate(calls):
        ax = fig.add_subplot(grid[1, 2 * i:2 * i + 2], **({"projection": "3d"} if three else {}))
        for kind, style in (("true", {"color": "k", "s": 2, "alpha": 0.5}), ("obtained", {"color": tints[i], "s": 9})):
            part = fronts[(fronts["call"] == call) & (fronts["kind"] == kind)]
            coords = [part["f1"], part["f2"]] + ([part["f3"]] if three else [])
            ax.scatter(*coords, label=kind, lw=0, **style)
        ax.set_title(f"t = {part['t'].iloc[0] if len(part) else float('nan'):.2f} (call {call})", fontsize=9)
        ax.set_xlabel("f1")
        ax.set_ylabel("f2")
        if three:
            ax.set_zlabel("f3")
        if i == 0:
            ax.legend(fontsize=7)
    metrics = record.get("metrics") or {}
    suptitle(fig, f"{name.upper()}: {record.get('optimizer', '')}, seed {record.get('seed', '')}; "
                  f"MIGD {metrics.get('migd', float('nan')):.4g}, MHV {metrics.get('mhv', float('nan')):.4g}")
    return save(fig, out_dir, "dynamic_run", formats)


def draw_sweep(arms, out_dir: Path, settings: dict) -> list[Path]:
    """Per arm, IGD and HV over the environments: median over the runs, interquartile band."""
    from harness.report.figures import DEFAULT_FORMATS, colors, new_figure, save, suptitle, title
    from harness.results.records import run_table

    fig = new_figure(figsize=(10, 3.8), layout="constrained")
    axes = fig.subplots(1, 2)
    tints = colors(len(arms))
    runs = 0
    for arm, tint in zip(arms, tints):
        tables = [run_table(record, "trace", ["t", "igd", "hv"]) for record in arm.records]
        tables = [table for table in tables if table is not None]
        if not tables:
            continue
        runs += len(tables)
        for ax, column in zip(axes, ("igd", "hv")):
            import pandas as pd

            values = pd.concat([table.groupby("t")[column].last() for table in tables], axis=1)
            q25, q50, q75 = (values.quantile(q, axis=1) for q in (0.25, 0.5, 0.75))
            ax.plot(values.index, q50, color=tint, label=arm.label)
            ax.fill_between(values.index, q25, q75, color=tint, alpha=0.2, lw=0)
    for ax, label in zip(axes, ("IGD (mean distance)", "HV (normalised, ref. 1.1)")):
        ax.set_xlabel("t")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    suptitle(fig, title(settings, "Metric over the environments (line: median over runs; band: quartiles)", runs))
    return save(fig, out_dir, "dynamic_sweep", settings.get("formats", DEFAULT_FORMATS))
