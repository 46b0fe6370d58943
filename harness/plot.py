"""Figures of a run and of a sweep: ``python -m harness.plot PATH [--out DIR] [--by KEY ...] [--formats png pdf]``.

PATH holding ``record.json`` is one run: the run figure its problem declares
(:class:`harness.api.Figures`, carried in the record), written beside the record. PATH holding records in
subdirectories is a sweep: its runs grouped into arms (:mod:`harness.results.arms`), the sweep figure the problem
declares (when every run's problem declares the same one) and the framework's box plots of the metrics.

This module only dispatches on what the records say; it imports no problem. Figures are PNG unless
``--formats`` asks for more (``png pdf svg``); see docs/figures.md.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.report.draw import FORMATS, PlotError, plot_run, plot_sweep
from harness.report.figures import DEFAULT_FORMATS
from harness.results.records import RECORD_NAME


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.plot", description=__doc__.splitlines()[0])
    parser.add_argument("path", type=Path, help="a run directory (record.json) or a sweep directory")
    parser.add_argument("--out", type=Path, default=None, help="where to write the figures (default: PATH)")
    parser.add_argument("--by", action="append", default=None, metavar="KEY",
                        help="sweep arms by this config key (repeat or comma-separate; default: the keys that vary)")
    parser.add_argument("--formats", nargs="+", choices=FORMATS, default=list(DEFAULT_FORMATS),
                        help="file formats (default: png)")
    args = parser.parse_args(argv)
    try:
        if (args.path / RECORD_NAME).is_file():
            paths = plot_run(args.path, args.out, args.formats)
        elif args.path.is_dir() and any(args.path.rglob(RECORD_NAME)):
            by = [k.strip() for item in args.by for k in item.split(",") if k.strip()] if args.by else None
            paths = plot_sweep(args.path, args.out, by, args.formats)
            if not paths:
                print(f"harness.plot: {args.path}: no ok records to draw", file=sys.stderr)
                return 1
        else:
            parser.error(f"{args.path}: no record.json in it or below it")
    except PlotError as err:
        print(f"harness.plot: {err}", file=sys.stderr)
        return 2
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
