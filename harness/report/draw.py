"""Drawing the figures records declare: a run's (the problem's run figure, :class:`harness.api.Figures`, carried
in the record) and a sweep's (its runs grouped into arms, :mod:`harness.results.arms`, the sweep figure the
problem declares when every run declares the same one, and the framework's box plots of the metrics).

This module only dispatches on what the records say; it imports no problem. The command is
``python -m harness.plot`` (:mod:`harness.plot`); see docs/figures.md.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

from harness.api import DeclarationError, load_declared
from harness.results.arms import Arm, group_records
from harness.report.figures import DEFAULT_FORMATS, draw_boxplots, draw_error_curves
from harness.results.records import RECORD_NAME, read_records, sweep_settings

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


def sweep_arms(records: list[dict], by: list[str] | None = None, settings: dict | None = None) -> list[Arm]:
    """The ``ok`` records grouped into arms by ``by`` (default: the keys that vary, the sweep's ``report.by``
    first), ordered as :func:`harness.results.arms.group_records` orders them."""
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
    from harness.report.anytime import draw_curves

    return (paths + draw_error_curves(arms, out_dir, settings) + draw_curves(arms, out_dir, settings)
            + draw_boxplots(arms, out_dir, settings))
