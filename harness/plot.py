"""Figures of a run, of a sweep, and the paper's Figure 4.

``python -m harness.plot PATH [--out DIR] [--by KEY ...]``: PATH holding ``record.json`` is one run (its
problem's run figures, e.g. Figure 8, beside the record); PATH holding records in subdirectories is a sweep
(its runs grouped into arms, figures over the seeds of each arm, written into PATH).
``python -m harness.plot --heatmap [--out DIR]``: the paper's Figure 4 (1/cond(O) over R/V and the separation
angle). Every figure is written as PNG and PDF.

This module only dispatches: it reads the records, decides the arms and calls the problem's drawing code
(``problems/<name>/figures.py``, ``problems/<name>/sweep_figures.py``); see docs/figures.md.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import sys
import warnings
from pathlib import Path

from harness.records import RECORD_NAME, flatten, read_records

#: problem name -> "module:function" drawing one run directory, ``f(run_dir, out_dir, record) -> [paths]``
RUN_FIGURES = {
    "bearing_only": "problems.bearing_only.figures:draw_run",
}
#: problem name -> "module:function" drawing a sweep, ``f(arms, out_dir, settings) -> [paths]``
SWEEP_FIGURES = {
    "bearing_only": "problems.bearing_only.sweep_figures:draw_sweep",
}
#: a sweep of other (or of mixed) problems: box plots of the record metrics only
FALLBACK_SWEEP_FIGURES = "problems.bearing_only.sweep_figures:draw_boxplots_only"
#: ``--heatmap``: ``f(out_dir) -> [paths]``
HEATMAP = "problems.bearing_only.figures:draw_heatmap"
#: config keys that never tell arms apart
NOT_ARM_KEYS = ("seed",)


def _call(target: str, *args):
    module, function = target.split(":")
    return getattr(importlib.import_module(module), function)(*args)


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
    record = json.loads((Path(run_dir) / RECORD_NAME).read_text())
    name = problem_name(record)
    if name not in RUN_FIGURES:
        raise SystemExit(f"harness.plot: no figures for problem {name!r} (known: {', '.join(RUN_FIGURES)})")
    return _call(RUN_FIGURES[name], Path(run_dir), out_dir, record)


# --- sweeps: settings and arms --------------------------------------------------------------------------


def sweep_settings(sweep_dir: Path) -> dict:
    """What the sweep's ``multirun.yaml`` says: ``by`` and ``metrics`` (its ``report`` section) and ``order``
    (key -> values in the order the sweep listed them); empty when there is no readable file."""
    path = Path(sweep_dir) / "multirun.yaml"
    try:
        import yaml

        config = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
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
    order = {}
    for override in sweeps:
        key, _, values = override.partition("=")
        if values and "(" not in values:
            order.setdefault(key.lstrip("+~"), [v.strip() for v in values.split(",")])
    return {"by": _as_list(report.get("by")), "metrics": _as_list(report.get("metrics")), "order": order}


def _as_list(value) -> list[str]:
    if value is None:
        return []
    return [str(v) for v in (value if isinstance(value, (list, tuple)) else [value])]


def _config_row(record: dict) -> dict:
    row = {k: v for k, v in flatten(record.get("config") or {}).items() if not k.endswith("_target_")}
    row.update(problem=record.get("problem"), optimizer=record.get("optimizer"), seed=record.get("seed"))
    return row


def _text(value) -> str:
    """A config value as an arm label: ``15.0`` -> ``15``, ``0.1`` -> ``0.1``."""
    if isinstance(value, float) and math.isfinite(value):
        return f"{value:.0f}" if value.is_integer() else f"{value:g}"
    return str(value)


def arm_keys(rows: list[dict], preferred: list[str] = ()) -> list[str]:
    """The config keys that tell the runs apart, apart from the seed: each key in turn (``preferred`` first,
    then problem and optimizer, then the rest by name) is taken when it splits the runs further, so a key that
    only follows another (an optimizer's own parameters follow ``optimizer``) is left out."""
    names = sorted({key for row in rows for key in row})
    candidates = list(dict.fromkeys([*preferred, "problem", "optimizer", *names]))
    chosen: list[str] = []
    count = 1
    for key in candidates:
        if key in NOT_ARM_KEYS or not any(key in row for row in rows):
            continue
        n = len({tuple(_text(row.get(k)) for k in [*chosen, key]) for row in rows})
        if n > count:
            chosen.append(key)
            count = n
    return chosen


def arm_label(keys: list[str], values: tuple) -> str:
    """``optimizer`` -> ``ncmogwo``; ``problem.theta0`` -> ``theta0=15``; several keys joined by ``, ``."""
    parts = []
    for key, value in zip(keys, values):
        parts.append(_text(value) if key in ("problem", "optimizer") else f"{key.rsplit('.', 1)[-1]}={_text(value)}")
    return ", ".join(parts) if parts else "all runs"


def _sort_key(key: str, values: list, order: dict):
    """Arms sorted numerically when a key's values are numbers, else as the sweep listed them."""
    listed = [str(v).lower() for v in order.get(key, [])]
    numbers = []
    for value in values:
        try:
            numbers.append(float(value))
        except (TypeError, ValueError):
            numbers = None
            break

    def rank(value):
        if numbers is not None:
            return (0, float(value), "")
        text = _text(value).lower()
        return (1, listed.index(text) if text in listed else len(listed), text)

    return rank


def sweep_arms(records: list[dict], by: list[str] | None = None, settings: dict | None = None):
    """``(keys, [(label, records), ...])``: the ``ok`` records grouped by ``by`` (default: :func:`arm_keys`
    with the sweep's ``report.by`` preferred)."""
    settings = settings or {}
    ok = [r for r in records if r.get("status") == "ok"]
    rows = [_config_row(r) for r in ok]
    if by:
        known = sorted({k for row in rows for k in row})
        missing = [k for k in by if k not in known]
        if missing and rows:
            raise SystemExit(f"harness.plot: --by {', '.join(missing)}: no such key (known: {', '.join(known)})")
        keys = list(by)
    else:
        keys = arm_keys(rows, settings.get("by") or [])
    groups: dict[tuple, list[dict]] = {}
    values: dict[tuple, tuple] = {}
    for record, row in zip(ok, rows):
        raw = tuple(row.get(k) for k in keys)
        text = tuple(map(_text, raw))
        groups.setdefault(text, []).append(record)
        values.setdefault(text, raw)
    order = settings.get("order") or {}
    ranked = list(groups)
    for position in reversed(range(len(keys))):
        rank = _sort_key(keys[position], [values[g][position] for g in ranked], order)
        ranked.sort(key=lambda g: rank(values[g][position]))
    return keys, [(arm_label(keys, values[g]), sorted(groups[g], key=_seed_order)) for g in ranked]


def _seed_order(record: dict):
    seed = record.get("seed")
    return (0, seed, "") if isinstance(seed, (int, float)) else (1, 0, str(seed))


def plot_sweep(sweep_dir: Path, out_dir: Path | None = None, by: list[str] | str | None = None) -> list[Path]:
    """Draw a sweep's figures into ``out_dir`` (default: the sweep directory); returns the PNG and PDF paths."""
    sweep_dir = Path(sweep_dir)
    out_dir = Path(out_dir) if out_dir else sweep_dir
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # foreign or unreadable records are skipped here
        records = read_records(sweep_dir)
    settings = sweep_settings(sweep_dir)
    keys, arms = sweep_arms(records, [by] if isinstance(by, str) else by, settings)
    if not arms:
        return []
    names = {problem_name(record) for _, runs in arms for record in runs}
    name = names.pop() if len(names) == 1 else None
    out_dir.mkdir(parents=True, exist_ok=True)
    settings = {
        **settings, "keys": keys, "sweep": sweep_dir.name or str(sweep_dir),
        "failed": sum(r.get("status") != "ok" for r in records),
    }
    return [Path(p) for p in _call(SWEEP_FIGURES.get(name, FALLBACK_SWEEP_FIGURES), arms, out_dir, settings)]


def plot_heatmap(out_dir: Path | None = None) -> list[Path]:
    """The paper's Figure 4 into ``out_dir`` (default: the current directory)."""
    out_dir = Path(out_dir) if out_dir else Path.cwd()
    out_dir.mkdir(parents=True, exist_ok=True)
    return [Path(p) for p in _call(HEATMAP, out_dir)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.plot", description=__doc__.splitlines()[0])
    parser.add_argument("path", type=Path, nargs="?", help="a run directory (record.json) or a sweep directory")
    parser.add_argument("--out", type=Path, default=None, help="where to write the figures (default: PATH)")
    parser.add_argument("--by", action="append", default=None, metavar="KEY",
                        help="sweep arms by this config key (repeat or comma-separate; default: the keys that vary)")
    parser.add_argument("--heatmap", action="store_true", help="draw Figure 4, 1/cond(O) over R/V and lambda")
    args = parser.parse_args(argv)
    if args.path is None and not args.heatmap:
        parser.error("give a run or sweep directory, or --heatmap")
    paths: list[Path] = []
    if args.path is not None:
        if (args.path / RECORD_NAME).is_file():
            paths += plot_run(args.path, args.out)
        elif args.path.is_dir() and any(args.path.rglob(RECORD_NAME)):
            by = [k.strip() for item in args.by for k in item.split(",") if k.strip()] if args.by else None
            drawn = plot_sweep(args.path, args.out, by)
            if not drawn:
                print(f"harness.plot: {args.path}: no ok records to draw", file=sys.stderr)
                return 1
            paths += drawn
        else:
            parser.error(f"{args.path}: no record.json in it or below it")
    if args.heatmap:
        paths += plot_heatmap(args.out or args.path)
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
