"""The archive of published runs: ok records of sweeps kept in the repository (``results/archive/``), compact,
append-only and fingerprinted, so that a new optimizer is compared with archived arms seed by seed without
rerunning them (``python -m harness.report DIR --against PART``). The format is described in docs/archive.md;
the command ``python -m harness.archive`` (add, list, verify) is :mod:`harness.archive`.

A *part* is one sweep's runs under one name, ``<reading>/<experiment>`` (from the records' ``+reading=`` and
``+experiment=`` overrides; ``default`` and the problem's name where absent). A part's folder holds

- ``part.json``: the fingerprint (the problem, its declared ``version`` and its config but for the keys the sweep
  varies), the problem's declarations and the sweep's report settings (stored once), the arms (config hash ->
  optimizer, job config without the seed, overrides) and the list of batches, written last and atomically;
- per batch (one ``add``), ``<batch>.runs.parquet`` (one row per run: arm, seed, metrics and timings in float64,
  finished, versions) and, for every run table the problem declares to archive (``BenchmarkProblem.archive``:
  ``trace``, ``fronts``), ``<batch>.<table>.parquet`` with the declared columns at their declared storage type.

Batches are only ever added, so the repository's history grows by the new runs alone; a reader reads the batches
``part.json`` lists, so a half-written batch is never seen.
"""

from __future__ import annotations

import fcntl
import functools
import json
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from harness.results.records import atomic_write_text, config_hash, read_records

FORMAT = 1
PART_FILE = "part.json"
#: the folder of the archive, relative to the repository (or the current directory)
ARCHIVE_DIR = Path("results") / "archive"
RECORD_KEYS = ("problem", "optimizer", "seed", "status", "error", "metrics", "timings", "config", "config_hash",
               "overrides", "versions", "finished")


class ArchiveError(RuntimeError):
    """A refused archive operation; ``str()`` is one line naming what is wrong."""


def default_archive() -> Path:
    """``$HARNESS_ARCHIVE`` if set, else ``results/archive`` under the current directory if it is there, else
    beside the installed package."""
    if os.environ.get("HARNESS_ARCHIVE"):
        return Path(os.environ["HARNESS_ARCHIVE"])
    here = Path.cwd() / ARCHIVE_DIR
    if here.is_dir():
        return here
    return Path(__file__).resolve().parents[2] / ARCHIVE_DIR


# --------------------------------------------------------------------------------------------- naming
def _override_value(overrides: list[str], key: str) -> str | None:
    found = [o.split("=", 1)[1] for o in overrides if o.lstrip("+~").split("=", 1)[0] == key and "=" in o]
    return found[-1] if found else None


def part_name(record: dict) -> str:
    """``<reading>/<experiment>``: the record's ``+reading=`` (``default`` without one) and ``+experiment=``
    (the problem's name without one)."""
    overrides = list(record.get("overrides") or [])
    reading = _override_value(overrides, "reading") or "default"
    return f"{reading}/{_override_value(overrides, 'experiment') or record.get('problem')}"


def varied_keys(records: list[dict], settings: dict | None = None) -> list[str]:
    """The problem keys that tell a sweep's arms apart: those the records differ in, and those the sweep lists
    several values of (its ``settings["order"]``, :func:`harness.results.records.sweep_settings`)."""
    configs = [_problem_config(r) for r in records]
    keys = {k for c in configs for k in c}
    differ = {k for k in keys if len({json.dumps(c.get(k), sort_keys=True) for c in configs}) > 1}
    listed = {k.split(".", 1)[1] for k, values in ((settings or {}).get("order") or {}).items()
              if k.startswith("problem.") and len(values) > 1}
    return sorted(differ | listed)


def _problem_config(record: dict) -> dict:
    return dict((record.get("config") or {}).get("problem") or {})


def fingerprint(records: list[dict], settings: dict | None = None) -> dict:
    """What a part's problem is: its name, declared version, the keys its sweep varies (:func:`varied_keys`),
    and its config on every other key. Raises :class:`ArchiveError` when the records disagree on any of them."""
    first = records[0]
    varied = varied_keys(records, settings)
    found = {
        "problem": first.get("problem"),
        "version": (first.get("declarations") or {}).get("version"),
        "varied": varied,
        "config": {k: v for k, v in _problem_config(first).items() if k not in varied},
    }
    for record in records[1:]:
        difference = differences(found, [record])
        if difference:
            raise ArchiveError(f"the records of {part_name(first)} disagree: {difference}")
    return found


