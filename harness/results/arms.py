"""Arms: the groups of runs a comparison is made between, how they are found, named and ordered.

One definition for the tables (:mod:`harness.report`), the figures (:mod:`harness.report.draw`) and any study's
claims: an arm is the set of ``ok`` records that share the values of some config keys (``optimizer``,
``problem.theta0``, ...), its runs told apart by seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from harness.results.records import config_defaults, flatten

#: config keys that never tell arms apart
NOT_ARM_KEYS = ("seed",)
#: keys whose value is shown bare in a label (``ncmogwo``, not ``optimizer=ncmogwo``)
BARE_KEYS = ("problem", "optimizer")


@dataclass
class Arm:
    """The ``ok`` records (in seed order) with the values ``values`` of the keys ``keys``."""

    keys: tuple[str, ...]
    values: tuple
    records: list[dict] = field(default_factory=list)
    #: positions of the records in the list they were grouped from
    indices: list[int] = field(default_factory=list)

    @property
    def label(self) -> str:
        return arm_label(self.keys, self.values)

    @property
    def seeds(self) -> list:
        return [record.get("seed") for record in self.records]


def value_text(value: Any) -> str:
    """A config value as text: ``15.0`` -> ``15``, ``0.1`` -> ``0.1``, ``None`` -> ``None``."""
    if isinstance(value, float) and math.isfinite(value):
        return f"{value:.0f}" if value.is_integer() else f"{value:g}"
    return str(value)


def same_value(value: Any, text: Any) -> bool:
    """Whether ``value`` (``0.1``, ``"ncmogwo"``) is the one named by ``text`` (``"0.10"``, ``"NCMOGWO"``):
    numerically when both read as numbers, else as case-insensitive strings."""
    try:
        return math.isclose(float(value), float(text), rel_tol=1e-9, abs_tol=1e-12)
    except (TypeError, ValueError):
        return str(value).strip().lower() == str(text).strip().lower()


def arm_label(keys: tuple[str, ...] | list[str], values: tuple) -> str:
    """``optimizer`` -> ``ncmogwo``; ``problem.theta0`` -> ``theta0=15``; several keys joined by ``, ``."""
    parts = [
        value_text(value) if key in BARE_KEYS else f"{key.rsplit('.', 1)[-1]}={value_text(value)}"
        for key, value in zip(keys, values)
    ]
    return ", ".join(parts) if parts else "all runs"


def config_row(record: dict) -> dict:
    """A record's flattened config (``problem.theta0``, no ``_target_``) with its problem, optimizer and seed;
    a key a job's config leaves out at its default (``warm_start``) reads as that default."""
    config = config_defaults(record.get("config") or {})
    row = {k: v for k, v in flatten(config).items() if not k.endswith("_target_")}
    row.update(problem=record.get("problem"), optimizer=record.get("optimizer"), seed=record.get("seed"))
    return row


def follows_seed(rows: list[dict], key: str) -> bool:
    """Whether ``key`` is the seed under another name in every row (``optimizer.seed: ${seed}``)."""
    return all(value_text(row.get(key)) == value_text(row.get("seed")) for row in rows)


def varying_keys(rows: list[dict], preferred: list[str] | tuple = ()) -> list[str]:
    """The config keys that tell the rows apart, apart from the seed: each key in turn (``preferred`` first,
    then problem and optimizer, then the rest by name) is taken when it splits the rows further, so a key that
    only follows another (an optimizer's own parameters follow ``optimizer``, ``${seed}`` follows the seed)
    is left out."""
    names = sorted({key for row in rows for key in row})
    candidates = list(dict.fromkeys([*preferred, *BARE_KEYS, *names]))
    chosen: list[str] = []
    count = 1
    for key in candidates:
        if key in NOT_ARM_KEYS or not any(key in row for row in rows) or follows_seed(rows, key):
            continue
        n = len({tuple(value_text(row.get(k)) for k in [*chosen, key]) for row in rows})
        if n > count:
            chosen.append(key)
            count = n
    return chosen


def clashing_keys(records: list[dict], by: list[str]) -> list[str]:
    """Config keys, beyond ``by``, in which the ``ok`` records of one arm differ (a folder reused with a
    changed override): grouping by ``by`` alone would pool different configs into one arm."""
    rows: dict[tuple, list[dict]] = {}
    for record in records:
        if record.get("status") == "ok":
            row = config_row(record)
            rows.setdefault(tuple(value_text(row.get(k)) for k in by), []).append(row)
    extra: list[str] = []
    for members in rows.values():
        extra += [key for key in varying_keys(members, [*by, *extra]) if key not in by and key not in extra]
    return extra


def group_records(
    records: list[dict], by: list[str] | None = None, preferred: list[str] | tuple = (), order: dict | None = None
) -> list[Arm]:
    """The ``ok`` records grouped into arms by the keys ``by`` (default: :func:`varying_keys` with
    ``preferred`` first), runs in seed order. Arms are ordered key by key: numerically where a key's values
    are numbers, else as ``order[key]`` lists them (a sweep's listed values), else by name.

    Raises ``KeyError`` naming a ``by`` key that no record has.
    """
    ok = [(i, r) for i, r in enumerate(records) if r.get("status") == "ok"]
    rows = [config_row(r) for _, r in ok]
    if by is None:
        keys = varying_keys(rows, preferred)
    else:
        known = {k for row in rows for k in row}
        missing = [k for k in by if k not in known]
        if missing and rows:
            raise KeyError(f"{', '.join(missing)}: no such key in the records (known: {', '.join(sorted(known))})")
        keys = list(by)
    arms: dict[tuple, Arm] = {}
    for (index, record), row in zip(ok, rows):
        raw = tuple(row.get(k) for k in keys)
        arm = arms.setdefault(tuple(map(value_text, raw)), Arm(tuple(keys), raw))
        arm.records.append(record)
        arm.indices.append(index)
    ranked = list(arms.values())
    for position in reversed(range(len(keys))):
        rank = _rank(keys[position], [arm.values[position] for arm in ranked], order or {})
        ranked.sort(key=lambda arm: rank(arm.values[position]))
    for arm in ranked:
        pairs = sorted(zip(arm.records, arm.indices), key=lambda pair: _seed_order(pair[0]))
        arm.records, arm.indices = [p[0] for p in pairs], [p[1] for p in pairs]
    return ranked


def _rank(key: str, values: list, order: dict):
    listed = [str(v).strip().lower() for v in order.get(key, [])]
    try:
        [float(v) for v in values]
        numeric = True
    except (TypeError, ValueError):
        numeric = False

    def rank(value):
        if numeric:
            return (0, float(value), "")
        text = value_text(value).lower()
        return (1, listed.index(text) if text in listed else len(listed), text)

    return rank


def _seed_order(record: dict):
    seed = record.get("seed")
    return (0, seed, "") if isinstance(seed, (int, float)) else (1, 0, str(seed))
