"""``python -m harness.report DIR --export ioh OUT``: the runs' anytime curves (:mod:`harness.report.anytime`) in the
IOHprofiler format that IOHinspector (``DataManager.add_folder``) and IOHanalyzer read (docs/anytime.md).

The format is IOHexperimenter's: per algorithm and function a JSON file of meta-data (``IOHprofiler_f<id>_<name>.json``)
naming a space-separated data file (``data_f<id>_<name>/IOHprofiler_f<id>_DIM<d>.dat``) with one block per run, its
header line ``evaluations raw_y`` and its rows from evaluation 1 on. Here

- an *algorithm* is an arm (its label), a *function* a problem and an indicator (``bearing_only-hv``,
  ``bearing_only-igd_plus``; ``maximization`` true for the HV ratio, false for the normalised IGD+), the
  instance 1 and the dimension 1 (a curve summarises many calls, not one search space);
- a *run* is one harness run (a seed): its rows are the run's median over its calls at each checkpoint of the
  call's budget (the ``evaluations`` column: the checkpoint's evaluations, the median over the calls), after a row
  at evaluation 1 with the value of an empty set (HV ratio 0, IGD+ infinite), since the format starts every run
  at evaluation 1 and nothing has been scored there.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from harness.indicators.anytime import INDICATORS
from harness.report.anytime import run_tables
from harness.results.records import atomic_write_text

FORMATS = ("ioh",)
#: the value of an empty set at evaluation 1, per indicator
EMPTY = {"hv": 0.0, "igd_plus": float("inf")}
MAXIMIZATION = {"hv": True, "igd_plus": False}
FORMAT_VERSION = "0.3.3"  # the IOHexperimenter meta-data version whose keys these are


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_") or "arm"


def _number(value: float) -> str:
    return "inf" if value == float("inf") else repr(float(value))


def _run_rows(table, indicator: str) -> list[tuple[int, float]]:
    """``(evaluations, value)`` of one run: the empty set at 1, then each checkpoint (the last of equal counts)."""
    rows: dict[int, float] = {}
    for evals, value in zip(table["evals"].to_numpy(), table[f"{indicator}_median"].to_numpy()):
        rows[max(1, int(round(evals)))] = float(value)
    if 1 not in rows:
        rows = {1: EMPTY[indicator], **rows}
    return sorted(rows.items())


def export_ioh(arms, out_dir: Path) -> list[Path]:
    """Write the anytime curves of ``arms`` (:class:`harness.results.arms.Arm`) into ``out_dir`` in the IOHprofiler format;
    returns the meta-data files written (none when no run has anytime data)."""
    out_dir = Path(out_dir)
    found = []  # (arm, problem, [(record, table)])
    for arm in arms:
        by_problem: dict[str, list] = {}
        for record in arm.records:
            tables = run_tables([record])
            if tables:
                by_problem.setdefault(str(record.get("problem")), []).append((record, tables[0]))
        found += [(arm, problem, runs) for problem, runs in by_problem.items()]
    functions = sorted({f"{problem}-{indicator}" for _, problem, _ in found for indicator in INDICATORS})
    function_id = {name: i + 1 for i, name in enumerate(functions)}
    written = []
    for arm, problem, runs in found:
        folder = out_dir / _slug(arm.label)
        for indicator in INDICATORS:
            name = f"{problem}-{indicator}"
            fid = function_id[name]
            data = Path(f"data_f{fid}_{_slug(name)}") / f"IOHprofiler_f{fid}_DIM1.dat"
            lines, meta_runs = [], []
            for record, table in runs:
                rows = _run_rows(table, indicator)
                lines.append("evaluations raw_y")
                lines += [f"{evals} {_number(value)}" for evals, value in rows]
                best = max(rows, key=lambda r: r[1]) if MAXIMIZATION[indicator] else min(rows, key=lambda r: r[1])
                meta_runs.append({"instance": 1, "evals": rows[-1][0],
                                  "best": {"evals": best[0], "x": [], "y": best[1]},
                                  "seed": int(record.get("seed", 0))})
            (folder / data).parent.mkdir(parents=True, exist_ok=True)
            atomic_write_text(folder / data, "\n".join(lines) + "\n")
            meta = {
                "version": FORMAT_VERSION, "suite": "harness", "function_id": fid, "function_name": name,
                "maximization": MAXIMIZATION[indicator],
                "algorithm": {"name": arm.label, "info": "harness anytime quality: median over a run's calls"},
                "attributes": ["evaluations", "raw_y"],
                "scenarios": [{"dimension": 1, "path": data.as_posix(), "runs": meta_runs}],
            }
            path = folder / f"IOHprofiler_f{fid}_{_slug(name)}.json"
            atomic_write_text(path, json.dumps(meta, indent=1, allow_nan=True) + "\n")
            written.append(path)
    return written
