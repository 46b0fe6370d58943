"""The step problem's evaluation, numpy against compiled (``problems/bearing_only/step_kernels.py``), under every
optimizer: CPU ms per step, their ratio, and whether the fronts are the same bit for bit.

Measured side by side in one run, on the step problems of 20 states along one default episode
(``BearingOnlyProblem.benchmark_steps``), each optimizer at the task's budget of 1100 evaluations per step; the
numpy form is :meth:`StepProblem.evaluate_numpy` (what ``evaluate`` was before the kernel). Rounds
alternate the two forms; the first round is a warm-up; medians of the rest. Run from the repository root::

    python benchmarks/step_evaluation.py [--rounds 4] [--optimizers sqp ncmogwo ...]
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from harness.config import group_options
from library_floors import _build, step_problems  # this folder's: run as a script from the repository root
from problems.bearing_only.step_problem import StepProblem


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=4, help="rounds per form, the first a warm-up")
    parser.add_argument("--optimizers", nargs="+", default=group_options("optimizer"))
    args = parser.parse_args()
    _, steps = step_problems(20)
    forms = {"numpy": StepProblem.evaluate_numpy, "compiled": StepProblem.evaluate}
    print(f"Machine: {platform.machine()}, Python {platform.python_version()}, numpy {np.__version__}; "
          f"{len(steps)} step problems, CPU ms per step, median of {args.rounds - 1} rounds after a warm-up.\n")
    print("| optimizer | numpy | compiled | numpy / compiled | same fronts |\n|---|---:|---:|---:|---|")
    try:
        for name in args.optimizers:
            optimizer = _build([f"optimizer={name}"], "optimizer")
            times, fronts = {form: [] for form in forms}, {}
            for _ in range(args.rounds):
                for form, evaluate in forms.items():
                    StepProblem.evaluate = evaluate
                    rng = np.random.default_rng(0)
                    start = time.process_time()
                    result = [optimizer.minimize(step, rng) for step in steps]
                    times[form].append((time.process_time() - start) / len(steps) * 1e3)
                    fronts[form] = np.vstack([front.F for front in result])
            slow, fast = (float(np.median(times[form][1:])) for form in forms)
            same = "yes" if np.array_equal(fronts["numpy"], fronts["compiled"]) else "no"
            print(f"| {name} | {slow:.2f} | {fast:.2f} | {slow / fast:.2f} | {same} |")
    finally:
        StepProblem.evaluate = forms["compiled"]


if __name__ == "__main__":
    main()
