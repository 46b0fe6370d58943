"""The composed configuration outside the command line: the bundled config directory and Hydra's compose API.

``python -m harness`` composes through ``@hydra.main``; everything else that needs the same configuration
(the companion commands, the Python API, a notebook) calls :func:`compose`, which sees the same search path
(the bundled ``conf/``, ``--config-dir`` folders given as ``config_dirs``, installed search-path plugins) and
the same schema (registered when :mod:`harness.schema` is imported, which ``import harness`` does).
"""

from __future__ import annotations

import copy
import os
from pathlib import Path

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig

import harness.schema  # noqa: F401 - registers the top-level schema the config's defaults list names


def _share_the_config_store() -> None:
    """Let copies of Hydra's config repository share the one :class:`ConfigStore` instead of copying it.

    Hydra deep-copies its config repository for every composition and for every config group it lists
    (``--help`` lists 64), and the repository's structured-config source holds the process-wide
    ``ConfigStore`` singleton, every stored schema with it: about 4 ms a copy, a third of ``--help``'s CPU
    and a part of every job's. The store is never changed through a copy (its ``load`` returns copies of its
    nodes), so sharing it changes nothing but the time.
    """
    ConfigStore.__deepcopy__ = lambda self, memo: self


def _reuse_parsed_configs() -> None:
    """Parse each YAML config file once per process, not once per composition.

    Hydra reads and parses every file of the defaults tree at each composition (a sequential sweep composes
    every job more than once: checking the command, the sweeper's check, the launcher's build), and parsing
    is most of a composition's time. The repository keeps what it loaded, keyed by source, file and (for
    files on disk) modification time and size, and hands out deep copies: an edited file is read again and
    nobody shares a node. (Hydra re-imports its config-source plugins when it scans for plugins, so the
    repository, which it does not re-import, is where this is done.)
    """
    from hydra._internal.config_repository import ConfigRepository
    from hydra.core.object_type import ObjectType

    load = ConfigRepository.load_config
    if hasattr(load, "__wrapped__"):
        return
    loaded: dict = {}

    def load_config(self, config_path: str):
        source = self._find_object_source(config_path=config_path, object_type=ObjectType.CONFIG)
        if source is None:
            return load(self, config_path)
        stamp = None
        if source.scheme() == "file":
            try:
                info = os.stat(os.path.join(source.path, source._normalize_file_name(config_path)))
                stamp = (info.st_mtime_ns, info.st_size)
            except OSError:
                return load(self, config_path)
        key = (source.scheme(), source.provider, source.path, config_path, stamp)
        if key not in loaded:
            loaded[key] = load(self, config_path)
        return copy.deepcopy(loaded[key])

    load_config.__wrapped__ = load
    ConfigRepository.load_config = load_config


#: the jobs :mod:`harness.preflight` composed and checked in this process, by :func:`job_key`: Hydra's sweeper
#: need not compose them again
CHECKED_JOBS: set[tuple[str, ...]] = set()


def job_key(job) -> tuple[str, ...]:
    """A job's overrides without its ``seed=`` (jobs that differ only in the seed compose alike) and without
    ``hydra.`` ones (Hydra applies those to the sweep's config, not to each job's overrides)."""
    keys = [o.split("=", 1)[0].lstrip("+~") for o in job]
    return tuple(o for o, key in zip(job, keys) if key != "seed" and not key.startswith("hydra."))


def _skip_checked_jobs() -> None:
    """Hydra's sweeper composes every job of a batch once to check it before the launcher composes it again to
    run it; a job the harness's own check (:mod:`harness.preflight`) composed already is not composed a third
    time. Any other job (a sweeper's own, a Python caller's) is checked as Hydra checks it."""
    from hydra.plugins.sweeper import Sweeper

    check = Sweeper.validate_batch_is_legal
    if hasattr(check, "__wrapped__"):
        return

    def validate_batch_is_legal(self, batch) -> None:
        unchecked = [job for job in batch if job_key(job) not in CHECKED_JOBS]
        if unchecked:
            check(self, unchecked)

    validate_batch_is_legal.__wrapped__ = check
    Sweeper.validate_batch_is_legal = validate_batch_is_legal


_share_the_config_store()
_reuse_parsed_configs()
_skip_checked_jobs()

#: ``conf/`` beside the packages: the repo root in an editable install, site-packages in a wheel install
CONFIG_DIR = str(Path(__file__).resolve().parent.parent / "conf")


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


def sweep_jobs(params: dict | None, overrides: list[str] | tuple[str, ...]) -> list[list[str]]:
    """The jobs of a multirun as Hydra's basic sweeper makes them: the product of the sweeper's ``params``
    (a preset's ``hydra.sweeper.params``) and the command line's ``overrides``, one override list per job."""
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
    from hydra.core.override_parser.overrides_parser import OverridesParser

    listed = [f"{key}={value}" for key, value in (params or {}).items()] + list(overrides)
    (batch,) = BasicSweeper.split_arguments(OverridesParser.create().parse_overrides(listed), None)
    return batch


def group_options(group: str, config_dirs: list[str] | tuple[str, ...] = ()) -> list[str]:
    """The options of a config group (``optimizer``, ``problem``, ``experiment``) on the search path."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    with initialize_config_dir(config_dir=CONFIG_DIR, version_base="1.3"):
        loader = GlobalHydra.instance().config_loader()
        return sorted(loader.get_group_options(group, config_name="config", overrides=_searchpath(config_dirs)))
