"""``python -m harness.plot RUN_DIR [--out DIR]``: draw a run's figures beside its record.

Reads ``record.json`` in RUN_DIR and dispatches on the problem that produced it; each problem keeps its
drawing code in its own package (``problems/<name>/figures.py``).
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path

#: problem name -> "module:function" drawing one run directory, ``f(run_dir, out_dir, record) -> [paths]``
RUN_FIGURES = {
    "bearing_only": "problems.bearing_only.figures:draw_run",
}


def problem_name(record: dict) -> str | None:
    """The problem a record belongs to: its ``problem`` field as a name, a config dict, or a ``_target_``."""
    problem = record.get("problem")
    if isinstance(problem, dict):
        problem = problem.get("name") or problem.get("_target_")
    if problem is None:
        problem = record.get("config", {}).get("problem", {}).get("_target_")
    if isinstance(problem, str) and "." in problem:
        # a _target_ such as problems.bearing_only.episode.BearingOnlyProblem
        parts = problem.split(".")
        problem = parts[1] if parts[0] == "problems" and len(parts) > 2 else parts[-1]
    return problem


def plot_run(run_dir: Path, out_dir: Path | None = None) -> list[Path]:
    """Draw the figures of one run directory into ``out_dir`` (default: the run directory); returns the files."""
    record = json.loads((Path(run_dir) / "record.json").read_text())
    name = problem_name(record)
    if name not in RUN_FIGURES:
        raise SystemExit(f"harness.plot: no figures for problem {name!r} (known: {', '.join(RUN_FIGURES)})")
    module, function = RUN_FIGURES[name].split(":")
    return getattr(importlib.import_module(module), function)(Path(run_dir), out_dir, record)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.plot", description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path, help="a run directory holding record.json and trace.csv")
    parser.add_argument("--out", type=Path, default=None, help="where to write the figures (default: RUN_DIR)")
    args = parser.parse_args(argv)
    if not (args.run_dir / "record.json").is_file():
        parser.error(f"{args.run_dir}: no record.json")
    for path in plot_run(args.run_dir, args.out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
