"""The config: the bundled ``conf/``, composing and listing jobs through Hydra's compose API (this module); the schema
is :mod:`harness.config.schema`.

``python -m harness`` composes through ``@hydra.main``; everything else that needs the same configuration
(the companion commands, the Python API, a notebook) calls :func:`compose`, which sees the same search path
(the bundled ``conf/``, ``--config-dir`` folders given as ``config_dirs``, installed search-path plugins) and
the same schema (registered when :mod:`harness.config.schema` is imported, which ``import harness`` does).
"""

from __future__ import annotations

import itertools
from pathlib import Path

from omegaconf import DictConfig

import harness.config.schema  # noqa: F401 - registers the top-level schema the config's defaults list names


def job_key(job) -> tuple[str, ...]:
    """A job's overrides without its ``seed=`` (jobs that differ only in the seed compose alike, so one of them
    is checked for all) and without ``hydra.`` ones (Hydra applies those to the sweep's config)."""
    keys = [o.split("=", 1)[0].lstrip("+~") for o in job]
    return tuple(o for o, key in zip(job, keys) if key != "seed" and not key.startswith("hydra."))


#: ``conf/`` beside the packages: the repo root in an editable install, site-packages in a wheel install
CONFIG_DIR = str(Path(__file__).resolve().parents[2] / "conf")


def _searchpath(config_dirs) -> list[str]:
    """The override that adds ``config_dirs`` to the search path, as ``--config-dir`` does."""
    if not config_dirs:
        return []
    return [f"hydra.searchpath=[{','.join('file://' + str(Path(d).resolve()) for d in config_dirs)}]"]


def compose(
    overrides: list[str] | tuple[str, ...] = (), config_dirs: list[str] | tuple[str, ...] = (),
    *, config_name: str = "config", with_hydra: bool = False,
) -> DictConfig:
    """The job config ``python -m harness OVERRIDES`` would run (with ``--config-dir`` for each of
    ``config_dirs``); with ``with_hydra`` its ``hydra`` node too (choices, sweeper, launcher)."""
    from hydra import compose as hydra_compose, initialize_config_dir

    with initialize_config_dir(config_dir=CONFIG_DIR, version_base="1.3"):
        return hydra_compose(
            config_name=config_name, overrides=[*_searchpath(config_dirs), *overrides], return_hydra_config=with_hydra
        )


def is_sweep(override: str) -> bool:
    """Whether an override sweeps (``seed=range(3)``, ``optimizer=a,b``)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    return OverridesParser.create().parse_override(override).is_sweep_override()


def sweep_jobs(params: dict | None, overrides: list[str] | tuple[str, ...], config_loader=None) -> list[list[str]]:
    """The jobs of a multirun as Hydra's basic sweeper makes them: the product of the sweeper's ``params``
    (a preset's ``hydra.sweeper.params``) and the command line's ``overrides``, one override list per job, in
    the order of their keys' first appearance (a later value of a key replaces an earlier one). Expanded with
    Hydra's override parser (``config_loader`` lets ``glob()`` list a group's options)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    listed = [f"{key}={value}" for key, value in (params or {}).items()] + list(overrides)
    axes: dict[str, list[str]] = {}
    for override in OverridesParser.create(config_loader=config_loader).parse_overrides(listed):
        key = override.get_key_element()
        if not override.is_sweep_override():
            axes[key] = [f"{key}={override.get_value_element_as_str()}"]
        elif override.is_discrete_sweep():
            axes[key] = [f"{key}={value}" for value in override.sweep_string_iterator()]
        else:
            raise HydraException(f"a sweep of {key} over an interval cannot be listed: give its values")
    return [list(job) for job in itertools.product(*axes.values())]


def group_options(group: str, config_dirs: list[str] | tuple[str, ...] = ()) -> list[str]:
    """The options of a config group (``optimizer``, ``problem``, ``experiment``) on the search path."""
    return groups_options([group], config_dirs)[group]


def groups_options(groups, config_dirs: list[str] | tuple[str, ...] = ()) -> dict[str, list[str]]:
    """The options of each of ``groups``, listed through one Hydra config loader (``--help`` lists five)."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    with initialize_config_dir(config_dir=CONFIG_DIR, version_base="1.3"):
        loader = GlobalHydra.instance().config_loader()
        return {group: sorted(loader.get_group_options(group, config_name="config", overrides=_searchpath(config_dirs)))
                for group in groups}
