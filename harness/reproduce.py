"""``python -m harness.reproduce [--smoke] [--seeds N] [--jobs N] [--out DIR] [--only NAME ...]``.

Runs the paper's experiments (the presets in ``conf/experiment/``) exactly as a user would type them,
``python -m harness +experiment=NAME -m``, in parallel with the joblib launcher and into fixed sweep
directories, so an interrupted reproduction resumes where it stopped. Then it writes each experiment's
tables (with the paper's values beside ours), its figures, and ``REPRODUCTION.md`` with every claim of
the paper marked as holding or not, with the test behind it.

``--smoke`` runs every preset at 3 seeds and 10 s episodes (part of the test suite); the full run is
100 seeds of 100 s. pymoo's NSGA-II costs about ten times the others per control step, so in the
optimizer comparison it runs at ``--nsga2-seeds`` seeds (default 20), which the report states.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

#: the four optimizers the paper compares; NSGA-II is our addition and runs separately (see --nsga2-seeds)
PAPER_OPTIMIZERS = "ncmogwo,mopso,moaoa,sqp"


@dataclass(frozen=True)
class Experiment:
    """One preset, the overrides it runs with, and the sweep directory it writes (default: its name)."""

    name: str
    overrides: tuple[str, ...] = ()
    sweep: str = ""

    @property
    def directory(self) -> str:
        return self.sweep or self.name


EXPERIMENTS = (
    Experiment("table2"),
    Experiment("table3"),
    Experiment("fig11"),
    Experiment("table5", (f"optimizer={PAPER_OPTIMIZERS}",)),
)

#: the variant the SPEC flags as decisive for the optimizer comparison: a 5 s planning horizon, under
#: which the one-step front's range objective carries weight and the UAV reaches the orbit at R_safe
HORIZON_VARIANT = Experiment(
    "table5", (f"optimizer={PAPER_OPTIMIZERS}", "problem.horizon=50"), sweep="table5_horizon50"
)


def harness_command(experiment: Experiment, sweep_dir: Path, seeds: int, jobs: int, extra: list[str]) -> list[str]:
    return [
        sys.executable, "-m", "harness", f"+experiment={experiment.name}", "-m",
        "hydra/launcher=parallel", f"hydra.launcher.n_jobs={jobs}", f"hydra.sweep.dir={sweep_dir}",
        f"seed=range({seeds})", *experiment.overrides, *extra,
    ]


def run_sweep(command: list[str], log: Path) -> tuple[int, float]:
    """Run one sweep, streaming its output into ``log``; return (exit code, seconds)."""
    start = time.perf_counter()
    with open(log, "a", encoding="utf-8") as handle:
        handle.write("$ " + " ".join(command) + "\n")
        handle.flush()
        code = subprocess.run(command, stdout=handle, stderr=subprocess.STDOUT, env={**os.environ, "OMP_NUM_THREADS": "1"}).returncode
    return code, time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reproduce", description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="3 seeds, 10 s episodes (a quick end-to-end check)")
    parser.add_argument("--seeds", type=int, help="seeds per arm (default 100; 3 with --smoke)")
    parser.add_argument("--nsga2-seeds", type=int, help="seeds for the NSGA-II arm (default 20; 3 with --smoke)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel jobs (default: all cores)")
    parser.add_argument("--out", type=Path, help="output directory (default results/reproduction[-smoke])")
    parser.add_argument("--only", nargs="+", choices=[e.name for e in EXPERIMENTS] + [HORIZON_VARIANT.sweep],
                        help="run only these")
    parser.add_argument("--variant-seeds", type=int, help="seeds for the horizon variant (default 30; 3 with --smoke; 0 skips)")
    parser.add_argument("--report-only", action="store_true", help="skip running; rebuild tables and REPRODUCTION.md")
    parser.add_argument("--publish", action="store_true", help="copy REPRODUCTION.md and its figures into the repository")
    parser.add_argument("extra", nargs="*", help="further overrides for every sweep (e.g. problem.integrator=euler)")
    args = parser.parse_args(argv)

    seeds = args.seeds or (3 if args.smoke else 100)
    nsga2_seeds = args.nsga2_seeds or (3 if args.smoke else 20)
    variant_seeds = args.variant_seeds if args.variant_seeds is not None else (3 if args.smoke else 30)
    extra = list(args.extra) + (["problem.duration=10"] if args.smoke else [])
    out = (args.out or Path("results") / ("reproduction-smoke" if args.smoke else "reproduction")).resolve()
    out.mkdir(parents=True, exist_ok=True)
    log = out / "sweeps.log"
    planned = [(e, seeds) for e in EXPERIMENTS] + ([(HORIZON_VARIANT, variant_seeds)] if variant_seeds else [])
    chosen = [(e, n) for e, n in planned if not args.only or e.directory in args.only]

    timings: dict[str, float] = {}
    failures = []
    if not args.report_only:
        for experiment, n_seeds in chosen:
            sweep_dir = out / experiment.directory
            print(f"{experiment.directory}: running into {sweep_dir} (log: {log})", flush=True)
            code, seconds = run_sweep(harness_command(experiment, sweep_dir, n_seeds, args.jobs, extra), log)
            if experiment is EXPERIMENTS[-1]:
                nsga2 = Experiment("table5", ("optimizer=nsga2",))
                code2, seconds2 = run_sweep(harness_command(nsga2, sweep_dir, nsga2_seeds, args.jobs, extra), log)
                code, seconds = max(code, code2), seconds + seconds2
            timings[experiment.directory] = seconds
            print(f"{experiment.directory}: exit {code} after {seconds:.0f} s", flush=True)
            if code != 0:
                failures.append(experiment.directory)

    from harness.reproduction_report import publish, write_reproduction

    settings = {
        "seeds": seeds, "nsga2_seeds": nsga2_seeds, "variant_seeds": variant_seeds, "extra": extra, "jobs": args.jobs, "smoke": args.smoke,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
    }
    path = write_reproduction(out, [e.directory for e, _ in chosen], timings, settings)
    print(f"wrote {path}")
    if args.publish:
        print(f"published {publish(out, Path(__file__).resolve().parent.parent)}")
    if failures:
        print(f"error: some jobs failed in {', '.join(failures)} (see {log})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
