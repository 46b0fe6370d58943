"""``python -m harness.bench [--states N] [--repeats N] [--episode-duration S] [--sweep-seeds N] [--out FILE]``.

Measures, side by side in one run, on the bearing-only loop's per-step problem at the paper's budget
(100 x 10 evaluations):

1. the floor: the 1000 objective evaluations alone, in the same batches (10 calls of 100 rows);
2. each optimizer's time per step, as a ratio to the floor and to pymoo's NSGA-II;
3. one episode per optimizer, split into optimizer, EKF and CRLB, reference fronts, and the rest (the
   harness's overhead is everything but the optimizer);
4. a sweep of ``--sweep-seeds`` NCMOGWOA episodes run sequentially and with the joblib launcher on every
   core, as ``python -m harness`` runs them: the parallel efficiency.

Step problems are taken at states along a real NCMOGWOA episode (approach, spiral and orbit). Times are
medians over ``--repeats`` repetitions of the same work; report ratios, not seconds, across machines.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from hydra.utils import instantiate
from omegaconf import OmegaConf

from harness.measure import MeasuredOptimizer
from harness.runner import streams

CONF = Path(__file__).resolve().parent.parent / "conf"
OPTIMIZERS = ("ncmogwo", "mopso", "moaoa", "sqp", "nsga2")


def load(group: str, name: str, **overrides):
    node = OmegaConf.load(CONF / group / f"{name}.yaml")
    return instantiate(OmegaConf.merge(node, overrides), _convert_="all")


def step_problems(n_states: int, duration: float):
    """Per-step problems at ``n_states`` states spread over one NCMOGWOA episode."""
    from problems.bearing_only.step_problem import StepProblem

    problem = load("problem", "bearing_only", duration=duration, front_every=0)
    problem_rng, optimizer_rng = streams(0)
    trace = problem.run(MeasuredOptimizer(load("optimizer", "ncmogwo"), optimizer_rng), problem_rng).trace
    rows = trace.iloc[np.linspace(0, len(trace) - 1, n_states).astype(int)]
    return [
        StepProblem(problem.settings, r.x_u, r.y_u, np.deg2rad(r.theta), r.x_hat, r.y_hat) for r in rows.itertuples()
    ]


def median_seconds(work, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def floor_per_step(problems, repeats: int, pop_size: int = 100, n_iter: int = 10) -> float:
    rng = np.random.default_rng(0)
    batches = [p.xl + rng.random((n_iter, pop_size, p.n_var)) * (p.xu - p.xl) for p in problems]

    def work():
        for problem, batch in zip(problems, batches):
            for X in batch:
                problem.evaluate(X)

    return median_seconds(work, repeats) / len(problems)


def optimizer_per_step(name: str, problems, repeats: int) -> tuple[float, float]:
    """(seconds per step, evaluations per step) of an optimizer on the step problems."""
    optimizer = load("optimizer", name)
    measured = MeasuredOptimizer(optimizer, np.random.default_rng(1), name)

    def work():
        for problem in problems:
            measured.minimize(problem)

    seconds = median_seconds(work, repeats) / len(problems)
    return seconds, measured.n_evals / max(measured.n_calls, 1)


def episode_split(name: str, duration: float) -> dict[str, float]:
    problem = load("problem", "bearing_only", duration=duration)
    problem_rng, optimizer_rng = streams(0)
    metrics = problem.run(MeasuredOptimizer(load("optimizer", name), optimizer_rng, name), problem_rng).metrics
    return {k: metrics[k] for k in ("time_episode_s", "time_optimizer_s", "time_ekf_s", "time_fronts_s", "time_other_s")}


def sweep_seconds(seeds: int, duration: float, parallel: bool) -> float:
    with tempfile.TemporaryDirectory() as scratch:
        command = [
            sys.executable, "-m", "harness", "-m", f"seed=range({seeds})", f"problem.duration={duration}",
            f"hydra.sweep.dir={scratch}/sweep",
        ] + (["hydra/launcher=parallel"] if parallel else [])
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
        return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=20, help="step problems along an episode")
    parser.add_argument("--repeats", type=int, default=5, help="repetitions per measurement (median)")
    parser.add_argument("--optimizers", nargs="+", default=list(OPTIMIZERS), choices=OPTIMIZERS)
    parser.add_argument("--episode-duration", type=float, default=100.0, help="s, for the episode split")
    parser.add_argument("--sweep-seeds", type=int, default=20, help="0 skips the parallel-efficiency sweep")
    parser.add_argument("--sweep-duration", type=float, default=100.0, help="s per episode in that sweep")
    parser.add_argument("--out", type=Path, help="also write the Markdown report to this file")
    args = parser.parse_args(argv)

    lines = [
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}.",
        f"Command: `python -m harness.bench {' '.join(argv if argv is not None else sys.argv[1:])}`".rstrip() + "",
        "",
    ]
    problems = step_problems(args.states, duration=100.0)
    floor = floor_per_step(problems, args.repeats)
    per_step = {name: optimizer_per_step(name, problems, args.repeats) for name in args.optimizers}
    reference = per_step.get("nsga2", (float("nan"), 0))[0]
    lines += [
        f"Per control step, median over {args.repeats} repeats of {len(problems)} step problems "
        f"(floor = 1000 evaluations in 10 batches of 100: {floor * 1e3:.3f} ms):",
        "",
        "| optimizer | ms/step | evaluations/step | x floor | / NSGA-II |",
        "|---|---|---|---|---|",
    ]
    for name, (seconds, evals) in per_step.items():
        lines.append(f"| {name} | {seconds * 1e3:.2f} | {evals:.0f} | {seconds / floor:.1f} | {seconds / reference:.3f} |")
    lines += ["", f"One {args.episode_duration:g} s episode (seed 0), seconds:", "",
              "| optimizer | episode | optimizer | EKF + CRLB | reference fronts | rest | overhead (all but optimizer) |",
              "|---|---|---|---|---|---|---|"]
    for name in args.optimizers:
        split = episode_split(name, args.episode_duration)
        overhead = 1.0 - split["time_optimizer_s"] / split["time_episode_s"]
        lines.append(
            f"| {name} | {split['time_episode_s']:.2f} | {split['time_optimizer_s']:.2f} | {split['time_ekf_s']:.2f} | "
            f"{split['time_fronts_s']:.2f} | {split['time_other_s']:.2f} | {overhead:.0%} |"
        )
    if args.sweep_seeds:
        sequential = sweep_seconds(args.sweep_seeds, args.sweep_duration, parallel=False)
        parallel = sweep_seconds(args.sweep_seeds, args.sweep_duration, parallel=True)
        cores = os.cpu_count() or 1
        lines += [
            "",
            f"Sweep of {args.sweep_seeds} NCMOGWOA episodes of {args.sweep_duration:g} s: sequential {sequential:.1f} s, "
            f"joblib on {cores} cores {parallel:.1f} s: speed-up {sequential / parallel:.2f}, "
            f"parallel efficiency {sequential / parallel / cores:.0%}.",
        ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