def differences(print_: dict, records: list[dict], here: str = "here", there: str = "in the archive") -> str:
    """The first way ``records`` differ from the fingerprint ``print_``, as a phrase; empty when they agree."""
    for record in records:
        if record.get("problem") != print_["problem"]:
            return f"problem {record.get('problem')} {here}, {print_['problem']} {there}"
        version = (record.get("declarations") or {}).get("version")
        if version != print_["version"]:
            return f"problem version {version} {here}, {print_['version']} {there}"
        config = _problem_config(record)
        for key in sorted(set(config) | set(print_["config"])):
            if key in print_["varied"]:
                continue
            mine, theirs = config.get(key, "(unset)"), print_["config"].get(key, "(unset)")
            if not _same(mine, theirs):
                return f"problem.{key} = {mine} {here}, {theirs} {there}"
    return ""


def _same(a: Any, b: Any) -> bool:
    """Config values alike: numbers by value (``10`` is ``10.0``; NaN is NaN), anything else of one type."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (a, b)):
        return a == b or (math.isnan(a) and math.isnan(b))
    return type(a) is type(b) and a == b


# --------------------------------------------------------------------------------------------- declarations
def archive_spec(record: dict) -> dict[str, dict[str, dict]]:
    """The run tables the record's problem keeps in the archive (``declarations["archive"]``); for a record
    written before problems declared it, the declaration of the problem class its config names, if that class
    declares the record's version."""
    declared = (record.get("declarations") or {}).get("archive")
    if declared is not None:
        return declared
    live = _live_declarations(((record.get("config") or {}).get("problem") or {}).get("_target_"))
    if live and live.get("version") == (record.get("declarations") or {}).get("version"):
        return live.get("archive") or {}
    return {}


@functools.lru_cache(maxsize=8)
def _live_declarations(target: str | None) -> dict | None:
    if not target:
        return None
    from hydra.utils import get_class

    from harness.api import archive_declaration

    try:
        problem = get_class(target)
    except Exception:  # noqa: BLE001 - an unimportable class declares nothing here
        return None
    return {"version": getattr(problem, "version", None), "archive": archive_declaration(problem)}


# --------------------------------------------------------------------------------------------- storage
def _metric_columns(records: list[dict], block: str) -> list[str]:
    return list(dict.fromkeys(name for r in records for name in (r.get(block) or {})))


def arm_id(record: dict) -> str:
    """The hash of a record's config without its seed: what its runs over seeds share."""
    return config_hash({k: v for k, v in (record.get("config") or {}).items() if k != "seed"})


def _runs_table(records: list[dict]):
    import pyarrow as pa

    columns: dict[str, Any] = {
        "arm": pa.array([arm_id(r) for r in records], pa.string()).dictionary_encode(),
        "config_hash": pa.array([r["config_hash"] for r in records], pa.string()),
        "seed": pa.array([int(r["seed"]) for r in records], pa.int64()),
        "finished": pa.array([r.get("finished") for r in records], pa.float64()),
        "versions": pa.array([json.dumps(r.get("versions") or {}, sort_keys=True) for r in records],
                             pa.string()).dictionary_encode(),
    }
    for block, prefix in (("metrics", "m."), ("timings", "t.")):
        for name in _metric_columns(records, block):
            values = [(r.get(block) or {}).get(name) for r in records]
            columns[prefix + name] = pa.array([np.nan if v is None else float(v) for v in values], pa.float64())
    return pa.table(columns)


def _column_array(values, dtype: str, keep: np.ndarray):
    import pyarrow as pa

    if dtype == "category":
        text = np.asarray(values, dtype=object).astype(str)
        return pa.array(text, pa.string(), mask=~keep).dictionary_encode()
    if dtype == "bool":
        return pa.array(np.asarray(values, dtype=bool), pa.bool_(), mask=~keep)
    numeric = np.asarray(values, dtype=float)
    if dtype == "float16":
        array = numeric.astype(np.float16)
        return pa.array(array, pa.float16(), mask=~keep | np.isnan(numeric))
    return pa.array(numeric.astype(dtype), mask=~keep | (np.isnan(numeric) if dtype.startswith("float") else False))


