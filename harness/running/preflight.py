"""Checking a command line's config before anything is written: ``python -m harness`` composes a single run's job,
or a multirun's fixed overrides (its jobs are checked by the harness's sweeper, :mod:`harness.running.sweeper`, with
the functions here), and checks each value as the job would, so that a misspelled key, a wrong type or an
impossible value fails with one line naming it and no run or sweep folder is made. Hydra's own errors are
turned into one line too (``seed: Value 'abc' could not be converted to Integer``, ``Could not find
'optimizer/nope'; available options in 'optimizer': ...``).
"""

from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass, field

from harness.checks import ConfigError
from harness.config import compose, is_sweep, job_key, sweep_jobs
from harness.config.schema import HarnessConfig, unknown_key_message, validate_node

#: config groups whose nodes are plugins validated against their constructor (``optimizer.pop_size``)
PLUGIN_GROUPS = ("problem", "optimizer")
HARNESS_SWEEPER = "hydra_plugins.harness_sweeper.HarnessSweeper"
BASIC_SWEEPER = "hydra._internal.core_plugins.basic_sweeper.BasicSweeper"  # a config value, not an import
RAY_LAUNCHER = "hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher"
#: what hydra-ray-launcher sets when the config does not (kept, so that ray.init is called as it would call it)
RAY_OBJECT_STORE_DEFAULT = 78643200
#: seconds to wait for a Ray head to accept a connection (ray.init itself retries for minutes)
RAY_CONNECT_TIMEOUT = 5.0


@dataclass
class Command:
    """What ``python -m harness`` was asked to run: overrides, multirun or not, extra config folders."""

    overrides: list[str]
    multirun: bool = False
    config_dirs: list[str] = field(default_factory=list)
    config_name: str = "config"


class CommandError(ValueError):
    """A command line Hydra cannot compose; ``str()`` is one line naming the key or option."""


def top_level_keys() -> list[str]:
    return [f.name for f in dataclasses.fields(HarnessConfig)]


def schema_keys(path: str) -> list[str] | None:
    """The keys the top-level schema allows under ``path`` (``""``, ``"report"``), or ``None`` if it is no
    dataclass node of the schema."""
    node = HarnessConfig
    for name in filter(None, path.split(".")):
        node = typing.get_type_hints(node).get(name)
        if not dataclasses.is_dataclass(node):
            return None
    return [f.name for f in dataclasses.fields(node)]


def _schema_nodes() -> list[str]:
    """The top-level keys whose values are dataclass nodes of the schema (``report``)."""
    return [name for name, kind in typing.get_type_hints(HarnessConfig).items() if dataclasses.is_dataclass(kind)]


def one_line(err: BaseException) -> str:
    """A Hydra or OmegaConf composition error as one line naming the key or the option."""
    cause = err.__cause__
    full_key = getattr(cause, "full_key", None)
    if full_key:
        message = str(getattr(cause, "msg", cause)).splitlines()[0].replace(" of type 'str'", "")
        return f"{full_key}: {message}"
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    if "Available options" in str(err):  # a missing group option: name it and list the options, in one line
        head, options = lines[0], []
        for line in lines[1:]:
            if line.startswith("Config search path"):
                break
            if not line.startswith("Available options"):
                options.append(line)
        group = lines[1].split("'")[1] if len(lines) > 1 and "'" in lines[1] else "the group"
        return f"{head}; available options in '{group}': {', '.join(options)}"
    return lines[0] if lines else type(err).__name__


def _unknown_override(err: BaseException) -> str | None:
    """The key of ``Could not override 'KEY'`` (a key the config does not have), if that is the error."""
    cause = err.__cause__
    text = str(getattr(cause, "msg", "")) if cause is not None else ""
    if str(err).startswith("Could not override") and ("not in struct" in text or "not in '" in text):
        return getattr(cause, "full_key", None)
    return None


def compose_job(command, overrides: list[str]):
    """The job config of ``overrides`` with its hydra node, composed for ``command`` (a :class:`Command`:
    Hydra's compose API; or a function of the overrides: the sweeper's Hydra config loader);
    :class:`ConfigError` (one line) when it cannot be composed. A plugin key its YAML does not set is tried
    with ``+``, so that the plugin's schema names a misspelled key and its valid keys either way (and a valid
    one is named with the ``+`` it needs)."""
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    try:
        if callable(command):
            return command(overrides)
        return compose(overrides, command.config_dirs, config_name=command.config_name, with_hydra=True)
    except (HydraException, OmegaConfBaseException) as err:
        key = _unknown_override(err)
        group = (key or "").split(".")[0]
        if group in PLUGIN_GROUPS:
            override = next(o for o in overrides if o.split("=", 1)[0] == key)
            appended = compose_job(command, [f"+{o}" if o == override else o for o in overrides])
            validate_node(appended[group], group, appended.hydra.runtime.choices.get(group))  # names a misspelling
            raise ConfigError(key, f"a key of {group} {appended.hydra.runtime.choices.get(group)} that its config "
                                   f"file does not set: add it with +{override}") from None
        parent, _, name = (key or "").rpartition(".")
        valid = schema_keys(parent) if key else None
        if valid is not None:
            owner = f"'{parent}'" if parent else "the harness config"
            raise ConfigError(key, unknown_key_message(name, valid, owner)) from None
        raise CommandError(one_line(err)) from None


