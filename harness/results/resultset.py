"""Where records come from: a results folder (a run, a sweep, a whole tree) or a part of the archive of published
runs (:mod:`harness.results.archive`), read the same way by the report, the figures and a problem's study.

``load(SOURCE)`` takes a folder, ``archive:PART`` or a bare part name (``default/table5``, as
``python -m harness.archive list`` prints it) when no folder of that name exists. ``against`` joins a folder's
new arm with an archived part, seed by seed, after checking that both ran the same problem.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

from harness.results.archive import ArchiveError, arm_label, differences, find_part, read_part, read_part_file
from harness.results.records import read_records

ARCHIVE_PREFIX = "archive:"


@dataclass
class Results:
    """The records of one source, its report settings (``by``, ``metrics``, ``control``, ``reference``,
    ``order``: :func:`harness.results.records.sweep_settings`), a name for titles, and where the source is."""

    records: list[dict]
    settings: dict
    name: str
    path: Path
    part: bool = False
    notes: list[str] = field(default_factory=list)


def is_source(text: str | Path, archive: Path | None = None) -> bool:
    """Whether ``text`` names a folder or an archive part."""
    try:
        load_path(text, archive)
    except ArchiveError:
        return False
    return True


def load_path(text: str | Path, archive: Path | None = None) -> tuple[Path, bool]:
    """``(folder, is an archive part)`` for a source; :class:`ArchiveError` when it names neither."""
    text = str(text)
    if text.startswith(ARCHIVE_PREFIX):
        return find_part(text[len(ARCHIVE_PREFIX):], archive), True
    if Path(text).exists():
        return Path(text), False
    try:
        return find_part(text, archive), True
    except ArchiveError as err:
        raise ArchiveError(f"{text}: no such folder, and {err}") from None


def load(source: str | Path, archive: Path | None = None, quiet: bool = False) -> Results:
    """The records and settings of a folder or an archive part (unreadable records skipped with a warning,
    or silently with ``quiet``)."""
    from harness.results.records import sweep_settings

    path, part = load_path(source, archive)
    if part:
        info = read_part_file(path)
        return Results(read_part(path), dict(info.get("settings") or {}), info["name"], path, part=True)
    with warnings.catch_warnings():
        if quiet:
            warnings.simplefilter("ignore")
        records = read_records(path)
    return Results(records, sweep_settings(path), path.resolve().name, path)


def archive_hint(records: list[dict], folder: Path, archive: Path | None = None) -> str | None:
    """A line pointing at the ``--against`` comparison, when the archive holds a part of the problem these
    records ran with arms they do not have; ``None`` otherwise."""
    from harness.results.archive import part_name

    ok = [r for r in records if r.get("status") == "ok"]
    if not ok:
        return None
    name = part_name(ok[0])
    try:
        info = read_part_file(find_part(name, archive))
    except (ArchiveError, OSError, ValueError):
        return None
    if differences(info["fingerprint"], ok):
        return None
    mine = {r["optimizer"] for r in ok}
    others = sorted({arm["optimizer"] for arm in info["arms"].values()} - mine)
    if not others:
        return None
    return (f"the archive holds {name} with {', '.join(others)}: compare with "
            f"python -m harness.report {folder} --against {name}")


def against(results: Results, part: str, archive: Path | None = None, all_seeds: bool = False) -> Results:
    """``results`` joined with the archived part ``part``: the archived runs at the seeds ``results`` holds
    (every archived seed with ``all_seeds``), less any run ``results`` has itself (same config and seed); the
    part's report settings where ``results`` has none. :class:`ArchiveError` naming the first difference when
    ``results`` ran another problem (name, version or config) than the part."""
    path = find_part(part, archive)
    info = read_part_file(path)
    ok = [r for r in results.records if r.get("status") == "ok"]
    if not ok:
        raise ArchiveError(f"{results.path}: no ok record to compare with archive part {info['name']}")
    difference = differences(info["fingerprint"], ok, f"in {results.path}", f"in archive part {info['name']}")
    if difference:
        raise ArchiveError(f"cannot compare with archive part {info['name']}: {difference}")
    seeds = {r["seed"] for r in ok}
    # the runs of DIR by seed, their configs compared by value, not hash: a record written before an int given for
    # a float parameter was recorded as the float (harness.config.schema.typed_values) is the same run
    own: dict[int, list[dict]] = {}
    for record in ok:
        own.setdefault(record["seed"], []).append(record["config"])
    archived = [r for r in read_part(path)
                if (all_seeds or r["seed"] in seeds) and r["config"] not in own.get(r["seed"], [])]
    arms = len({arm_label(r, info["fingerprint"]["varied"]) for r in archived})
    shown = "every archived seed" if all_seeds else f"the {len(seeds)} seed(s) of {results.path}"
    note = f"joined archive part {info['name']}: {len(archived)} run(s) of {arms} arm(s) at {shown}"
    settings = {**(info.get("settings") or {}), **{k: v for k, v in results.settings.items() if v}}
    return Results(archived + results.records, settings, f"{results.name} against {info['name']}", results.path,
                   notes=[*results.notes, note])