def _run_table_arrays(records: list[dict], table: str, spec: dict[str, dict]):
    """The archived rows of one run table over ``records`` (those that have it), as an Arrow table."""
    import pyarrow as pa

    from harness.results.records import run_table

    parts = []
    for record in records:
        frame = run_table(record, table)
        if frame is None:
            continue
        n = len(frame)
        columns = {
            "config_hash": pa.array([record["config_hash"]] * n, pa.string()).dictionary_encode(),
            "seed": pa.array(np.full(n, int(record["seed"]), dtype=np.int64)),
        }
        for name, column in spec.items():
            if name not in frame.columns:
                continue
            keep = (np.arange(n) % int(column.get("every", 1))) == 0
            columns[name] = _column_array(frame[name].to_numpy(), column.get("dtype", "float32"), keep)
        parts.append(pa.table(columns))
    if not parts:
        return None
    return pa.concat_tables(parts, promote_options="permissive").unify_dictionaries()


def _write_parquet(table, path: Path) -> None:
    import pyarrow.parquet as pq

    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        pq.write_table(table, tmp, compression="zstd", compression_level=19, use_dictionary=True,
                       write_statistics=False)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@contextmanager
def _locked(archive: Path):
    archive.mkdir(parents=True, exist_ok=True)
    with open(archive / ".lock", "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield


# --------------------------------------------------------------------------------------------- parts
def read_part_file(part_dir: Path) -> dict:
    return json.loads((Path(part_dir) / PART_FILE).read_text(encoding="utf-8"))


def part_dirs(archive: Path | None = None) -> list[Path]:
    archive = Path(archive or default_archive())
    return sorted(p.parent for p in archive.glob(f"*/*/{PART_FILE}")) if archive.is_dir() else []


def find_part(name: str, archive: Path | None = None) -> Path:
    """The folder of the part ``name``; :class:`ArchiveError` naming the parts there are otherwise."""
    archive = Path(archive or default_archive())
    path = archive / name.strip("/")
    if (path / PART_FILE).is_file():
        return path
    known = ", ".join(p.relative_to(archive).as_posix() for p in part_dirs(archive)) or "none"
    raise ArchiveError(f"no archive part {name!r} in {archive} (parts: {known})")


@functools.lru_cache(maxsize=64)
def _batch_tables(part_dir: str, stamp: float, table: str):
    """Per (config hash, seed), the rows of ``table`` over every batch of a part (read once per part)."""
    import pyarrow.parquet as pq

    info = read_part_file(Path(part_dir))
    renamed = info.get("renamed") or {}
    frames = {}
    for batch in info["batches"]:
        path = Path(part_dir) / f"{batch['id']}.{table}.parquet"
        if table not in batch.get("tables", []) or not path.exists():
            continue
        data = pq.read_table(path).to_pandas()
        for column in data.columns:
            if str(data[column].dtype) in ("float16", "float32"):
                data[column] = data[column].astype("float64")
            elif str(data[column].dtype) == "category":
                data[column] = data[column].astype(object)
        for (hash_, seed), rows in data.groupby(["config_hash", "seed"], sort=False, observed=True):
            key = (renamed.get(str(hash_), str(hash_)), int(seed))
            frames[key] = rows.drop(columns=["config_hash", "seed"]).reset_index(drop=True)
    return frames


def _stamp(part_dir: Path) -> float:
    return (Path(part_dir) / PART_FILE).stat().st_mtime_ns


def part_table(part_dir: str, config_hash_: str, seed: int, table: str):
    """One archived run's table ``table`` (``None`` where the archive keeps none)."""
    return _batch_tables(str(part_dir), _stamp(Path(part_dir)), table).get((config_hash_, int(seed)))


def read_part(part_dir: Path) -> list[dict]:
    """A part's runs as records (as :func:`harness.results.records.read_records` gives them); their tables are read on
    demand through :func:`harness.results.records.run_table`."""
    return [dict(r) for r in _read_part(str(part_dir), _stamp(Path(part_dir)))]


@functools.lru_cache(maxsize=16)
def _read_part(part_dir: str, stamp: float) -> tuple[dict, ...]:
    import pyarrow.parquet as pq

    info = read_part_file(Path(part_dir))
    renamed = info.get("renamed") or {}
    records, runs_by_key = [], {}
    for batch in info["batches"]:
        runs = pq.read_table(Path(part_dir) / f"{batch['id']}.runs.parquet").to_pylist()
        for row in runs:
            row["arm"], row["config_hash"] = (renamed.get(row[k], row[k]) for k in ("arm", "config_hash"))
            arm = info["arms"][row["arm"]]
            metrics = {k[2:]: finite(v) for k, v in row.items() if k.startswith("m.") and not _absent(v, k, arm)}
            timings = {k[2:]: finite(v) for k, v in row.items() if k.startswith("t.") and not _absent(v, k, arm)}
            if batch.get("supplements"):  # metrics measured since: added, the archived ones kept
                held = runs_by_key.get((row["config_hash"], row["seed"]))
                if held is not None:
                    held["metrics"].update({k: v for k, v in metrics.items() if k not in held["metrics"]})
                    held["timings"].update({k: v for k, v in timings.items() if k not in held["timings"]})
                continue
            config = {**arm["config"], "seed": row["seed"]}
            records.append({
                "problem": info["fingerprint"]["problem"], "optimizer": arm["optimizer"], "seed": row["seed"],
                "status": "ok", "error": None, "metrics": metrics, "timings": timings,
                "declarations": info["declarations"], "config": config, "config_hash": row["config_hash"],
                "overrides": [*arm["overrides"], f"seed={row['seed']}"], "versions": json.loads(row["versions"]),
                "finished": row["finished"], "path": part_dir, "archive": info["name"],
            })
            runs_by_key[(row["config_hash"], row["seed"])] = records[-1]
    return tuple(records)


def finite(value):
    return None if value is None or (isinstance(value, float) and not math.isfinite(value)) else value


def _absent(value, column: str, arm: dict) -> bool:
    """A metric or timing the arm's runs never had (stored as NaN only to fill the column)."""
    block = "metrics" if column.startswith("m.") else "timings"
    return column[2:] not in arm.get(block, ()) and (value is None or value != value)


# --------------------------------------------------------------------------------------------- add
def _same_run(archived: dict, record: dict) -> str:
    """How ``record`` contradicts the archived run of the same config and seed ('' when it does not). A metric
    only one side has (one of them was recorded before the metric existed, such as the anytime quality) is no
    contradiction: the two are the same run (a rerun with more of them supplements the archived one)."""
    for name in sorted(set(archived["metrics"]) & set(record.get("metrics") or {})):
        a, b = finite(archived["metrics"].get(name)), finite((record.get("metrics") or {}).get(name))
        if a != b:
            return f"{name} = {b} here, {a} in the archive"
    return ""


def add(source: Path, archive: Path | None = None, part: str | None = None) -> list[tuple[str, int, int]]:
    """Add the ok records under ``source`` to the archive, one new batch per part; returns (part, runs added,
    runs already there, of those the runs supplemented: rerun with metrics measured since, which a supplement
    batch adds) per part. Nothing is written when any part refuses (:class:`ArchiveError`)."""
    import warnings

    archive = Path(archive or default_archive())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        records = [r for r in read_records(source) if r.get("status") == "ok"]
    if not records:
        raise ArchiveError(f"no ok record.json under {source}")
    grouped: dict[str, list[dict]] = {}
    for record in records:
        grouped.setdefault(part or part_name(record), []).append(record)
    with _locked(archive):
        plans = [_plan(archive, name, members) for name, members in sorted(grouped.items())]
        for plan in plans:
            _write(archive, plan)
    return [(plan["name"], len(plan["new"]), plan["held"], len(plan["supplements"])) for plan in plans]


def _plan(archive: Path, name: str, records: list[dict]) -> dict:
    """What adding ``records`` to part ``name`` writes, checked against what the part holds."""
    records = [_typed(record) for record in records]
    settings = _settings(records)
    print_ = fingerprint(records, settings)
    part_dir = archive / name
    info = read_part_file(part_dir) if (part_dir / PART_FILE).is_file() else None
    held: dict[tuple[str, int], dict] = {}
    if info is not None:
        old = info["fingerprint"]
        difference = differences(old, records, "in the new runs", f"in archive part {name}")
        if difference:
            raise ArchiveError(f"{name}: {difference}; a part holds one problem (raise the version, or name "
                               "another part with --part)")
        print_["varied"] = sorted(set(old["varied"]) | set(print_["varied"]))
        print_["config"] = {k: v for k, v in old["config"].items() if k not in print_["varied"]}
        held = {(r["config_hash"], int(r["seed"])): r for r in read_part(part_dir)}
    new, supplements, seen, lacking = [], [], set(), {}
    for record in sorted(records, key=lambda r: (r["config_hash"], int(r["seed"]))):
        key = (record["config_hash"], int(record["seed"]))
        if key in seen:
            continue
        seen.add(key)
        if key in held:
            contradiction = _same_run(held[key], record)
            if contradiction:
                raise ArchiveError(f"{name}: {record['optimizer']} seed {record['seed']} (config {record['config_hash']}, "
                                   f"{record.get('path')}) contradicts the archived run: {contradiction}")
            missing = _tables_lacking(part_dir, record)
            if set(record.get("metrics") or {}) - set(held[key]["metrics"]) or missing:
                supplements.append(record)  # the same run with metrics or tables measured since (the anytime quality)
                for table in missing:
                    lacking.setdefault(table, []).append(record)
            continue
        new.append(record)
    return {"name": name, "dir": part_dir, "info": info, "fingerprint": print_, "new": new,
            "supplements": supplements, "lacking": lacking, "held": len(seen) - len(new), "settings": settings}


def _typed(record: dict) -> dict:
    """``record`` with its config as jobs record it now (:func:`harness.config.schema.typed_config`: ``theta0=15``
    as ``15.0``) and its config hash to match; :class:`ArchiveError` when its config does not hash to its hash."""
    from harness.config.schema import typed_config

    if config_hash(record["config"]) != record["config_hash"]:
        raise ArchiveError(f"{record.get('path')}: its config does not hash to its config_hash")
    config = typed_config(record["config"])
    hash_ = config_hash(config)
    return record if hash_ == record["config_hash"] else {**record, "config": config, "config_hash": hash_}


def _tables_lacking(part_dir: Path, record: dict) -> list[str]:
    """The tables ``record`` has that its archived run in ``part_dir`` has not (archived before they existed)."""
    from harness.results.records import run_table

    return [table for table in archive_spec(record)
            if part_table(part_dir, record["config_hash"], record["seed"], table) is None
            and run_table(record, table) is not None]


def _write(archive: Path, plan: dict) -> None:
    if plan["new"]:
        _write_batch(plan, plan["new"])
    if plan["supplements"]:
        _write_batch(plan, plan["supplements"], supplement=True)


def _write_batch(plan: dict, new: list[dict], supplement: bool = False) -> None:
    """One batch of runs, or with ``supplement`` of archived runs' metrics measured since and of the run tables
    their archived recordings lack (:func:`_read_part` adds them to the runs; nothing archived is replaced)."""
    part_dir = plan["dir"]
    part_dir.mkdir(parents=True, exist_ok=True)
    info = plan["info"] = plan["info"] or {"format": FORMAT, "name": plan["name"], "arms": {}, "batches": []}
    kept = (info.get("declarations") or {}).get("archive") or {}
    batch = f"{len(info['batches']):04d}"
    spec = {}  # the tables any of the new runs declares (a run that scored no anytime call has no anytime table)
    for record in new:
        spec.update({table: columns for table, columns in archive_spec(record).items() if table not in spec})
    # a supplement writes a table only for the runs whose archived recording lacks it
    lacking = plan["lacking"] if supplement else {table: new for table in spec}
    tables = []
    _write_parquet(_runs_table(new), part_dir / f"{batch}.runs.parquet")
    for table, columns in spec.items():
        arrays = _run_table_arrays(lacking[table], table, columns) if lacking.get(table) else None
        if arrays is not None:
            _write_parquet(arrays, part_dir / f"{batch}.{table}.parquet")
            tables.append(table)
    for record in new:
        arm = info["arms"].setdefault(arm_id(record), {
            "optimizer": record["optimizer"],
            "config": {k: v for k, v in record["config"].items() if k != "seed"},
            "overrides": sorted(o for o in record.get("overrides") or [] if not o.startswith("seed=")),
            "metrics": [], "timings": [],
        })
        for block in ("metrics", "timings"):
            arm[block] = list(dict.fromkeys([*arm[block], *(record.get(block) or {})]))
    declarations = dict(new[-1].get("declarations") or {})
    declarations["archive"] = {**kept, **spec}
    info.update(fingerprint=plan["fingerprint"], declarations=declarations,
                settings=plan["settings"] or info.get("settings") or {})
    entry = {"id": batch, "runs": 0, "supplements": len(new)} if supplement else {"id": batch, "runs": len(new)}
    info["batches"].append({**entry, "tables": tables})
    atomic_write_text(part_dir / PART_FILE, json.dumps(info, indent=1, sort_keys=False) + "\n")


def _settings(records: list[dict]) -> dict:
    """The report settings of the sweep the records came from (its ``multirun.yaml``), if one is found."""
    from harness.results.records import sweep_settings

    for record in records:
        path = Path(record.get("path") or ".")
        for folder in (path.parent, path.parent.parent):
            found = sweep_settings(folder)
            if found:
                return found
    return {}


# --------------------------------------------------------------------------------------------- rehash
def rehash(part_dir: Path) -> int:
    """Give a part's runs the config, and so the config hash, that a job of the same overrides records now, where
    they differ (runs archived before an int given for a float parameter was recorded as that float:
    ``theta0=15`` as ``15.0``); returns how many runs were renamed. The batches are not rewritten (they stay
    append-only): ``part.json`` maps the hashes they were written with to the new ones (``renamed``, for runs and
    arms alike) and holds the arms' new configs. Idempotent; :class:`ArchiveError` when two archived runs would
    become one."""
    import pyarrow.parquet as pq

    from harness.config.schema import typed_config, typed_values

    part_dir = Path(part_dir)
    with _locked(part_dir.parent.parent):
        info = read_part_file(part_dir)
        was = info.get("renamed") or {}
        renamed = dict(was)
        arms, moved = {}, {}
        for arm_key, arm in info["arms"].items():
            config = typed_config(arm["config"])
            moved[arm_key] = config_hash(config)
            arms[moved[arm_key]] = {**arm, "config": config}
        if all(old == new for old, new in moved.items()):
            return 0
        count, seen = 0, {}
        for batch in info["batches"]:
            for row in pq.read_table(part_dir / f"{batch['id']}.runs.parquet",
                                     columns=["arm", "config_hash", "seed"]).to_pylist():
                arm_key = was.get(row["arm"], row["arm"])
                new_hash = config_hash({**arms[moved[arm_key]]["config"], "seed": row["seed"]})
                if not batch.get("supplements"):
                    if seen.setdefault((new_hash, row["seed"]), row["config_hash"]) != row["config_hash"]:
                        raise ArchiveError(f"{info['name']}: runs {seen[(new_hash, row['seed'])]} and "
                                           f"{row['config_hash']} of seed {row['seed']} would become one run")
                    count += new_hash != was.get(row["config_hash"], row["config_hash"])
                if moved[arm_key] != row["arm"]:
                    renamed[row["arm"]] = moved[arm_key]
                if new_hash != row["config_hash"]:
                    renamed[row["config_hash"]] = new_hash
        fingerprint_ = {**info["fingerprint"], "config": typed_values(info["fingerprint"]["config"])}
        info.update(arms=arms, fingerprint=fingerprint_, renamed=renamed)
        atomic_write_text(part_dir / PART_FILE, json.dumps(info, indent=1, sort_keys=False) + "\n")
    return count


# --------------------------------------------------------------------------------------------- list
def arm_label(record: dict, varied: list[str] | tuple = ()) -> str:
    """An archived arm's name: its optimizer and its overrides of the ``varied`` problem keys
    (``ncmogwo problem.theta0=15``)."""
    own = sorted(o for o in record.get("overrides") or [] if o.split("=", 1)[0] in {f"problem.{k}" for k in varied})
    return " ".join([record["optimizer"], *own])


def holdings(part_dir: Path) -> dict[str, tuple[list[int], float]]:
    """Per arm (its label: the optimizer and its own overrides), the seeds the part holds and the median CPU
    seconds of its runs (``timings.cpu_s``, NaN when none recorded it): what rerunning the arm would cost."""
    info = read_part_file(part_dir)
    seeds: dict[str, set[int]] = {}
    cpu: dict[str, list[float]] = {}
    for record in read_part(part_dir):
        label = arm_label(record, info["fingerprint"]["varied"])
        seeds.setdefault(label, set()).add(int(record["seed"]))
        cpu.setdefault(label, []).append((record.get("timings") or {}).get("cpu_s", np.nan))
    return {label: (sorted(s), float(np.nanmedian(cpu[label])) if np.isfinite(cpu[label]).any() else np.nan)
            for label, s in sorted(seeds.items())}


def seed_text(seeds: list[int]) -> str:
    """``[0, 1, 2, 5]`` -> ``4 (0-2, 5)``."""
    runs, start = [], None
    for i, seed in enumerate(seeds):
        if start is None:
            start = seed
        if i + 1 == len(seeds) or seeds[i + 1] != seed + 1:
            runs.append(f"{start}" if start == seed else f"{start}-{seed}")
            start = None
    return f"{len(seeds)} ({', '.join(runs)})" if seeds else "0"


def size_bytes(archive: Path) -> int:
    return sum(p.stat().st_size for p in Path(archive).rglob("*") if p.is_file() and p.name != ".lock")
