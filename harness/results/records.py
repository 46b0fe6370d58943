"""The run record: what every job writes, how it is written (atomically) and read back (tolerantly).

A job's output directory holds ``record.json`` (the completion marker, written last) and, when the problem
produces them, ``trace.csv`` and further ``<name>.csv`` tables. Each file is written to a temporary name in
the same directory and moved into place, so a reader never sees half a file.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import platform
import subprocess
import tempfile
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

RECORD_NAME = "record.json"
REQUIRED_FIELDS = ("problem", "optimizer", "seed", "status", "metrics", "config")
#: top-level config keys a job's config leaves out while they hold this default value, so that the jobs of
#: configs written before the key existed keep their config hash (the archive pairs runs by it) and readers
#: see the default where a record has no such key (:func:`config_defaults`)
OMITTED_AT_DEFAULT: dict[str, Any] = {"warm_start": False}


def umask() -> int:
    """The process's file mode creation mask (read without changing it where Linux tells it)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)  # elsewhere: set and restore
    os.umask(mask)
    return mask


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` so that readers see either the old file or the whole new one, with the
    mode any new file gets (``0666`` less the umask: ``mkstemp`` alone would make it private, 0600)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~umask())
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_csv(path: Path, table: "pd.DataFrame") -> None:
    atomic_write_text(path, table.to_csv(index=False))


def _json_safe(value: Any) -> Any:
    """NaN and infinities become ``null`` (JSON has no such numbers); numpy scalars become Python numbers."""
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_record(output_dir: Path, record: dict) -> Path:
    path = Path(output_dir) / RECORD_NAME
    atomic_write_text(path, json.dumps(_json_safe(record), indent=2, sort_keys=False) + "\n")
    return path


def config_defaults(config: dict) -> dict:
    """``config`` with every :data:`OMITTED_AT_DEFAULT` key it leaves out set to its default (a new dict)."""
    return {**OMITTED_AT_DEFAULT, **config}


def config_hash(config: dict) -> str:
    """A stable hash of a resolved job config (what decides whether two jobs are the same)."""
    canonical = json.dumps(_json_safe(config), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canonical.encode()).hexdigest()[:16]


@functools.lru_cache(maxsize=1)
def versions() -> dict[str, str]:
    """Versions of Python, the numerical stack, Hydra, this package, and the git commit when available (read
    from the installed distributions, so that no package is imported for its version)."""
    from importlib.metadata import PackageNotFoundError, version

    import harness

    found = {"python": platform.python_version()}
    for name, dist in (("numpy", "numpy"), ("scipy", "scipy"), ("pymoo", "pymoo"), ("hydra", "hydra-core")):
        try:
            found[name] = version(dist)
        except PackageNotFoundError:
            found[name] = "unknown"
    found["harness"] = harness.__version__
    commit = _git_commit(Path(harness.__file__).resolve().parent.parent)
    if commit:
        found["git_commit"] = commit
    return found


def _git_commit(repo: Path) -> str | None:
    try:
        head = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True, text=True, timeout=5, check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{head}+dirty" if dirty else head


def read_record(path: Path) -> dict | None:
    """The record at ``path``, or ``None`` (with a warning) if it is unreadable or not a harness record."""
    try:
        record = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        warnings.warn(f"skipping unreadable record {path}: {err}", stacklevel=2)
        return None
    if not isinstance(record, dict) or any(key not in record for key in REQUIRED_FIELDS):
        warnings.warn(f"skipping {path}: not a harness record (needs {', '.join(REQUIRED_FIELDS)})", stacklevel=2)
        return None
    record["path"] = str(Path(path).parent)
    return record


def run_table(record: dict, name: str, columns=None) -> "pd.DataFrame | None":
    """A run's table ``name`` (``trace`` or one of the problem's named tables), with only ``columns`` where
    given: from the archive for an archived run (:mod:`harness.results.archive`), else ``<name>.csv`` beside its record;
    ``None`` when the run has none, it is empty or unreadable."""
    import pandas as pd

    if record.get("archive"):
        from harness.results.archive import part_table

        table = part_table(record["path"], record["config_hash"], record["seed"], name)
        if table is not None and columns is not None:
            table = table[[c for c in table.columns if c in columns]]
    else:
        try:
            table = pd.read_csv(Path(record.get("path", ".")) / f"{name}.csv",
                                usecols=(lambda c: c in columns) if columns is not None else None)
        except (OSError, ValueError, pd.errors.ParserError):
            return None
    return table if table is not None and len(table) else None


def warnings_as_lines(function, *args, stream=None, **kwargs):
    """``function(*args, **kwargs)``, each warning it raises printed as one ``warning: ...`` line (to stderr),
    not as Python's warning text with its source line."""
    import sys

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            return function(*args, **kwargs)
        finally:
            for warning in caught:
                print(f"warning: {warning.message}", file=stream or sys.stderr, flush=True)


def read_records(root: Path) -> list[dict]:
    """Every readable record under ``root`` (a run directory, a sweep, or a whole results tree)."""
    root = Path(root)
    paths = [root] if root.is_file() else sorted(root.rglob(RECORD_NAME))
    return share_declarations([record for record in map(read_record, paths) if record is not None])


def share_declarations(records: list[dict]) -> list[dict]:
    """``records`` with equal ``declarations`` made one shared dict (in place): a sweep's records all carry their
    problem's declarations, most of each record's size, so a folder holds them once in memory and
    :func:`declared` merges each distinct one once."""
    distinct: list[dict] = []  # a folder holds a few problems' declarations at most: compared, not hashed
    for record in records:
        own = record.get("declarations")
        if isinstance(own, dict):
            same = next((d for d in distinct if d == own), None)
            if same is None:
                distinct.append(own)
            else:
                record["declarations"] = same
    return records


def flatten(config: dict, prefix: str = "") -> dict[str, Any]:
    """``{"problem": {"theta0": 30}}`` -> ``{"problem.theta0": 30}``."""
    flat: dict[str, Any] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, f"{name}."))
        else:
            flat[name] = value
    return flat


def records_table(records: list[dict]) -> "pd.DataFrame":
    """One row per record: ``problem, optimizer, seed, status, error, path, config_hash``, every config key flattened
    (``problem.theta0``), and every metric and timing under its own name."""
    import pandas as pd

    rows = []
    for record in records:
        row = {key: value for key, value in flatten(record.get("config") or {}).items() if not key.endswith("_target_")}
        row.update(
            problem=record["problem"], optimizer=record["optimizer"], seed=record["seed"], status=record["status"],
            error=record.get("error"), path=record.get("path"), config_hash=record.get("config_hash"),
        )
        for name, value in {**(record.get("timings") or {}), **(record.get("metrics") or {})}.items():
            row[name] = float("nan") if value is None else value
        rows.append(row)
    return pd.DataFrame(rows)


def declared(records: list[dict], what: str) -> dict[str, Any]:
    """One kind of the problems' declarations (``metrics``, ``figures``, ``references``, ``study``) over
    ``records``, merged in record order (a later record's entry replaces an earlier one of the same name)."""
    # each distinct declarations dict once (shared ones: :func:`share_declarations`), at its last record's place
    distinct: dict[int, dict] = {}
    for record in reversed(records):
        own = record.get("declarations") or {}
        distinct.setdefault(id(own), own)
    merged: dict[str, Any] = {}
    for own in reversed(list(distinct.values())):
        entry = own.get(what)
        if isinstance(entry, dict):
            merged.update(entry)
    return merged


def headline_names(declared_metrics: dict[str, dict], present: list[str]) -> list[str]:
    """The headline metrics among ``present`` (metric names, in order): those the problem declares headline,
    else, for a problem that declares none of its own, every metric it reports; then the framework's headline
    counts (``evals_per_call``), which alone would hide the problem's results."""
    from harness.api import FRAMEWORK_METRICS

    own = [n for n, i in declared_metrics.items() if i.get("headline") and n in present and n not in FRAMEWORK_METRICS]
    if not own:
        own = [n for n in present if n not in FRAMEWORK_METRICS]
    framework = [n for n, i in declared_metrics.items() if i.get("headline") and n in FRAMEWORK_METRICS and n in present]
    return own + framework


def timing_names(records: list[dict]) -> list[str]:
    """Every timing some record carries, in first-seen order."""
    return list(dict.fromkeys(name for record in records for name in (record.get("timings") or {})))


# ------------------------------------------------------------------------------------------ sweep settings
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
    from harness.config.schema import run_only_keys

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
