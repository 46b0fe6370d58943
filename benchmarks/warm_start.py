"""Warm starts against cold starts, paired by seed, on the DF problems and on the bearing-only loop.

Two sweeps, each arm run cold (``warm_start=false``, every call starts from a uniform population) and warm
(``warm_start=true``, every call after the first seeded with the previous call's front), same seeds:

- ``df``: ``problem=dynamic`` on ``--df`` problems (default df1, df2, df5) with NCMOGWOA, MOPSO, MOAOA and
  NSGA-II, 31 environments of 1000 evaluations each: MIGD and MHV;
- ``bearing``: the Table 5 setting (``+experiment=table5``: the default reading, 100 s episodes, 1100
  evaluations per control step) with the cheap arms NCMOGWOA, MOPSO and MOAOA: pos_rmse, GD and IGD.

Each sweep is the command line's multirun (``python -m harness ... -m``, resumable: a rerun into the same
``--out`` runs only what is missing), reported twice with ``python -m harness.report``'s paired statistics
(signed-rank on the seed pairs, Holm across arms, A12, the marks; docs/report.md):

- ``effect``: ``--by [problem] optimizer warm_start --control False``, each optimizer warm against itself cold;
- ``comparison``: ``--by [problem] warm_start optimizer --control ncmogwo``, the paper's comparison (every arm
  against NCMOGWOA) within the cold arms and within the warm arms, so that a change of ranking shows.

The bearing-only sweep's cold runs are also matched with the archived Table 5 runs (``results/archive``,
part ``default/table5``) by config hash and seed: with the switch off they must be the archived runs, every
metric equal.

Run from the repository root (docs/warm_start.md has the figures)::

    python benchmarks/warm_start.py                     # 10 DF seeds, 10 bearing-only seeds
    python benchmarks/warm_start.py --seeds 3 --df-seeds 3 --out results/warm_start_small
    python benchmarks/warm_start.py --only df
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DF_OPTIMIZERS = ("ncmogwo", "mopso", "moaoa", "nsga2")
BEARING_OPTIMIZERS = ("ncmogwo", "mopso", "moaoa")
DF_METRICS = ("migd", "mhv")
BEARING_METRICS = ("pos_rmse", "gd", "igd")


def harness(*args: str, module: str = "harness") -> int:
    """``python -m <module> args`` from the repository root (this checkout's packages), its output passed on."""
    print("$ python -m", module, " ".join(args), flush=True)
    return subprocess.run([sys.executable, "-m", module, *args], cwd=REPO).returncode


def listed(values) -> str:
    return "[" + ",".join(values) + "]"


def sweeps(args) -> dict[str, tuple[list[str], list[str], tuple[str, ...]]]:
    """Per sweep: its command line, its report's strata keys, its metrics."""
    warm = ["warm_start=false,true"]
    df = ["problem=dynamic", "-m", f"problem.name={','.join(args.df)}", f"optimizer={','.join(DF_OPTIMIZERS)}",
          *warm, f"seed=range({args.df_seeds})"]
    bearing = ["+experiment=table5", "-m", f"optimizer={','.join(BEARING_OPTIMIZERS)}", *warm,
               f"seed=range({args.seeds})", "report.reference=null"]
    return {"df": (df, ["problem.name"], DF_METRICS), "bearing": (bearing, [], BEARING_METRICS)}


def against_archive(folder: Path, part: str = "default/table5") -> bool:
    """Print how the cold runs in ``folder`` compare with the archived runs of the same config hash and seed;
    whether every one that the archive holds has every metric equal (and at least one is held)."""
    sys.path.insert(0, str(REPO))
    from harness.results.records import read_records
    from harness.results.resultset import load

    archived = {(r["config_hash"], int(r["seed"])): r for r in load(part, quiet=True).records}
    cold = [r for r in read_records(folder) if r.get("status") == "ok" and not r["config"].get("warm_start")]
    held = [(r, archived[(r["config_hash"], int(r["seed"]))]) for r in cold
            if (r["config_hash"], int(r["seed"])) in archived]
    differ = [f"{r['optimizer']} seed {r['seed']}: {name}" for r, a in held for name, value in r["metrics"].items()
              if name in a["metrics"] and not _same_number(value, a["metrics"][name])]
    print(f"cold runs against the archive's {part}: {len(held)} of {len(cold)} held there (same config hash and "
          f"seed), {len(differ)} metric values differ" + "".join(f"\n  {line}" for line in differ[:20]))
    return bool(held) and not differ


def _same_number(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return a == b or (a != a and b != b)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="results/warm_start", help="the sweeps' folder (default: %(default)s)")
    parser.add_argument("--seeds", type=int, default=10, help="bearing-only seeds per arm (default: %(default)s)")
    parser.add_argument("--df-seeds", type=int, default=10, help="DF seeds per arm (default: %(default)s)")
    parser.add_argument("--df", nargs="+", default=["df1", "df2", "df5"], help="DF problems (default: %(default)s)")
    parser.add_argument("--only", choices=("df", "bearing"), help="run one of the two sweeps")
    args = parser.parse_args(argv)
    out = (Path.cwd() / args.out).resolve()
    failed = 0
    for name, (command, strata, metrics) in sweeps(args).items():
        if args.only and name != args.only:
            continue
        folder = out / name
        by_effect = [*strata, "optimizer", "warm_start"]
        code = harness(*command, f"hydra.sweep.dir={folder}", f"report.by={listed(by_effect)}",
                       "report.control=False", f"report.metrics={listed(metrics)}")
        failed |= code != 0
        for view, by, control in (("effect", by_effect, "False"),
                                  ("comparison", [*strata, "warm_start", "optimizer"], "ncmogwo")):
            failed |= harness(str(folder), "--by", *by, "--control", control, "--metrics", *metrics,
                              "--out", str(folder / view), module="harness.report") != 0
        if name == "bearing":
            failed |= not against_archive(folder)
    return int(failed)


if __name__ == "__main__":
    sys.exit(main())
