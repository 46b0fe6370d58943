"""Structured-config schemas: the top-level config, and schemas generated from each plugin's constructor.

A plugin's tunables are its constructor's annotated keyword arguments, so the schema of an ``optimizer``
or ``problem`` node is generated from its ``_target_``'s signature (one source of truth, nothing to
register for third-party plugins). Validating a node against it catches misspelled keys and wrong types
with OmegaConf's own messages, reported as ``optimizer.pop_size: ...``.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import inspect
import json
import math
import types
import typing
from dataclasses import dataclass, field
from typing import Any, Optional

from hydra.core.config_store import ConfigStore
from hydra.utils import get_object
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from harness.checks import ConfigError
from harness.indicators.stats import NEGLIGIBLE_A12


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
    #: hand each optimizer call of a run what the previous call returned (harness.running.measure.MeasuredOptimizer);
    #: left out of the job's config while false (harness.results.records.OMITTED_AT_DEFAULT)
    warm_start: bool = False
    launch_dir: str = field(default=".", metadata=RUN_ONLY)
    resume: bool = field(default=True, metadata=RUN_ONLY)
    sweep_id: str = field(default="", metadata=RUN_ONLY)
    progress: bool = field(default=True, metadata=RUN_ONLY)
    plot: bool = field(default=True, metadata=RUN_ONLY)
    anytime: bool = field(default=True, metadata=RUN_ONLY)
    report: ReportConfig = field(default_factory=ReportConfig, metadata=RUN_ONLY)


@dataclass
class HarnessSweeperConf:
    """``hydra/sweeper=harness`` (the default, :mod:`harness.running.sweeper`): the basic sweeper's settings."""

    _target_: str = "hydra_plugins.harness_sweeper.HarnessSweeper"
    max_batch_size: Optional[int] = None
    params: Optional[dict[str, str]] = None


@dataclass
class HarnessLauncherConf:
    """``hydra/launcher=harness`` (the default, :mod:`harness.running.sweeper`): the jobs in this process, in turn."""

    _target_: str = "hydra_plugins.harness_sweeper.HarnessLauncher"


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
    """Store the top-level schema, the harness's sweeper (``hydra/sweeper=harness``) and the
    ``harness_exclude_keys`` resolver (idempotent); done on import."""
    store = ConfigStore.instance()
    store.store(name="harness_schema", node=HarnessConfig)
    store.store(group="hydra/sweeper", name="harness", node=HarnessSweeperConf, provider="harness")
    store.store(group="hydra/launcher", name="harness", node=HarnessLauncherConf, provider="harness")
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


#: set on a schema whose target also takes ``**kwargs``: its named keys are checked, other keys pass through
OPEN = "__harness_open__"


@functools.lru_cache(maxsize=None)
def schema_for(target: str) -> type:
    """A dataclass mirroring ``target``'s keyword arguments (built once per target and process: a sequential
    sweep validates every job against the same schemas). When the target also takes ``**kwargs`` the schema
    is marked :data:`OPEN`: its named arguments are checked, other keys are left to the target (which should
    check them itself, as an adapter to another library's classes can against their signatures)."""
    obj = get_object(target)
    signature = inspect.signature(obj)
    try:
        hints = typing.get_type_hints(obj.__init__ if inspect.isclass(obj) else obj)
    except Exception:  # unresolvable annotations: fall back to untyped fields
        hints = {}
    fields = []
    open_keys = False
    for name, param in signature.parameters.items():
        if param.kind is param.VAR_KEYWORD:
            open_keys = True
            continue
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
    schema = dataclasses.make_dataclass(f"{getattr(obj, '__name__', 'Target')}Schema", fields)
    setattr(schema, OPEN, open_keys)
    return schema


def typed_values(node: dict) -> dict:
    """A ``_target_`` node (a plain dict) with every int given for a ``float`` parameter (or a ``float | None``,
    or the items of a ``list[float]``) as that float: ``theta0=15`` and ``theta0=15.0`` are one job, so their
    records carry one config and one config hash. Nothing else is changed: a value of the wrong kind is left for
    :func:`validate_node` to name, and a node whose target cannot be imported is returned as it is."""
    try:
        floats = _float_parameters(node["_target_"])
    except Exception:  # noqa: BLE001 - the validation says why the target cannot be built
        return node
    return {key: _as_float(value) if key in floats else value for key, value in node.items()}


@functools.lru_cache(maxsize=None)
def _float_parameters(target: str) -> frozenset[str]:
    """The parameters of ``target`` annotated ``float``, ``float | None`` or ``list[float]`` (once per target:
    every job's config is typed, twice when it resumes)."""
    kinds = (float, Optional[float], list[float])
    return frozenset(f.name for f in dataclasses.fields(schema_for(target)) if f.type in kinds)


def typed_config(config: dict) -> dict:
    """A job's config with :func:`typed_values` applied to each of its ``_target_`` nodes (a new dict)."""
    return {key: typed_values(node) if isinstance(node, dict) and "_target_" in node else node
            for key, node in config.items()}


