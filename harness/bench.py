"""``python -m harness.bench [overrides] [--states N] [--repeats N] [--episodes N] [--sweep-jobs N] [--optimizers NAME ...] [--skip PART ...] [--out FILE]``.

The speed of the optimizers and of the framework on a problem that declares benchmark steps
(``benchmark_steps``, see :class:`harness.api.BenchmarkProblem`; the default problem's are the closed loop's
per-step problems at states along one episode), measured side by side in one run. Every figure is a median
over repeats interleaved across the arms (arm A, arm B, ..., then again), after one warm-up of each, with its
spread (the quartiles); CPU seconds (this process's, or the children's for commands) beside wall seconds.

1. ``startup``: ``python -m harness --help`` and a config error against ``python -c "import hydra, omegaconf, numpy"``.
2. ``steps``: each optimizer and the floor arm per call on the benchmark steps, split into the evaluations and
   the optimizer's own work; the floor is the optimizer's own batches of evaluations (same sizes, same
   states) on random rows, so ``x floor`` is what the optimizer costs per evaluation it makes.
3. ``episodes``: one job per arm (``harness.running.runner.run_job`` in this process, as a sweep runs it), split into
   building, the optimizer, the problem's declared phases, the rest of the run and writing the results.
4. ``figures``: a single run as a command with and without its run figure.
5. ``sweeps``: sequential and joblib sweeps of one and of ``--sweep-jobs`` jobs: each job's fixed cost
   (what is neither the problem's run nor the job's own bookkeeping, i.e. Hydra's composition and job set-up)
   and the parallel efficiency from wall time and from CPU accounting.

The floor arm (:class:`RandomBatch`) evaluates one random batch of the step's budget (the default optimizer's
evaluations per call) and keeps its non-dominated set: the cheapest optimizer there is. Report ratios, not
seconds, across machines.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from harness.api import Front, MOProblem
from harness.config import compose, group_options
from harness.indicators.dominance import constrained_nondominated_mask
from harness.running.measure import CountingProblem, MeasuredOptimizer
from harness.results.records import versions
from harness.running.runner import JobSpec, run_job, streams

PARTS = ("startup", "steps", "episodes", "figures", "sweeps")
FLOOR = "floor"


class RandomBatch:
    """The floor arm: one batch of ``budget`` uniform random points, evaluated at once, and its feasible
    non-dominated set (the least-violating point when none is feasible).

    Parameters
    ----------
    budget : evaluations per call (>= 1).
    """

    def __init__(self, budget: int = 1000):
        if budget < 1:
            from harness.checks import ConfigError

            raise ConfigError("budget", f"must be >= 1, got {budget}")
        self.budget = int(budget)

    def minimize(self, problem: MOProblem, rng: np.random.Generator) -> Front:
        X = problem.xl + rng.random((self.budget, problem.n_var)) * (problem.xu - problem.xl)
        F, G = problem.evaluate(X)
        keep = constrained_nondominated_mask(F, G)
        return Front(X[keep], F[keep], G[keep])


# ---------------------------------------------------------------------------------------------- timing
@dataclass
class Samples:
    """Repeated measurements of one quantity."""

    values: list[float] = field(default_factory=list)

    def add(self, value: float) -> None:
        self.values.append(float(value))

    @property
    def median(self) -> float:
        return float(np.median(self.values)) if self.values else float("nan")

    def spread(self, scale: float = 1.0, digits: int = 2) -> str:
        """``median [q1-q3]`` of the values times ``scale``."""
        if not self.values:
            return "-"
        q1, q2, q3 = (float(np.percentile(self.values, q)) * scale for q in (25, 50, 75))
        return f"{q2:.{digits}f} [{q1:.{digits}f}-{q3:.{digits}f}]"


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_command(command: list[str], cwd: Path, env: dict | None = None, check: bool = True) -> tuple[float, float]:
    """``(wall, cpu)`` seconds of a command and every process it waited for."""
    cpu, wall = children_cpu(), time.perf_counter()
    done = subprocess.run(command, cwd=cwd, env={**os.environ, **(env or {})}, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - wall, children_cpu() - cpu
    if check and done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed: {done.stderr.strip().splitlines()[-1:]}")
    return wall, cpu


@dataclass(frozen=True)
class Rounds:
    """How often to measure: ``repeats`` timed rounds, after one untimed round if ``warmup``."""

    repeats: int
    warmup: bool = True


def interleaved(arms: dict, rounds: Rounds, measure) -> dict:
    """``measure(name, arm) -> dict of floats``, once per arm as a warm-up, then ``rounds.repeats`` rounds over
    all arms in turn; returns name -> key -> :class:`Samples`."""
    for name, arm in arms.items() if rounds.warmup else ():
        measure(name, arm)
    results = {name: {} for name in arms}
    for _ in range(rounds.repeats):
        for name, arm in arms.items():
            for key, value in measure(name, arm).items():
                results[name].setdefault(key, Samples()).add(value)
    return results


# ---------------------------------------------------------------------------------------------- 1. startup
def startup(rounds: Rounds, scratch: Path) -> list[str]:
    python = sys.executable
    commands = {
        "bare": [python, "-c", "import hydra, omegaconf, numpy"],
        "help": [python, "-m", "harness", "--help"],
        "config error": [python, "-m", "harness", "optimizer.no_such_key=1", f"hydra.run.dir={scratch}/error"],
    }
    results = interleaved(commands, rounds, lambda name, command: dict(zip(("wall", "cpu"), run_command(
        command, scratch, check=name != "config error"))))
    bare = results["bare"]["cpu"].median
    lines = ["## Start-up", "", f"Each command {rounds.repeats} times, interleaved; CPU seconds of the process, median [quartiles].", "",
             "| command | CPU s | wall s | CPU / bare import |", "|---|---|---|---|"]
    shown = {"bare": 'python -c "import hydra, omegaconf, numpy"', "help": "python -m harness --help",
             "config error": "python -m harness optimizer.no_such_key=1"}
    for name, samples in results.items():
        lines.append(f"| `{shown[name]}` | {samples['cpu'].spread(digits=3)} | {samples['wall'].spread(digits=3)} | "
                     f"{samples['cpu'].median / bare:.2f} |")
    return lines + [""]


# ---------------------------------------------------------------------------------------------- 2. steps
class TimedProblem(CountingProblem):
    """A counting view that also keeps the size of every batch and the seconds spent evaluating."""

    def __init__(self, problem: MOProblem):
        super().__init__(problem)
        self.batches: list[int] = []
        self.evaluate_seconds = 0.0

    def evaluate(self, X):
        start = time.perf_counter()
        out = super().evaluate(X)
        self.evaluate_seconds += time.perf_counter() - start
        self.batches.append(len(X))
        return out


def per_step(optimizers: dict, states: list[MOProblem], rounds: Rounds) -> dict:
    """Per call (ms): the optimizer's wall and CPU time, its evaluations' share, and its floor."""
    rng = np.random.default_rng(1)
    floor_rows = np.random.default_rng(2)

    def measure(name, optimizer):
        views = [TimedProblem(state) for state in states]
        wall, cpu = time.perf_counter(), time.process_time()
        for view in views:
            optimizer.minimize(view, rng)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        rows = [[state.xl + floor_rows.random((size, state.n_var)) * (state.xu - state.xl) for size in view.batches]
                for state, view in zip(states, views)]
        floor_wall, floor_cpu = time.perf_counter(), time.process_time()
        for state, batches in zip(states, rows):
            for X in batches:
                state.evaluate(X)
        floor_wall, floor_cpu = time.perf_counter() - floor_wall, time.process_time() - floor_cpu
        n = len(states)
        return {
            "cpu_ms": cpu / n * 1e3, "wall_ms": wall / n * 1e3, "floor_cpu_ms": floor_cpu / n * 1e3,
            "floor_wall_ms": floor_wall / n * 1e3, "x_floor_cpu": cpu / floor_cpu, "x_floor_wall": wall / floor_wall,
            "evaluate_ms": sum(v.evaluate_seconds for v in views) / n * 1e3,
            "evals": sum(v.n_evals for v in views) / n, "batches": sum(len(v.batches) for v in views) / n,
        }

    return interleaved(optimizers, rounds, measure)


def step_lines(results: dict, n_states: int, repeats: int, budget: int) -> list[str]:
    lines = [
        "## Per control step", "",
        f"Each arm on {n_states} benchmark steps, {repeats} rounds interleaved across the arms after a warm-up; "
        "per call, median [quartiles]. The floor is the arm's own evaluation batches (same sizes, same states) "
        "of random rows; `x floor` = the arm's time / its floor's, taken round by round. `evaluations` is the time "
        "inside the problem's `evaluate` during the call, `own work` the rest (the optimizer's machinery). The "
        f"floor arm evaluates one batch of {budget} rows, the default optimizer's evaluations per call.", "",
        "| arm | CPU ms | wall ms | evaluations/call (batches) | floor CPU ms | x floor (CPU) | x floor (wall) | "
        "evaluations ms | own work ms |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, r in results.items():
        own = Samples([c - e for c, e in zip(r["wall_ms"].values, r["evaluate_ms"].values)])
        lines.append(
            f"| {name} | {r['cpu_ms'].spread()} | {r['wall_ms'].spread()} | {r['evals'].median:.0f} "
            f"({r['batches'].median:.0f}) | {r['floor_cpu_ms'].spread(digits=3)} | {r['x_floor_cpu'].spread()} | "
            f"{r['x_floor_wall'].spread()} | {r['evaluate_ms'].spread(digits=3)} | {own.spread(digits=3)} |")
    return lines + [""]


# ---------------------------------------------------------------------------------------------- 3. episodes
def job_config(overrides: list[str], optimizer, budget: int):
    """The composed job config of an arm: a configured optimizer, or the floor arm at ``budget``."""
    from omegaconf import OmegaConf

    if optimizer != FLOOR:
        return compose([*overrides, f"optimizer={optimizer}"])
    cfg = compose(overrides)
    OmegaConf.set_struct(cfg, False)
    cfg.optimizer = OmegaConf.create({"_target_": f"{__name__}.RandomBatch", "budget": int(budget)})
    return cfg


def episodes(arms: list[str], overrides: list[str], budget: int, rounds: Rounds, scratch: Path, problem_name: str) -> dict:
    configs = {name: job_config(overrides, name, budget) for name in arms}
    counter = iter(range(10**9))

    def measure(name, cfg):
        out = scratch / "jobs" / f"{name}-{next(counter)}"
        record = run_job(cfg, JobSpec(problem_name, name, out, overrides))
        if record["status"] != "ok":
            raise RuntimeError(f"{name}: {record['error']}")
        timings = dict(record["timings"])
        timings.setdefault("cpu_s", timings["wall_s"])
        timings["n_calls"] = record["metrics"].get("n_optimizer_calls", 0)
        timings["evals_per_call"] = record["metrics"].get("evals_per_call", 0)
        return {k: float(v) for k, v in timings.items() if isinstance(v, (int, float))}

    return interleaved(configs, rounds, measure)


def episode_lines(results: dict, repeats: int) -> list[str]:
    fixed = ("wall_s", "cpu_s", "run_s", "run_cpu_s", "optimizer_s", "other_s", "optimizer_ms_median",
             "optimizer_ms_p95", "n_calls", "evals_per_call")
    phases = list(dict.fromkeys(k for r in results.values() for k in r if k not in fixed))
    lines = [
        "## Episode jobs", "",
        f"One job per arm as a sweep runs it (`harness.running.runner.run_job` in this process: build, run, write trace and "
        f"record), {repeats} rounds interleaved after a warm-up; seconds, median [quartiles]. `optimizer` is the "
        "optimizer's calls (its evaluations included), the phases are what the problem times itself, `rest of run` "
        "the problem's other per-step work (step problems, the choice of the control, observability, the trace), "
        "`build + write` the job's own bookkeeping.", "",
        "| arm | job CPU s | job wall s | optimizer | " + " | ".join(phases) + " | rest of run | build + write | "
        "ms/step (optimizer) | x floor arm's job (CPU) |",
        "|---|---|---|---|" + "---|" * len(phases) + "---|---|---|---|",
    ]
    floor = results.get(FLOOR, {}).get("cpu_s")
    for name, r in results.items():
        bookkeeping = Samples([w - s for w, s in zip(r["wall_s"].values, r["run_s"].values)])
        per_call = Samples([o / max(c, 1) * 1e3 for o, c in zip(r["optimizer_s"].values, r["n_calls"].values)])
        ratio = f"{r['cpu_s'].median / floor.median:.2f}" if floor else "-"
        lines.append(
            f"| {name} | {r['cpu_s'].spread()} | {r['wall_s'].spread()} | {r['optimizer_s'].spread()} | "
            + " | ".join(r[p].spread(digits=3) if p in r else "-" for p in phases)
            + f" | {r['other_s'].spread(digits=3)} | {bookkeeping.spread(digits=3)} | {per_call.spread(digits=3)} | {ratio} |")
    return lines + [""]


# ---------------------------------------------------------------------------------------------- 4. figures
def figures(overrides: list[str], rounds: Rounds, scratch: Path) -> list[str]:
    python = sys.executable
    counter = iter(range(10**9))

    def measure(name, plot):
        out = scratch / "single" / f"{name}-{next(counter)}"
        wall, cpu = run_command([python, "-m", "harness", *overrides, f"plot={plot}", "progress=false",
                                 f"hydra.run.dir={out}"], scratch)
        timings = json.loads((out / "record.json").read_text())["timings"]
        return {"wall": wall, "cpu": cpu, "job_cpu": timings.get("cpu_s", timings["wall_s"]),
                "run_cpu": timings.get("run_cpu_s", timings["run_s"])}

    results = interleaved({"with figures": "true", "without": "false"}, rounds, measure)
    drawn = Samples([a - b for a, b in zip(results["with figures"]["cpu"].values, results["without"]["cpu"].values)])
    run_cpu = results["without"]["run_cpu"]
    rest = Samples([c - j for c, j in zip(results["without"]["cpu"].values, results["without"]["job_cpu"].values)])
    lines = [
        "## A single run", "",
        f"`python -m harness {' '.join(overrides)}` as a command, with its run figure (the default) and with "
        f"`plot=false`, {rounds.repeats} times each, interleaved; CPU seconds, median [quartiles].", "",
        "| | CPU s |", "|---|---|",
        f"| the whole command, with figures | {results['with figures']['cpu'].spread()} |",
        f"| the whole command, `plot=false` | {results['without']['cpu'].spread()} |",
        f"| the episode (the problem's run) | {run_cpu.spread()} |",
        f"| the job around it (build, write) | {Samples([j - r for j, r in zip(results['without']['job_cpu'].values, run_cpu.values)]).spread(digits=3)} |",
        f"| start-up and Hydra (the command less its job) | {rest.spread()} |",
        f"| the figures (with less without) | {drawn.spread()} |",
        "",
        f"Figures: {drawn.median / run_cpu.median:.0%} of the episode's CPU.",
        "",
    ]
    return lines


# ---------------------------------------------------------------------------------------------- 5. sweeps
def sweep(overrides: list[str], n_jobs: int, parallel: bool, scratch: Path, tag: str) -> dict:
    out = scratch / "sweeps" / tag
    command = [sys.executable, "-m", "harness", "-m", f"seed=range({n_jobs})", *overrides, f"hydra.sweep.dir={out}"]
    if parallel:
        command.append("hydra/launcher=parallel")
    wall, cpu = run_command(command, scratch, env={"OMP_NUM_THREADS": "1"})
    records = [json.loads(p.read_text()) for p in sorted(out.rglob("record.json"))]
    jobs = [r["timings"] for r in records]
    job_cpu = [t.get("cpu_s", t["wall_s"]) for t in jobs]
    own = [t.get("cpu_s", t["wall_s"]) - t.get("run_cpu_s", t["run_s"]) for t in jobs]
    return {"wall": wall, "cpu": cpu, "jobs_cpu": float(sum(job_cpu)), "own": float(np.median(own))}


def sweeps(overrides: list[str], n_jobs: int, rounds: Rounds, scratch: Path) -> list[str]:
    counter = iter(range(10**9))
    cores = os.cpu_count() or 1
    # the small joblib sweep starts every worker too, so that the difference is jobs, not worker start-ups
    small = {"sequential": 1, "joblib": cores if cores < n_jobs else 1}
    arms = {(kind, n): kind == "joblib" for kind in small for n in (small[kind], n_jobs)}
    results = interleaved(arms, rounds, lambda arm, parallel: sweep(overrides, arm[1], parallel, scratch, f"{next(counter)}"))
    lines = [
        "## Sweeps", "",
        f"`python -m harness -m 'seed=range(N)' {' '.join(overrides)}`, sequential (N = 1 and {n_jobs}) and with "
        f"`hydra/launcher=parallel` (joblib, {cores} workers; N = {small['joblib']} and {n_jobs}), {rounds.repeats} times "
        "each, interleaved; CPU seconds of the whole process tree, median [quartiles]. A job's fixed cost is what a "
        "sweep spends per job besides the jobs' own CPU (their records' `cpu_s`), `((sweep N - its jobs) - (small "
        "sweep - its jobs)) / (N - small N)`: Hydra's composition (in this process once per config alike but for the "
        "seed: the harness's launcher derives the others, joblib's composes every job), its job set-up, and our task "
        "function around `run_job`; "
        "`bookkeeping` is the job's own CPU outside the problem's run (building, writing records).", "",
        "| launcher | small sweep: CPU s | sweep of N: CPU s | sweep of N: wall s | per-job fixed CPU s outside "
        "the job (Hydra) | bookkeeping CPU s | fixed cost per job, CPU s |",
        "|---|---|---|---|---|---|---|",
    ]
    for kind, n_small in small.items():
        one, many = results[(kind, n_small)], results[(kind, n_jobs)]
        outside = Samples([((cn - jn) - (c1 - j1)) / (n_jobs - n_small) for cn, jn, c1, j1 in zip(
            many["cpu"].values, many["jobs_cpu"].values, one["cpu"].values, one["jobs_cpu"].values)])
        total = Samples([o + b for o, b in zip(outside.values, many["own"].values)])
        lines.append(f"| {kind} | {one['cpu'].spread()} | {many['cpu'].spread()} | {many['wall'].spread()} | "
                     f"{outside.spread(digits=3)} | {many['own'].spread(digits=3)} | {total.spread(digits=3)} |")
    seq, par = results[("sequential", n_jobs)], results[("joblib", n_jobs)]
    speedup = seq["wall"].median / par["wall"].median
    lines += [
        "",
        f"Parallel efficiency, {n_jobs} jobs on {cores} cores: wall speed-up {speedup:.2f} "
        f"(efficiency {speedup / cores:.0%}); CPU accounting: the joblib sweep spends {par['cpu'].median:.1f} s of "
        f"CPU against {seq['cpu'].median:.1f} s sequential (the sequential sweep's work is "
        f"{seq['cpu'].median / par['cpu'].median:.0%} of it; the rest is the workers' start-up and the launcher's "
        f"traffic), and keeps the cores {par['cpu'].median / (par['wall'].median * cores):.0%} busy.",
        "",
    ]
    return lines


# ---------------------------------------------------------------------------------------------- main
def header(argv: list[str]) -> list[str]:
    found = versions()
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor()) if Path("/proc/cpuinfo").exists() else platform.processor()
    return [
        f"Machine: {platform.machine()}, {cpu}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start; "
        f"Python {found['python']}, numpy {found['numpy']}; commit {found.get('git_commit', 'unknown')}.",
        f"Command: `python -m harness.bench {' '.join(argv)}`".rstrip(),
        "",
    ]


#: an episode longer than this (predicted from the per-step time) is timed only with --full
EPISODE_LIMIT_S = 30.0


def quick_arms(names: list[str], stepped: dict, calls: int) -> tuple[list[str], str]:
    """The arms whose episode, predicted as ``calls`` times their median per-step CPU, takes at most
    :data:`EPISODE_LIMIT_S`, and a line naming the others (empty when none is left out)."""
    predicted = {name: stepped[name]["cpu_ms"].median * calls / 1e3 for name in names if name in stepped}
    slow = [name for name in names if predicted.get(name, 0.0) > EPISODE_LIMIT_S]
    if not slow:
        return list(names), ""
    told = ", ".join(f"{name} (about {predicted[name]:.0f} s)" for name in slow)
    return [n for n in names if n not in slow], (
        f"Episode jobs left out, predicted from their per-step CPU over {calls} calls to take longer than "
        f"{EPISODE_LIMIT_S:g} s: {told}; `--full` times them.")


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = argparse.ArgumentParser(prog="python -m harness.bench", description=__doc__.splitlines()[0])
    parser.add_argument("overrides", nargs="*", help="config overrides, e.g. problem.duration=50")
    parser.add_argument("--states", type=int, default=20, help="benchmark steps (states along a run)")
    parser.add_argument("--repeats", type=int, default=7, help="interleaved rounds of the per-step and start-up figures")
    parser.add_argument("--episodes", type=int, default=3, help="interleaved rounds of the episode jobs and single runs")
    parser.add_argument("--sweep-jobs", type=int, default=20, help="jobs of the larger sweeps (at least 2)")
    parser.add_argument("--optimizers", nargs="+", help="optimizer configs to time (default: every one)")
    parser.add_argument("--episode-optimizers", nargs="+",
                        help="optimizers whose episode jobs to time (default: --optimizers whose episode, predicted "
                             f"from their per-step time, takes at most {EPISODE_LIMIT_S:g} s; every one with --full)")
    parser.add_argument("--full", action="store_true", help="time every optimizer's episode jobs, however long")
    parser.add_argument("--skip", nargs="+", default=[], choices=PARTS, help="parts to leave out")
    parser.add_argument("--no-warmup", action="store_true", help="leave out the untimed first round (quick checks only)")
    parser.add_argument("--out", type=Path, help="also write the Markdown report to this file")
    args = parser.parse_args(argv)
    warmup = not args.no_warmup
    steps_rounds, job_rounds = Rounds(args.repeats, warmup), Rounds(args.episodes, warmup)
    overrides = list(args.overrides)
    names = args.optimizers or group_options("optimizer")

    from hydra.utils import instantiate

    problem = instantiate(compose(overrides).problem, _convert_="all")
    if not callable(getattr(problem, "benchmark_steps", None)):
        print(f"error: problem {type(problem).__name__} declares no benchmark_steps", file=sys.stderr)
        return 2
    default = compose(overrides).optimizer
    lines = header(argv)
    with tempfile.TemporaryDirectory(prefix="harness-bench-") as scratch:
        scratch = Path(scratch)
        if "startup" not in args.skip:
            lines += startup(steps_rounds, scratch)
        default_measured = MeasuredOptimizer(instantiate(default, _convert_="all"), streams(0)[1], "default")
        states = problem.benchmark_steps(default_measured, streams(0)[0], args.states)
        budget = int(round(default_measured.n_evals / max(default_measured.n_calls, 1)))
        arms = {name: instantiate(compose([*overrides, f"optimizer={name}"]).optimizer, _convert_="all") for name in names}
        arms[FLOOR] = RandomBatch(budget)
        stepped = per_step(arms, states, steps_rounds) if "steps" not in args.skip else {}
        if stepped:
            lines += step_lines(stepped, len(states), args.repeats, budget)
        if "episodes" not in args.skip:
            chosen = args.episode_optimizers or names
            if not (args.full or args.episode_optimizers):
                chosen, left_out = quick_arms(chosen, stepped, default_measured.n_calls)
                lines += [left_out, ""] if left_out else []
            episode_arms = [*chosen, FLOOR]
            results = episodes(episode_arms, overrides, budget, job_rounds, scratch, getattr(problem, "name", "problem"))
            lines += episode_lines(results, args.episodes)
        if "figures" not in args.skip:
            lines += figures(overrides, job_rounds, scratch)
        if "sweeps" not in args.skip and args.sweep_jobs >= 2:
            lines += sweeps(overrides, args.sweep_jobs, Rounds(max(args.episodes - 1, 1), warmup), scratch)
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
