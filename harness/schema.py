"""Structured-config schemas: the top-level config, and schemas generated from each plugin's constructor.

A plugin's tunables are its constructor's annotated keyword arguments, so the schema of an ``optimizer``
or ``problem`` node is generated from its ``_target_``'s signature (one source of truth, nothing to
register for third-party plugins). Validating a node against it catches misspelled keys and wrong types
with OmegaConf's own messages, reported as ``optimizer.pop_size: ...``.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import json
import types
import typing
from dataclasses import dataclass, field
from typing import Any, Optional

from hydra.core.config_store import ConfigStore
from hydra.utils import get_object
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from harness.checks import ConfigError
from harness.stats import NEGLIGIBLE_A12


@dataclass
class ReportConfig:
    """How the end-of-sweep tables are made (see ``python -m harness.report --help``)."""

    by: list[str] = field(default_factory=lambda: ["problem", "optimizer"])
    metrics: Optional[list[str]] = None
    control: Optional[str] = None
    reference: Optional[str] = None
    negligible: float = NEGLIGIBLE_A12


#: marks a top-level field that changes how a job runs, not what it computes (left out of the config hash
#: and of the sweep's job directory names)
RUN_ONLY = {"run_only": True}


@dataclass
class HarnessConfig:
    """The top-level config (``conf/config.yaml``); ``problem`` and ``optimizer`` are validated per target."""

    problem: Any = None
    optimizer: Any = None
    seed: int = 0
    launch_dir: str = field(default=".", metadata=RUN_ONLY)
    resume: bool = field(default=True, metadata=RUN_ONLY)
    progress: bool = field(default=True, metadata=RUN_ONLY)
    plot: bool = field(default=True, metadata=RUN_ONLY)
    report: ReportConfig = field(default_factory=ReportConfig, metadata=RUN_ONLY)


def run_only_keys() -> list[str]:
    """The top-level keys marked :data:`RUN_ONLY`."""
    return [f.name for f in dataclasses.fields(HarnessConfig) if f.metadata.get("run_only")]


def override_dirname_exclusions() -> list[str]:
    """Override keys that do not name a sweep's job directory: the run-only keys (each report setting by its
    full key) and the launcher's parallelism."""
    keys = []
    for name in run_only_keys():
        kind = next(f.type for f in dataclasses.fields(HarnessConfig) if f.name == name)
        nested = kind if dataclasses.is_dataclass(kind) else globals().get(str(kind))
        keys += [f"{name}.{f.name}" for f in dataclasses.fields(nested)] if nested else [name]
    return keys + ["hydra.launcher.n_jobs"]


def register() -> None:
    """Store the top-level schema and the ``harness_exclude_keys`` resolver (idempotent); done on import."""
    ConfigStore.instance().store(name="harness_schema", node=HarnessConfig)
    if not OmegaConf.has_resolver("harness_exclude_keys"):
        OmegaConf.register_new_resolver("harness_exclude_keys", override_dirname_exclusions)


_SIMPLE = (int, float, bool, str)


def _omegaconf_type(annotation: Any) -> Any:
    """The annotation itself where OmegaConf can enforce it (``int``, ``float | None``, ``list[str]``...), else Any."""
    if annotation in _SIMPLE or annotation is Any:
        return annotation
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin in (typing.Union, types.UnionType):
        rest = [a for a in args if a is not type(None)]
        if len(rest) == 1 and len(args) == 2 and rest[0] in _SIMPLE:
            return typing.Optional[rest[0]]
        return Any
    if origin in (list, tuple) and len(args) >= 1 and args[0] in _SIMPLE:
        return list[args[0]]
    return Any


@functools.lru_cache(maxsize=None)
def schema_for(target: str) -> type | None:
    """A dataclass mirroring ``target``'s keyword arguments, or ``None`` if it takes ``**kwargs`` (built once
    per target and process: a sequential sweep validates every job against the same schemas)."""
    obj = get_object(target)
    signature = inspect.signature(obj)
    try:
        hints = typing.get_type_hints(obj.__init__ if inspect.isclass(obj) else obj)
    except Exception:  # unresolvable annotations: fall back to untyped fields
        hints = {}
    fields = []
    for name, param in signature.parameters.items():
        if param.kind is param.VAR_KEYWORD:
            return None
        if param.kind in (param.VAR_POSITIONAL, param.POSITIONAL_ONLY):
            continue
        kind = _omegaconf_type(hints.get(name, Any))
        default = param.default.item() if hasattr(param.default, "item") and not isinstance(param.default, (list, dict)) else param.default
        if default is inspect.Parameter.empty:
            fields.append((name, kind))
        elif isinstance(default, (list, dict)):
            fields.append((name, kind, field(default_factory=lambda d=default: type(d)(d))))
        else:  # numpy scalars as defaults become Python numbers, which OmegaConf accepts
            fields.append((name, kind, field(default=default)))
    fields.sort(key=lambda f: len(f) > 2)  # dataclasses need fields without defaults first
    return dataclasses.make_dataclass(f"{getattr(obj, '__name__', 'Target')}Schema", fields)


def validate_node(node: DictConfig, group: str) -> DictConfig:
    """Check a ``_target_`` node against its generated schema; raise :class:`ConfigError` naming the key."""
    if node is None or "_target_" not in node:
        raise ConfigError(group, "has no _target_ (which class to build?)")
    body = OmegaConf.to_container(node, resolve=True)
    target = body.pop("_target_")
    try:
        _check(group, target, json.dumps(body, sort_keys=True, default=repr))
    except _Invalid as err:
        raise ConfigError(*err.args) from None
    return node


class _Invalid(Exception):
    """A cached verdict: ``(key, message)`` of the :class:`ConfigError` to raise."""


@functools.lru_cache(maxsize=256)
def _check(group: str, target: str, body_json: str) -> None:
    """Validate a node's body (as JSON) against ``target``'s schema, once per distinct body and process: the
    jobs of a sweep over seeds share their optimizer and problem nodes."""
    try:
        schema = schema_for(target)
    except Exception as err:
        raise _Invalid(f"{group}._target_", f"cannot import {target!r}: {err}") from None
    if schema is None:
        return
    try:
        OmegaConf.merge(OmegaConf.structured(schema), json.loads(body_json))
    except OmegaConfBaseException as err:
        key = getattr(err, "full_key", None) or getattr(err, "key", None) or "?"
        message = str(getattr(err, "msg", err)).splitlines()[0]
        if "not in" in message:
            allowed = ", ".join(f.name for f in dataclasses.fields(schema))
            message = f"unknown key for {target} (valid keys: {allowed})"
        raise _Invalid(f"{group}.{key}", message) from None


register()
