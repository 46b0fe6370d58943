"""Figures of a run and of a sweep: ``python -m harness.plot PATH [--out DIR] [--by KEY ...] [--formats png pdf]``.

PATH holding ``record.json`` is one run: the run figure its problem declares
(:class:`harness.api.Figures`, carried in the record), written beside the record. PATH holding records in
subdirectories is a sweep: its runs grouped into arms (:mod:`harness.arms`), the sweep figure the problem
declares (when every run's problem declares the same one) and the framework's box plots of the metrics.

This module only dispatches on what the records say; it imports no problem. Figures are PNG unless
``--formats`` asks for more (``png pdf svg``); see docs/figures.md.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path

from harness.api import DeclarationError, load_declared
from harness.arms import Arm, group_records
from harness.figures import DEFAULT_FORMATS, draw_boxplots, draw_error_curves
from harness.records import RECORD_NAME, read_records

FORMATS = ("png", "pdf", "svg")


class PlotError(RuntimeError):
    """Nothing can be drawn as asked; ``str()`` is a one-line message for the command line."""


def resolve(target: str):
    """The figure function a ``"module:function"`` declaration names."""
    try:
        return load_declared(target)
    except DeclarationError as err:
        raise PlotError(f"figure function: {err}") from None


def _figures(record: dict) -> dict:
    return ((record.get("declarations") or {}).get("figures")) or {}


def plot_run(run_dir: Path, out_dir: Path | None = None, formats=DEFAULT_FORMATS) -> list[Path]:
    """Draw the run figure of one run directory into ``out_dir`` (default: the run directory)."""
    run_dir = Path(run_dir)
    record = json.loads((run_dir / RECORD_NAME).read_text(encoding="utf-8"))
    target = _figures(record).get("run")
    if not target:
        raise PlotError(f"problem {record.get('problem')!r} declares no run figure")
    return [Path(p) for p in resolve(target)(run_dir, Path(out_dir) if out_dir else run_dir, record, tuple(formats))]


def sweep_settings(sweep_dir: Path) -> dict:
    """What the sweep's ``multirun.yaml`` says: ``by``, ``metrics``, ``control`` and ``reference`` (its
    ``report`` section) and ``order`` (key -> values in the order the sweep listed them); empty when there is
    no readable file."""
    try:
        import yaml

        config = yaml.safe_load((Path(sweep_dir) / "multirun.yaml").read_text(encoding="utf-8")) or {}
    except Exception:  # noqa: BLE001 - no file, or not YAML: the sweep is drawn without it
        return {}
    report = config.get("report") if isinstance(config.get("report"), dict) else {}
    hydra = config.get("hydra") if isinstance(config.get("hydra"), dict) else {}
    sweeps = []
    params = (hydra.get("sweeper") or {}).get("params") if isinstance(hydra.get("sweeper"), dict) else None
    if isinstance(params, dict):
        sweeps += [f"{key}={value}" for key, value in params.items()]
    overrides = hydra.get("overrides") if isinstance(hydra.get("overrides"), dict) else {}
    sweeps += [str(o) for o in (overrides.get("task") or [])]
    from harness.schema import run_only_keys

    run_only, order = set(run_only_keys()), {}
    for override in sweeps:
        key, _, values = override.partition("=")
        if values and "(" not in values:
            if key.lstrip("+~") not in run_only:  # launch_dir, sweep_id: where and how it ran, not its arms
                order.setdefault(key.lstrip("+~"), [v.strip() for v in values.split(",")])
    return {
        "by": _as_list(report.get("by")), "metrics": _as_list(report.get("metrics")), "order": order,
        "control": report.get("control"), "reference": report.get("reference"),
    }


def _as_list(value) -> list[str]:
    if value is None:
        return []
    return [str(v) for v in (value if isinstance(value, (list, tuple)) else [value])]


def sweep_arms(records: list[dict], by: list[str] | None = None, settings: dict | None = None) -> list[Arm]:
    """The ``ok`` records grouped into arms by ``by`` (default: the keys that vary, the sweep's ``report.by``
    first), ordered as :func:`harness.arms.group_records` orders them."""
    settings = settings or {}
    try:
        return group_records(records, by, preferred=settings.get("by") or [], order=settings.get("order"))
    except KeyError as err:
        raise PlotError(f"--by {err.args[0]}") from None


def plot_sweep(
    sweep_dir: Path, out_dir: Path | None = None, by: list[str] | None = None, formats=DEFAULT_FORMATS
) -> list[Path]:
    """Draw a sweep's figures into ``out_dir`` (default: the sweep directory); returns the files."""
    sweep_dir = Path(sweep_dir)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # foreign or unreadable records are skipped here
        records = read_records(sweep_dir)
    return plot_records(records, sweep_settings(sweep_dir), Path(out_dir) if out_dir else sweep_dir,
                        sweep_dir.name or str(sweep_dir), by, formats)


def plot_records(
    records: list[dict], settings: dict, out_dir: Path, name: str, by: list[str] | None = None,
    formats=DEFAULT_FORMATS,
) -> list[Path]:
    """Draw the sweep figures of ``records`` (a folder's or an archive part's, with its report ``settings``,
    :func:`sweep_settings`) into ``out_dir``, titled ``name``; returns the files."""
    arms = sweep_arms(records, by, settings)
    if not arms:
        return []
    settings = {
        **settings, "keys": list(arms[0].keys), "sweep": name, "formats": tuple(formats),
        "failed": sum(r.get("status") != "ok" for r in records),
    }
    out_dir = Path(out_dir)
    targets = {_figures(r).get("sweep") for arm in arms for r in arm.records}
    paths: list[Path] = []
    if len(targets) == 1 and None not in targets:
        paths += [Path(p) for p in resolve(targets.pop())(arms, out_dir, settings)]
    from harness.anytime import draw_curves

    return (paths + draw_error_curves(arms, out_dir, settings) + draw_curves(arms, out_dir, settings)
            + draw_boxplots(arms, out_dir, settings))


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
