"""The screening of the paper's readings (docs/model.md, "How a reading is chosen"):
``python -m harness.reproduce --readings [--seeds N]
[--stage2-seeds N] [--sqp-seeds N] [--top K] [--jobs N] [--out DIR] [--report-only] [--publish]``.

Stage 1 runs the whole factorial of readings (:data:`FACTORS`: prior x TOPSIS x horizon x duration x x0) on the
default run (NCMOGWOA, two-stage selection, closed loop) at ``--seeds`` seeds a cell; stage 1b adds the literal
EKF input (eq. 50, ``ekf_input=compensated``) to the best cells. Stage 2 runs every experiment the claims need
(Tables 2, 3, 5 and Figure 11, as the presets define them) under the ``--top`` best consistent readings and the
literal one. Every cell is scored against the paper (:mod:`.scores`); :mod:`.screening_report` writes
``readings.md`` and its figures (``--publish``: into docs/).
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

from harness.results.records import read_records
from harness.running.study import Sweep, finish, recorded_timings, run_sweeps
from problems.bearing_only.paper import REPO

#: the factorial of stage 1: config key -> the readings screened
FACTORS = {
    "problem.prior": ("printed", "zero_deg", "radians"),
    "problem.topsis": ("vector", "minmax"),
    "problem.horizon": (1, 10, 50),
    "problem.duration": (100, 300),
    "problem.x0": ("fixed", "random"),
}
#: the factorial of ``--smoke``: two values a factor, 10 s episodes
SMOKE_FACTORS = {**{k: v[:1] + v[-1:] for k, v in FACTORS.items()}, "problem.duration": (10,)}
#: what stage 1 and 1b leave out: reference fronts (no GD/IGD in the default run's claims)
STAGE1_FIXED = ("problem.front_every=0",)
#: the literal reading (conf/reading/literal.yaml): everything as printed, the textbook where unstated
LITERAL = {"problem.prior": "printed", "problem.topsis": "vector", "problem.horizon": 1, "problem.duration": 100,
           "problem.x0": "fixed", "problem.ekf_input": "compensated"}
#: stage 2: (experiment preset, sweep directory, overrides, seeds setting)
STAGE2 = (
    ("table2", "table2", (), "stage2_seeds"),
    ("table3", "table3", (), "stage2_seeds"),
    ("table5", "table5", ("optimizer=ncmogwo,mopso,moaoa",), "stage2_seeds"),
    ("table5", "table5", ("optimizer=sqp",), "sqp_seeds"),
    ("fig11", "fig11", (), "stage2_seeds"),
)
DEFAULTS = {"seeds": 10, "stage2_seeds": 10, "sqp_seeds": 5, "top": 3, "stage1b": 6}
SMOKE = {"seeds": 2, "stage2_seeds": 2, "sqp_seeds": 1, "top": 1, "stage1b": 1}


@dataclass(frozen=True)
class Reading:
    """One combination of readings: config key -> value."""

    values: dict = field(hash=False)

    @property
    def overrides(self) -> tuple[str, ...]:
        return tuple(f"{key}={value}" for key, value in self.values.items())

    @property
    def label(self) -> str:
        v = self.values
        parts = [str(v.get("problem.prior")), str(v.get("problem.topsis")), f"h{v.get('problem.horizon')}",
                 f"{v.get('problem.duration')}s", f"x0-{v.get('problem.x0')}"]
        if v.get("problem.ekf_input", "raw") != "raw":
            parts.append(str(v["problem.ekf_input"]))
        return "-".join(parts)


def stage1_sweep(seeds: int, factors: dict) -> Sweep:
    swept = tuple(f"{key}={','.join(map(str, values))}" for key, values in factors.items())
    by = "report.by=[" + ",".join(FACTORS) + "]"
    return Sweep(None, "stage1", (*swept, *STAGE1_FIXED, by), seeds)


def stage1b_sweeps(readings: list[Reading], seeds: int) -> list[Sweep]:
    return [Sweep(None, f"stage1b/{r.label}", (*r.overrides, "problem.ekf_input=compensated", *STAGE1_FIXED), seeds)
            for r in readings]


def stage2_sweeps(readings: list[Reading], seeds: dict[str, int]) -> list[Sweep]:
    return [Sweep(preset, f"stage2/{r.label}/{directory}", (*overrides, *r.overrides), seeds[setting])
            for r in readings for preset, directory, overrides, setting in STAGE2]


def parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m harness.reproduce --readings", description=__doc__.splitlines()[0])
    parser.add_argument("--readings", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--smoke", action="store_true", help="two values a factor, 2 seeds, 10 s episodes (a test)")
    for name, default in DEFAULTS.items():
        parser.add_argument("--" + name.replace("_", "-"), type=int, dest=name, help=f"default {default}")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel jobs (default: all cores)")
    parser.add_argument("--out", type=Path, help="output directory (default results/readings[-smoke])")
    parser.add_argument("--report-only", action="store_true", help="skip running; rescore and rewrite readings.md")
    parser.add_argument("--publish", action="store_true", help="copy readings.md and its figures into docs/")
    return parser


def main(argv: list[str] | None = None) -> int:
    from problems.bearing_only.paper.screening_report import publish, rank_stage1, rank_stage2, write_readings

    args = parser().parse_args(argv)
    settings = {k: (SMOKE if args.smoke else DEFAULTS)[k] if getattr(args, k) is None else getattr(args, k)
                for k in DEFAULTS}
    out = (args.out or Path("results") / ("readings-smoke" if args.smoke else "readings")).resolve()
    factors = SMOKE_FACTORS if args.smoke else FACTORS
    literal = {**LITERAL, "problem.duration": factors["problem.duration"][0]} if args.smoke else LITERAL
    failures: list[str] = []

    def run(sweeps: list[Sweep]) -> None:
        if not args.report_only:
            failures.extend(run_sweeps(sweeps, out, args.jobs, [])[1])

    run([stage1_sweep(settings["seeds"], factors)])
    stage1 = rank_stage1(read_records(out / "stage1"), list(FACTORS))
    best = [Reading(row["reading"]) for row in stage1 if row["consistent"]][: settings["stage1b"]]
    run(stage1b_sweeps(best, settings["seeds"]))
    stage1b = rank_stage1([r for b in best for r in read_records(out / "stage1b" / b.label)],
                          [*FACTORS, "problem.ekf_input"]) if best else []
    candidates = sorted([row for row in stage1 + stage1b if row["consistent"]], key=lambda row: row["score"])
    chosen = [Reading(row["reading"]) for row in candidates[: settings["top"]]]
    chosen.append(Reading(dict(literal)))
    run(stage2_sweeps(chosen, settings))
    stage2 = rank_stage2({r.label: (r, out / "stage2" / r.label) for r in chosen})
    path = write_readings(out, stage1, stage1b, stage2, settings, recorded_timings(out), args.smoke)
    return finish(path, publish if args.publish else None, failures, out, REPO)


if __name__ == "__main__":
    sys.exit(main())
