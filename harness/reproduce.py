"""``python -m harness.reproduce [--smoke] [--seeds N] [--sqp-seeds N] ... [--jobs N] [--out DIR] [--only DIR ...]``.

Runs the paper's experiments (the presets in ``conf/experiment/``) exactly as a user would type them,
``python -m harness +experiment=NAME -m``, in parallel with the joblib launcher and into fixed sweep
directories, so an interrupted reproduction resumes where it stopped. Then it writes each experiment's
tables (with the paper's values beside ours), its figures, and ``REPRODUCTION.md`` with every claim of
the paper marked as holding or not, with the test behind it.

``--smoke`` runs every preset at 3 seeds and 10 s episodes (part of the test suite); the full run is
100 seeds of 100 s. SQP and pymoo's NSGA-II cost ten to twenty times the others per control step, so
in the optimizer comparison they run at fewer seeds (``--sqp-seeds`` 30, ``--nsga2-seeds`` 20; the
horizon variant: ``--variant-seeds`` 30, ``--variant-sqp-seeds`` 10), which the report states. Seeds
are paired (seed s gives every arm the same noise), so a smaller arm is compared on its seeds.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from harness.records import atomic_write_text

#: the optimizers whose per-step cost is the paper's budget's; SQP (about 10x, 25x at horizon 50) and
#: pymoo's NSGA-II (about 15x) run at fewer seeds, which the report states
FAST_OPTIMIZERS = "ncmogwo,mopso,moaoa"


@dataclass(frozen=True)
class Sweep:
    """One call of a preset: its overrides, the sweep directory it writes and which setting gives its
    number of seeds. Several sweeps may share a directory (the arms of one table)."""

    experiment: str
    directory: str
    overrides: tuple[str, ...] = ()
    seeds_from: str = "seeds"


SWEEPS = (
    Sweep("table2", "table2"),
    Sweep("table3", "table3"),
    Sweep("fig11", "fig11"),
    Sweep("table5", "table5", (f"optimizer={FAST_OPTIMIZERS}",)),
    Sweep("table5", "table5", ("optimizer=sqp",), "sqp_seeds"),
    Sweep("table5", "table5", ("optimizer=nsga2",), "nsga2_seeds"),
    # the variant the SPEC flags as decisive for the optimizer comparison: a 5 s planning horizon, under
    # which the one-step front's range objective carries weight and the UAV reaches the orbit at R_safe
    Sweep("table5", "table5_horizon50", (f"optimizer={FAST_OPTIMIZERS}", "problem.horizon=50"), "variant_seeds"),
    Sweep("table5", "table5_horizon50", ("optimizer=sqp", "problem.horizon=50"), "variant_sqp_seeds"),
)
DIRECTORIES = tuple(dict.fromkeys(sweep.directory for sweep in SWEEPS))

#: seeds per setting: the full run, and --smoke
DEFAULT_SEEDS = {"seeds": 100, "sqp_seeds": 30, "nsga2_seeds": 20, "variant_seeds": 30, "variant_sqp_seeds": 10}
SMOKE_SEEDS = dict.fromkeys(DEFAULT_SEEDS, 3)


def harness_command(sweep: Sweep, sweep_dir: Path, seeds: int, jobs: int, extra: list[str]) -> list[str]:
    return [
        sys.executable, "-m", "harness", f"+experiment={sweep.experiment}", "-m",
        "hydra/launcher=parallel", f"hydra.launcher.n_jobs={jobs}", f"hydra.sweep.dir={sweep_dir}",
        f"seed=range({seeds})", *sweep.overrides, *extra,
    ]


def run_sweep(command: list[str], log: Path) -> tuple[int, float]:
    """Run one sweep, streaming its output into ``log``; return (exit code, seconds)."""
    start = time.perf_counter()
    with open(log, "a", encoding="utf-8") as handle:
        handle.write("$ " + " ".join(command) + "\n")
        handle.flush()
        code = subprocess.run(command, stdout=handle, stderr=subprocess.STDOUT, env={**os.environ, "OMP_NUM_THREADS": "1"}).returncode
    return code, time.perf_counter() - start


def _added(a: dict[str, float], b: dict[str, float]) -> dict[str, float]:
    return {key: a.get(key, 0.0) + b.get(key, 0.0) for key in {**a, **b}}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reproduce", description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="3 seeds, 10 s episodes (a quick end-to-end check)")
    for setting, help_text in (
        ("seeds", "seeds per arm"), ("sqp_seeds", "seeds of the SQP arm of tables 5 and 6"),
        ("nsga2_seeds", "seeds of the NSGA-II arm"), ("variant_seeds", "seeds per arm of the horizon variant"),
        ("variant_sqp_seeds", "seeds of its SQP arm"),
    ):
        parser.add_argument("--" + setting.replace("_", "-"), type=int, dest=setting,
                            help=f"{help_text} (default {DEFAULT_SEEDS[setting]}; 3 with --smoke; 0 skips)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel jobs (default: all cores)")
    parser.add_argument("--out", type=Path, help="output directory (default results/reproduction[-smoke])")
    parser.add_argument("--only", nargs="+", choices=DIRECTORIES, help="run only these sweep directories")
    parser.add_argument("--report-only", action="store_true", help="skip running; rebuild tables and REPRODUCTION.md")
    parser.add_argument("--publish", action="store_true", help="copy REPRODUCTION.md and its figures into the repository")
    parser.add_argument("extra", nargs="*", help="further overrides for every sweep (e.g. problem.integrator=euler)")
    args = parser.parse_args(argv)

    defaults = SMOKE_SEEDS if args.smoke else DEFAULT_SEEDS
    seeds = {k: default if getattr(args, k) is None else getattr(args, k) for k, default in defaults.items()}
    extra = list(args.extra) + (["problem.duration=10"] if args.smoke else [])
    out = (args.out or Path("results") / ("reproduction-smoke" if args.smoke else "reproduction")).resolve()
    out.mkdir(parents=True, exist_ok=True)
    log = out / "sweeps.log"
    chosen = [s for s in SWEEPS if seeds[s.seeds_from] > 0 and (not args.only or s.directory in args.only)]

    # sweep seconds per directory, kept beside the records so that --report-only (and a resumed run) can
    # still say how long the run took; a rerun adds the time it spent
    timings_path = out / "timings.json"
    recorded = json.loads(timings_path.read_text(encoding="utf-8")) if timings_path.exists() else {}
    timings: dict[str, float] = {}
    failures = []
    if not args.report_only:
        for sweep in chosen:
            sweep_dir = out / sweep.directory
            n_seeds = seeds[sweep.seeds_from]
            print(f"{sweep.directory} ({' '.join(sweep.overrides) or 'all arms'}, {n_seeds} seeds): running into "
                  f"{sweep_dir} (log: {log})", flush=True)
            code, seconds = run_sweep(harness_command(sweep, sweep_dir, n_seeds, args.jobs, extra), log)
            timings[sweep.directory] = timings.get(sweep.directory, 0.0) + seconds
            atomic_write_text(timings_path, json.dumps(_added(recorded, timings), indent=1))
            print(f"{sweep.directory}: exit {code} after {seconds:.0f} s", flush=True)
            if code != 0 and sweep.directory not in failures:
                failures.append(sweep.directory)

    from harness.reproduction_report import publish, write_reproduction

    settings = {
        **seeds, "extra": extra, "jobs": args.jobs, "smoke": args.smoke,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
    }
    directories = list(dict.fromkeys(s.directory for s in chosen))
    total = _added(recorded, timings)
    path = write_reproduction(out, directories, {d: total[d] for d in directories if d in total}, settings)
    print(f"wrote {path}")
    if args.publish:
        print(f"published {publish(out, Path(__file__).resolve().parent.parent)}")
    if failures:
        print(f"error: some jobs failed in {', '.join(failures)} (see {log})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