def check_config(cfg, optimizer_object=None):
    """Every value of one composed job (see :func:`harness.running.runner.check_job`), unknown top-level keys too;
    returns the problem and the optimizer it built (``optimizer_object``, a Python caller's optimizer, in
    place of the config's)."""
    from harness.running.runner import build, check_job

    unknown = [key for key in cfg if key not in top_level_keys() and key != "hydra"]
    if unknown:
        raise ConfigError(unknown[0], unknown_key_message(unknown[0], top_level_keys(), "the harness config"))
    for group in _schema_nodes():  # a key added with + to a schema node
        extra = [key for key in cfg.get(group) or {} if key not in schema_keys(group)]
        if extra:
            message = unknown_key_message(extra[0], schema_keys(group), f"'{group}'")
            raise ConfigError(f"{group}.{extra[0]}", message)
    choices = cfg.hydra.runtime.choices
    if optimizer_object is not None:
        from harness.config.schema import validate_top

        validate_top(cfg)
        return build(cfg.problem, "problem", choices.get("problem")), optimizer_object
    return check_job(cfg, choices.get("problem"), choices.get("optimizer"))


def connect_ray(launcher) -> None:
    """Connect to the Ray cluster the launcher config names, as hydra-ray-launcher would (which then finds Ray
    running and uses it), or raise :class:`CommandError` saying in one line why not: nothing answers at the
    address, or the cluster refuses this client (token authentication)."""
    import socket

    from omegaconf import OmegaConf

    init = OmegaConf.to_container(launcher.ray.init, resolve=True) or {}
    address = init.get("address")
    if address and address != "auto":
        host, _, port = str(address).removeprefix("ray://").rpartition(":")
        try:
            socket.create_connection((host, int(port)), timeout=RAY_CONNECT_TIMEOUT).close()
        except (OSError, ValueError) as err:
            raise CommandError(
                f"no Ray cluster answers at {address} ({getattr(err, 'strerror', None) or err}): start one with "
                "`ray start --head --node-ip-address=127.0.0.1 --port=6390` (README, Parallel and cluster runs) or "
                "set hydra.launcher.ray.init.address=HOST:PORT"
            ) from None
    import ray

    init.setdefault("object_store_memory", RAY_OBJECT_STORE_DEFAULT)
    try:
        ray.init(**init)
    except Exception as err:  # noqa: BLE001 - Ray's errors have no common base: each is one line here
        if type(err).__name__ == "AuthenticationError":
            raise CommandError(
                f"the Ray cluster at {address} refused this client: it has token authentication on and this client "
                "has no token or another one; give it the head's token (~/.ray/auth_token, or the file "
                "RAY_AUTH_TOKEN_PATH names), or start both with RAY_AUTH_MODE=disabled on a loopback-only head "
                "(README, Parallel and cluster runs)"
            ) from None
        raise CommandError(f"cannot use the Ray cluster at {address}: {one_line(err)}") from None


def check_job_list(jobs: list[list[str]], overrides: list[str]) -> None:
    """A sweep's jobs (their override lists, from the command line's ``overrides``) before any is composed: a
    :class:`CommandError` when there are none, a :class:`ConfigError` for a seed that is not a non-negative
    integer."""
    if not jobs:
        empty = [o for o in overrides if is_sweep(o)] or ["the preset's sweep"]
        raise CommandError(f"the sweep has no jobs ({' '.join(empty)} lists no value): nothing to run")
    for job in jobs:
        for override in job:
            key, _, seed = override.partition("=")
            if key.lstrip("+") == "seed" and not seed.isdigit():
                raise ConfigError("seed", f"must be a non-negative integer, got {seed}")


def check_command(command: Command) -> int:
    """Check ``command`` before Hydra runs it; return the number of its jobs (1 for a single run, ``0`` for a
    multirun, whose sweeper checks them: the harness's own checks every job before it makes a folder, see
    :mod:`harness.running.sweeper`). A multirun's fixed overrides are composed here, so that Hydra's errors are one
    line; with another sweeper than the harness's, the jobs it will make from the basic sweeper's grammar are
    checked here (one per :func:`harness.config.job_key`), and any other sweeper's base config. Raises
    :class:`ConfigError` or :class:`CommandError`. A multirun on a Ray cluster is connected to it here
    (:func:`connect_ray`)."""
    fixed = [o for o in command.overrides if not (command.multirun and is_sweep(o))]
    try:
        base = compose_job(command, fixed)
    except ConfigError as err:
        swept = {o.split("=", 1)[0].lstrip("+~") for o in command.overrides if command.multirun and is_sweep(o)}
        key = str(err).split(":", 1)[0]
        if key.split(".")[0] in swept:  # Hydra composes a multirun's fixed overrides with the group's default
            raise ConfigError(key, f"{err.message}; with {key.split('.')[0]}= swept, Hydra applies a fixed "
                                   f"override to the default {key.split('.')[0]} first: write it as a one-value "
                                   f"sweep, '{key}=choice(VALUE)'") from None
        raise
    if not command.multirun:
        check_config(base)
        return 1
    if base.hydra.launcher.get("_target_") == RAY_LAUNCHER:
        connect_ray(base.hydra.launcher)
    sweeper = base.hydra.sweeper.get("_target_")
    if sweeper == HARNESS_SWEEPER:
        return 0
    if sweeper != BASIC_SWEEPER:
        check_config(base)
        return 0
    jobs = sweep_jobs(base.hydra.sweeper.get("params"), command.overrides)
    check_job_list(jobs, command.overrides)
    checked: set[tuple[str, ...]] = set()
    for job in jobs:  # jobs that differ only in their seed have the same plugin values: check one of them
        key = job_key(job)
        if key not in checked:
            checked.add(key)
            check_config(compose_job(command, list(job)))
    return len(jobs)
