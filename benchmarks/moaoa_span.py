"""MOAOA's span on the bearing-only step problem: AOA's ``s = mu (ub - lb) + lb`` against ``s = mu (ub - lb)``.

For each reading (``optimizer.span=aoa``, the faithful default, and ``optimizer.span=relative``):

1. the span per decision variable ``(V, omega, delta)`` in the step problem's box;
2. on the step problems of 20 states along one default episode (``BearingOnlyProblem.benchmark_steps``), 5 seeds
   each, at the task's 1100 evaluations, of the turn rates MOAOA evaluated after its initial population: the
   share of the box's width between their 5th and 95th percentiles, the shares within 1% of the width from
   zero and on a bound; the front's turn-rate extent and its IGD against the step's reference front (Van
   Veldhuizen's form, as the episode scores fronts);
3. whole default episodes (100 s) at ``--seeds`` paired seeds: median pos_rmse, the episode's mean front IGD,
   and the median share of steps whose chosen turn rate is within 1% of the box's width from zero.

Run from the repository root::

    python benchmarks/moaoa_span.py             # 10 seeds (about 3 minutes)
    python benchmarks/moaoa_span.py --seeds 3
"""

from __future__ import annotations

import argparse

import numpy as np
from hydra.utils import instantiate

from harness.config import compose
from harness.running.measure import MeasuredOptimizer
from harness.running.runner import streams
from optimizers.moaoa import SPANS, MOAOA
from problems.bearing_only.metrics import score_front


class Watching:
    """A view of a step problem that keeps every row evaluated after the first (initial) batch."""

    def __init__(self, problem):
        self.problem, self.batches = problem, []

    def __getattr__(self, name):
        return getattr(self.problem, name)

    def evaluate(self, X):
        self.batches.append(np.array(X))
        return self.problem.evaluate(X)


def step_study(problem, steps, span: str, seeds) -> dict[str, float]:
    coverage, igd, extent, at_zero, at_bound = [], [], [], [], []
    width = problem.settings.xu[1] - problem.settings.xl[1]
    for step in steps:
        reference = problem.reference_grid.front(step).F
        for seed in seeds:
            watched = Watching(step)
            front = MOAOA(span=span).minimize(watched, np.random.default_rng(seed))
            moved = np.concatenate(watched.batches[1:])[:, 1]
            coverage.append(float(np.ptp(np.percentile(moved, [5, 95])) / width))
            at_zero.append(float(np.mean(np.abs(moved) < 0.01 * width)))
            at_bound.append(float(np.mean((moved <= step.xl[1]) | (moved >= step.xu[1]))))
            extent.append(float(np.ptp(front.X[:, 1]) / width))
            F, G = step.evaluate(front.X)
            feasible = np.all(G <= 0, axis=1)
            if feasible.any():
                igd.append(score_front(F[feasible], reference)["igd"])
    return {"coverage": float(np.median(coverage)), "igd": float(np.median(igd)), "extent": float(np.median(extent)),
            "at_zero": float(np.mean(at_zero)), "at_bound": float(np.mean(at_bound))}


def episode_study(span: str, seeds) -> dict[str, float]:
    problem = instantiate(compose([]).problem, _convert_="all")
    width = problem.settings.xu[1] - problem.settings.xl[1]  # rad/s; the trace is in deg/s
    rmse, igd, near_zero = [], [], []
    for seed in seeds:
        problem_rng, optimizer_rng = streams(seed)
        result = problem.run(MeasuredOptimizer(MOAOA(span=span), optimizer_rng), problem_rng)
        rmse.append(result.metrics["pos_rmse"])
        igd.append(result.metrics["igd"])
        omega = np.deg2rad(result.trace["omega"].to_numpy())
        near_zero.append(float(np.mean(np.abs(omega) < 0.01 * width)))
    return {"pos_rmse": float(np.median(rmse)), "igd": float(np.median(igd)), "near_zero": float(np.median(near_zero))}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="paired seeds of whole episodes")
    args = parser.parse_args(argv)
    problem = instantiate(compose([]).problem, _convert_="all")
    steps = problem.benchmark_steps(MeasuredOptimizer(instantiate(compose([]).optimizer), streams(0)[1]), streams(0)[0], 20)
    xl, xu = problem.settings.xl, problem.settings.xu
    lines = [
        f"Step problem box: V [{xl[0]:g}, {xu[0]:g}] m/s, omega [{xl[1]:.4f}, {xu[1]:.4f}] rad/s, "
        f"delta [{xl[2]:g}, {xu[2]:g}] 1/s; mu = 0.499.",
        "",
        "| span | s_V (m/s) | s_omega (rad/s) | s_delta (1/s) | evaluated omegas: 5-95% range, near 0, at a bound | "
        "front's omega extent | step front IGD | episodes: pos_rmse (m) | episode IGD | steps with omega near 0 |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for span in SPANS:
        s = 0.499 * (xu - xl) + (xl if span == "aoa" else 0.0)
        steps_result = step_study(problem, steps, span, range(5))
        episodes = episode_study(span, range(args.seeds))
        lines.append(
            f"| {span} | {s[0]:.3f} | {s[1]:.2e} | {s[2]:.4f} | {steps_result['coverage']:.0%}, "
            f"{steps_result['at_zero']:.0%}, {steps_result['at_bound']:.0%} | "
            f"{steps_result['extent']:.0%} | {steps_result['igd']:.3g} | {episodes['pos_rmse']:.2f} | "
            f"{episodes['igd']:.3g} | {episodes['near_zero']:.0%} |"
        )
    lines += ["", f"Episodes: default problem (100 s), seeds 0..{args.seeds - 1}, medians; steps: 20 states x 5 seeds."]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
