"""The reproduction of Peng et al. (2024): ``python -m harness.reproduce [--smoke] [--seeds N] [--reading NAME ...]
[--jobs N] [--out DIR] [--only DIR ...] [--report-only] [--publish] [OVERRIDE ...]``.

Runs the paper's experiments (the presets in ``conf/experiment/``) under each reading named by ``--reading``
(``default``: the problem's defaults, the best consistent reading of docs/readings.md; ``literal``:
``conf/reading/literal.yaml``; both by default) with :func:`harness.running.study.run_sweeps`, every arm at the same
number of seeds and evaluations per step, then writes each experiment's tables (with the paper's values beside
ours), its figures, and ``REPRODUCTION.md`` with every claim of the paper judged under every reading
(:mod:`problems.bearing_only.paper.reproduction`). ``--readings`` runs the screening of the readings instead
(:mod:`.screening`).

``--smoke`` runs every preset at 3 seeds and 10 s episodes (part of the test suite); the full run is 100 seeds.
Seeds are paired (seed s gives every arm the same noise).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
from dataclasses import replace
from pathlib import Path

from harness.running.study import Sweep, archived_seeds, chunked, finish, recorded_timings, run_sweeps
from problems.bearing_only.paper import REPO

#: (sweep, the setting that gives its number of seeds): the slow arms of the optimizer comparison run as
#: sweeps of their own, so that the seeds of any arm can be changed alone
SWEEPS = (
    (Sweep("table2", "table2"), "seeds"),
    (Sweep("table3", "table3"), "seeds"),
    (Sweep("fig11", "fig11"), "seeds"),
    (Sweep("table5", "table5", ("optimizer=ncmogwo,mopso,moaoa",)), "seeds"),
    (Sweep("table5", "table5", ("optimizer=sqp",)), "sqp_seeds"),
    (Sweep("table5", "table5", ("optimizer=nsga2",)), "nsga2_seeds"),
)
DIRECTORIES = tuple(dict.fromkeys(sweep.directory for sweep, _ in SWEEPS))
#: the readings a reproduction runs under: name -> the overrides that select it
READINGS = {"default": (), "literal": ("+reading=literal",)}

#: seeds per setting: the full run, and --smoke
DEFAULT_SEEDS = {"seeds": 100, "sqp_seeds": 100, "nsga2_seeds": 100}
SMOKE_SEEDS = dict.fromkeys(DEFAULT_SEEDS, 3)
SEED_HELP = {"seeds": "seeds per arm", "sqp_seeds": "seeds of the SQP arm of tables 5 and 6",
             "nsga2_seeds": "seeds of the NSGA-II arm"}


def parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m harness.reproduce", description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="3 seeds, 10 s episodes (a quick end-to-end check)")
    parser.add_argument("--readings", action="store_true",
                        help="the screening of the paper's readings instead (see --readings --help)")
    for setting, text in SEED_HELP.items():
        parser.add_argument("--" + setting.replace("_", "-"), type=int, dest=setting,
                            help=f"{text} (default {DEFAULT_SEEDS[setting]}; 3 with --smoke; 0 skips)")
    parser.add_argument("--reading", nargs="+", choices=list(READINGS), default=list(READINGS), dest="readings_run",
                        help="the readings to run under (default: all)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel jobs (default: all cores)")
    parser.add_argument("--out", type=Path, help="output directory (default results/reproduction[-smoke])")
    parser.add_argument("--only", nargs="+", choices=DIRECTORIES, help="run only these sweep directories")
    parser.add_argument("--report-only", action="store_true", help="skip running; rebuild tables and REPRODUCTION.md")
    parser.add_argument("--publish", action="store_true", help="copy REPRODUCTION.md and its figures into the repository")
    parser.add_argument("--chunk", type=int, metavar="N",
                        help="run every sweep N seeds at a time, in rounds over the sweeps (a run stopped early has "
                             "advanced every arm alike)")
    parser.add_argument("--no-archive", action="store_true",
                        help="neither skip the runs the archive holds (results/archive) nor read them for the report")
    parser.add_argument("extra", nargs="*", help="further overrides for every sweep (e.g. problem.integrator=euler)")
    return parser


def _unarchived(sweep: Sweep, extra: list[str]) -> Sweep:
    """``sweep`` limited to the seeds the archive does not hold yet (the archived runs are read by the report), then
    those it holds without the metrics measured since (their reruns supplement them)."""
    held, short, note = archived_seeds(sweep, extra)
    if note:
        print(f"note: {note}", flush=True)
    if not held and not short:
        return sweep
    rerun = f" ({len(short)} of them without metrics measured since: rerun last, to supplement them)" if short else ""
    print(f"{sweep.directory} ({' '.join(sweep.overrides) or 'all arms'}): {len(held) + len(short)} of {sweep.seeds} "
          f"seeds archived{rerun}", flush=True)
    new = [s for s in range(sweep.seeds) if s not in held and s not in short]
    return replace(sweep, only_seeds=tuple(new + sorted(short)))


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--readings" in argv:
        from problems.bearing_only.paper.screening import main as screening

        return screening(argv)
    args = parser().parse_args(argv)
    defaults = SMOKE_SEEDS if args.smoke else DEFAULT_SEEDS
    seeds = {k: default if getattr(args, k) is None else getattr(args, k) for k, default in defaults.items()}
    extra = list(args.extra) + (["problem.duration=10"] if args.smoke else [])
    out = (args.out or Path("results") / ("reproduction-smoke" if args.smoke else "reproduction")).resolve()
    chosen = [
        replace(sweep, directory=f"{reading}/{sweep.directory}", overrides=(*READINGS[reading], *sweep.overrides),
                seeds=seeds[setting])
        for reading in args.readings_run for sweep, setting in SWEEPS
        if seeds[setting] > 0 and (not args.only or sweep.directory in args.only)
    ]
    use_archive = not (args.smoke or args.no_archive)
    if use_archive and not args.report_only:
        chosen = [_unarchived(sweep, extra) for sweep in chosen]
    if args.chunk:
        chosen = chunked(chosen, args.chunk)
    failures: list[str] = []
    if args.report_only:
        total = recorded_timings(out)
    else:
        total, failures = run_sweeps(chosen, out, args.jobs, extra)

    from problems.bearing_only.paper.reproduction import publish, write_reproduction

    settings = {
        **seeds, "extra": extra, "jobs": args.jobs, "smoke": args.smoke, "readings": list(args.readings_run),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
        "archive": use_archive,
    }
    directories = list(dict.fromkeys(s.directory.split("/", 1)[1] for s in chosen))
    path = write_reproduction(out, directories, total, settings)
    return finish(path, publish if args.publish else None, failures, out, REPO)


if __name__ == "__main__":
    sys.exit(main())