def _as_float(value: Any) -> Any:
    if isinstance(value, list):
        return [_as_float(item) for item in value]
    return float(value) if isinstance(value, int) and not isinstance(value, bool) else value


def _non_finite(value: Any, key: str = "") -> tuple[str, float] | None:
    """The first ``(key, value)`` under ``value`` that is a non-finite float (``nan``, ``inf``), if any."""
    if isinstance(value, float) and not math.isfinite(value):
        return key, value
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for name, item in items:
        found = _non_finite(item, f"{key}.{name}" if isinstance(name, str) else f"{key}[{name}]")
        if found:
            return found
    return None


def unknown_key_message(key: str, valid: list[str], owner: str) -> str:
    """``unknown key 'pop_sise' for optimizer ncmogwo; did you mean 'pop_size'? valid keys: ...``."""
    close = difflib.get_close_matches(key, valid, n=1)
    hint = f"; did you mean '{close[0]}'?" if close else ";"
    return f"unknown key '{key}' for {owner}{hint} valid keys: {', '.join(valid)}"


def plugin_keys(node: DictConfig) -> list[str] | None:
    """The keys a ``_target_`` node may have (its target's keyword arguments); ``None`` for ``**kwargs``."""
    schema = schema_for(node._target_)
    return None if getattr(schema, OPEN) else [f.name for f in dataclasses.fields(schema)]


def _open_keys(target: str, schema: type, body: dict, group: str) -> list[str] | None:
    """Every key an open target (one taking ``**kwargs``) accepts for this config, or ``None`` when the target
    is not open or the config has only named keys. The target says which through a ``config_keys(config) ->
    list[str]`` class method, if it has one (checked here, before any job runs); without it the other keys
    pass, for the target to check itself."""
    if not getattr(schema, OPEN):
        return None
    named = [f.name for f in dataclasses.fields(schema)]
    if all(key in named for key in body):
        return None  # nothing to ask the target about (and nothing it needs to import)
    declared = getattr(get_object(target), "config_keys", None)
    if not callable(declared):
        return named + [key for key in body if key not in named]
    try:
        return list(declared(body))
    except ConfigError as err:  # a named value that decides the others is wrong itself (an unknown algorithm)
        raise ConfigError(f"{group}.{err.key}", err.message) from None


def validate_node(node: DictConfig, group: str, name: str | None = None) -> DictConfig:
    """Check a ``_target_`` node against its generated schema; raise :class:`ConfigError` naming the key.

    Every value must be finite (no plugin parameter means ``nan`` or ``inf``); ``name`` is the group's
    option (``ncmogwo``), for the messages.
    """
    if node is None or "_target_" not in node:
        raise ConfigError(group, "has no _target_ (which class to build?)")
    body = OmegaConf.to_container(node, resolve=True)
    target = body.pop("_target_")
    try:
        _check(group, name, target, json.dumps(body, default=repr))
    except _Invalid as err:
        raise ConfigError(*err.args) from None
    return node


class _Invalid(Exception):
    """A verdict of :func:`_check`: ``(key, message)`` of the :class:`ConfigError` to raise."""


@functools.lru_cache(maxsize=256)
def _check(group: str, name: str | None, target: str, body_json: str) -> None:
    """Validate a node's body (as JSON) against ``target``'s schema, once per distinct body and process: the
    jobs of a sweep over seeds share their optimizer and problem nodes (a failed check is not kept)."""
    try:
        schema = schema_for(target)
    except Exception as err:
        raise _Invalid(f"{group}._target_", f"cannot import {target!r}: {err}") from None
    body = json.loads(body_json)
    bad = _non_finite(body)
    if bad:
        raise _Invalid(f"{group}{bad[0]}", f"must be a finite number, got {bad[1]}")
    named = [f.name for f in dataclasses.fields(schema)]
    valid = _open_keys(target, schema, body, group) or named
    unknown = [key for key in body if key not in valid]
    if unknown:
        owner = f"{group} {name}" if name else f"{group} {target}"
        raise _Invalid(f"{group}.{unknown[0]}", unknown_key_message(unknown[0], valid, owner))
    body = {key: value for key, value in body.items() if key in named}  # the schema types the named ones
    try:
        OmegaConf.merge(OmegaConf.structured(schema), body)
    except OmegaConfBaseException as err:
        key = getattr(err, "full_key", None) or getattr(err, "key", None) or "?"
        message = str(getattr(err, "msg", err)).splitlines()[0]
        raise _Invalid(f"{group}.{key}", message) from None


def validate_top(cfg: DictConfig) -> None:
    """The framework's own values: ``seed`` a non-negative integer (it seeds ``numpy.random.SeedSequence``)."""
    seed = cfg.get("seed")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError("seed", f"must be a non-negative integer, got {seed!r}")


register()
