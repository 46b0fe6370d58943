"""pymoo's NSGA-II and scipy's SLSQP on the bearing-only step problem: where a step's time goes, what is the
libraries' own floor, and what pymoo's duplicate elimination costs and changes.

Measured side by side in one run, on the step problems of 20 states along one default episode
(``BearingOnlyProblem.benchmark_steps``), every optimizer at the task's budget of 1100 evaluations per step:

1. NSGA-II through the adapter (``optimizers.pymoo_adapter``) against pymoo's own ``pymoo.optimize.minimize``
   on the same problem and budget (11 generations of 100), and the time inside the step problem's ``evaluate``:
   pymoo's own loop without it is pymoo's floor (per generation);
2. duplicate elimination on and off: matings per generation (pymoo re-runs mating until it has enough offspring
   that are not duplicates), time per step, the fronts' IGD against the step's reference front and their size,
   and short episodes (pos_rmse, the episode's mean front IGD);
3. SQP: time per step, the time inside ``evaluate``, scipy's own cost per SLSQP iteration (a 3-variable
   quadratic with analytic gradients and the same constraint count) times the iterations our subproblems take,
   and what is left: the harness's own (``optimizers/sqp.py``: caching, finite differences).

Times are CPU time of this process (``time.process_time``), medians over ``--repeats`` passes over the 20 steps,
the passes of the runs compared interleaved; read the ratios. Run from the repository root::

    python benchmarks/library_floors.py                 # prints the Markdown tables
    python benchmarks/library_floors.py --episodes 0    # without the short episodes (about 1 minute)
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from harness.config import compose
from harness.running.measure import MeasuredOptimizer
from harness.running.runner import streams


def _build(overrides: list[str], group: str):
    from hydra.utils import instantiate

    return instantiate(compose(overrides)[group], _convert_="all")


def step_problems(n_states: int = 20):
    problem = _build([], "problem")
    measured = MeasuredOptimizer(_build([], "optimizer"), streams(0)[1])
    return problem, problem.benchmark_steps(measured, streams(0)[0], n_states)


class Timed:
    """A view of a step problem that sums the CPU seconds spent in its ``evaluate``."""

    def __init__(self, problem):
        self.problem, self.seconds = problem, 0.0

    def __getattr__(self, name):
        return getattr(self.problem, name)

    def evaluate(self, X):
        start = time.process_time()
        out = self.problem.evaluate(X)
        self.seconds += time.process_time() - start
        return out


def per_step_ms(runs: dict, steps, repeats: int) -> dict[str, float]:
    """CPU milliseconds per step of each ``run(step)``: the median over ``repeats`` passes over the steps, the
    runs' passes interleaved (so that a change of load on the machine falls on all of them), one warm-up each."""
    for run in runs.values():
        for step in steps[:2]:
            run(step)
    passes = {name: [] for name in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            start = time.process_time()
            for step in steps:
                run(step)
            passes[name].append((time.process_time() - start) / len(steps))
    return {name: float(np.median(times) * 1e3) for name, times in passes.items()}


# ----------------------------------------------------------------------------------------------- NSGA-II
def nsga2_rows(steps, repeats: int) -> list[str]:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    from optimizers.pymoo_adapter import PymooAlgorithm, _AsPymoo

    adapter = PymooAlgorithm("nsga2")
    seeds = iter(range(10**6))

    def through_adapter(step):
        adapter.minimize(step, np.random.default_rng(next(seeds)))

    def through_pymoo(step):
        minimize(_AsPymoo.cls()(step), NSGA2(pop_size=100), ("n_gen", 11), seed=next(seeds), verbose=False)

    timed = [Timed(step) for step in steps]
    ms = per_step_ms({"adapter": through_adapter, "pymoo": through_pymoo, "build": adapter._build}, steps, repeats)
    ms_adapter, ms_pymoo, ms_build = ms["adapter"], ms["pymoo"], ms["build"]
    for step in timed:
        adapter.minimize(step, np.random.default_rng(0))
    ms_eval = 1e3 * sum(t.seconds for t in timed) / len(timed)
    floor = (ms_pymoo - ms_eval) / 11
    return [
        "| NSGA-II, 100 x (10 + 1) generations | ms per step |",
        "|---|---:|",
        f"| through the adapter (`optimizer=nsga2`) | {ms_adapter:.1f} |",
        f"| pymoo's own `minimize`, same problem and budget | {ms_pymoo:.1f} |",
        f"| of which the step problem's `evaluate` (11 calls of 100 rows) | {ms_eval:.2f} |",
        f"| pymoo's own loop without the evaluations: its floor | {ms_pymoo - ms_eval:.1f} ({floor:.2f} per generation) |",
        f"| the adapter's own: building the algorithm (construction and deep copy) | {ms_build:.2f} |",
    ]


def mating_rounds(steps, eliminate_duplicates: bool) -> tuple[float, float]:
    """Mean matings per generation and mean offspring kept per mating round, over the steps (one seed each)."""
    from pymoo.core.infill import InfillCriterion

    from optimizers.pymoo_adapter import PymooAlgorithm

    rounds: list[int] = []
    original = InfillCriterion.do

    def counting(self, problem, pop, n_offsprings, **kwargs):
        inner, count = self._do, [0]

        def counted(*args, **kw):
            count[0] += 1
            return inner(*args, **kw)

        self._do = counted
        try:
            return original(self, problem, pop, n_offsprings, **kwargs)
        finally:
            del self._do
            rounds.append(count[0])

    InfillCriterion.do = counting
    try:
        optimizer = PymooAlgorithm("nsga2", eliminate_duplicates=eliminate_duplicates)
        for k, step in enumerate(steps):
            optimizer.minimize(step, np.random.default_rng(k))
    finally:
        InfillCriterion.do = original
    generations = np.asarray(rounds, dtype=float)
    return float(generations.mean()), float(100.0 / generations.mean())


def step_fronts(problem, steps, optimizer, seeds) -> tuple[float, float]:
    """Median IGD (Van Veldhuizen's form, as the episode scores it) against each step's reference front, and
    median front size, over steps and seeds."""
    from problems.bearing_only.metrics import score_front

    scores, sizes = [], []
    for step in steps:
        reference = problem.reference_grid.front(step).F
        for seed in seeds:
            front = optimizer.minimize(step, np.random.default_rng(seed))
            F, G = step.evaluate(front.X)
            feasible = np.all(G <= 0, axis=1)
            if feasible.any():
                scores.append(score_front(F[feasible], reference)["igd"])
            sizes.append(len(front))
    return float(np.median(scores)), float(np.median(sizes))


def episodes(overrides: list[str], seeds) -> dict[str, str]:
    """pos_rmse and the episode's IGD over short episodes: median (min-max)."""
    problem = _build(["problem.duration=20", *overrides], "problem")
    optimizer = _build(overrides, "optimizer")
    rmse, igd = [], []
    for seed in seeds:
        problem_rng, optimizer_rng = streams(seed)
        metrics = problem.run(MeasuredOptimizer(optimizer, optimizer_rng), problem_rng).metrics
        rmse.append(metrics["pos_rmse"])
        igd.append(metrics["igd"])
    return {"pos_rmse": f"{np.median(rmse):.2f} ({min(rmse):.2f}-{max(rmse):.2f})",
            "igd": f"{np.median(igd):.3g} ({min(igd):.3g}-{max(igd):.3g})"}


def duplicates_rows(problem, steps, repeats: int, n_episodes: int) -> list[str]:
    from optimizers.pymoo_adapter import PymooAlgorithm

    lines = [
        "| duplicate elimination | matings per generation | ms per step | step front IGD (median) | front size | "
        + ("20 s episodes: pos_rmse m, IGD, median (min-max)" if n_episodes else "") + " |",
        "|---|---:|---:|---:|---:|" + ("---|" if n_episodes else ""),
    ]
    optimizers = {flag: PymooAlgorithm("nsga2", eliminate_duplicates=flag) for flag in (True, False)}
    seeds = iter(range(10**6))
    ms = per_step_ms(
        {flag: (lambda step, o=o: o.minimize(step, np.random.default_rng(next(seeds)))) for flag, o in optimizers.items()},
        steps, repeats,
    )
    for flag, optimizer in optimizers.items():
        rounds, _ = mating_rounds(steps, flag)
        igd, size = step_fronts(problem, steps, optimizer, range(5))
        row = f"| {'on (pymoo default)' if flag else 'off'} | {rounds:.2f} | {ms[flag]:.1f} | {igd:.3g} | {size:.0f} |"
        if n_episodes:
            ep = episodes(["optimizer=nsga2", f"optimizer.eliminate_duplicates={str(flag).lower()}"], range(n_episodes))
            row += f" {ep['pos_rmse']}, {ep['igd']} |"
        lines.append(row)
    return lines


# ----------------------------------------------------------------------------------------------- SQP
def slsqp_iteration_floor(n_var: int, repeats: int = 200) -> float:
    """Seconds per SLSQP iteration of scipy on a quadratic in ``n_var`` unit-box variables with analytic
    gradients and three inequality constraints (the step problem's two and an epsilon bound)."""
    from scipy.optimize import minimize

    rng = np.random.default_rng(0)
    target = np.full(n_var, 0.3)
    constraints = [
        {"type": "ineq", "fun": lambda u: np.array([1.5 - u.sum(), u[0] - 0.05]),
         "jac": lambda u: np.vstack((-np.ones(n_var), np.eye(n_var)[0]))},
        {"type": "ineq", "fun": lambda u: np.array([0.9 - u[1]]), "jac": lambda u: -np.eye(n_var)[1:2]},
    ]
    seconds, iterations = 0.0, 0
    for _ in range(repeats):
        u0 = rng.random(n_var)
        start = time.process_time()
        result = minimize(lambda u: float(((u - target) ** 2).sum()), u0, jac=lambda u: 2 * (u - target),
                          method="SLSQP", bounds=[(0.0, 1.0)] * n_var, constraints=constraints,
                          options={"maxiter": 10, "ftol": 1e-6})
        seconds += time.process_time() - start
        iterations += max(result.nit, 1)
    return seconds / iterations


def sqp_rows(steps, repeats: int) -> list[str]:
    import optimizers.sqp as sqp_module
    from optimizers.sqp import SQP

    optimizer = SQP()
    seeds = iter(range(10**6))
    ms_total = per_step_ms({"sqp": lambda step: optimizer.minimize(step, np.random.default_rng(next(seeds)))}, steps,
                           repeats)["sqp"]
    iterations, subproblems = [], []
    real = sqp_module.scipy_minimize

    def recording(*args, **kwargs):
        result = real(*args, **kwargs)
        iterations.append(max(result.nit, 1))
        return result

    timed = [Timed(step) for step in steps]
    sqp_module.scipy_minimize = recording
    try:
        for k, step in enumerate(timed):
            before = len(iterations)
            optimizer.minimize(step, np.random.default_rng(k))
            subproblems.append(len(iterations) - before)
    finally:
        sqp_module.scipy_minimize = real
    ms_eval = 1e3 * sum(t.seconds for t in timed) / len(timed)
    per_step_iterations = sum(iterations) / len(steps)
    ms_scipy = slsqp_iteration_floor(steps[0].n_var) * per_step_iterations * 1e3
    rest = ms_total - ms_eval - ms_scipy
    return [
        "| SQP at 1100 evaluations per step | ms per step |",
        "|---|---:|",
        f"| whole call | {ms_total:.1f} |",
        f"| the step problem's `evaluate` ({np.mean(subproblems):.0f} subproblems, {per_step_iterations:.0f} SLSQP "
        f"iterations per step) | {ms_eval:.1f} |",
        f"| scipy's SLSQP floor: its cost per iteration on a free quadratic x {per_step_iterations:.0f} iterations | {ms_scipy:.1f} |",
        f"| the rest: the harness's own (cache, finite differences, scalarisation) | {rest:.1f} |",
    ]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=5, help="20 s episodes per duplicate setting (0: none)")
    args = parser.parse_args(argv)
    problem, steps = step_problems()
    import pymoo
    import scipy

    lines = [
        f"Machine: {platform.machine()}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"pymoo {pymoo.__version__}, scipy {scipy.__version__}.",
        "",
        *nsga2_rows(steps, args.repeats),
        "",
        *duplicates_rows(problem, steps, args.repeats, args.episodes),
        "",
        *sqp_rows(steps, args.repeats),
    ]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
