"""The work of ``hydra/sweeper=harness`` and ``hydra/launcher=harness`` (their plugin classes are in
``hydra_plugins/harness_sweeper``, where Hydra finds plugins). The sweeper, the default: Hydra's basic sweep (the
product of the sweep's overrides and of a preset's ``hydra.sweeper.params``, in batches of ``max_batch_size``) whose
jobs are checked once, before any folder is made, and then handed to the configured launcher (in this process,
joblib, submitit, Ray).

A sweeper plugin through Hydra's public API (:class:`hydra.plugins.sweeper.Sweeper`, its config stored in the
ConfigStore by :mod:`harness.config.schema`). Each job is composed by Hydra's own config loader
(``load_sweep_config``, as every launcher composes it) and checked as it would run
(:func:`harness.running.preflight.check_config`: the framework's keys, each plugin node, each plugin built); jobs
that differ only in their seed compose alike, so one of them is checked for all and the others' seeds are checked as
integers. A checked job's config and the problem and optimizer its check built go into the process's
:class:`harness.running.multirun.SweepRun`, and that job, when it runs in this process, runs them instead of
building them again; the launcher derives the configs of the jobs alike but for their seed from it instead of having
Hydra compose each (:class:`Reseeding`, checked against Hydra's composition once a sweep). A config error stops the
sweep before anything is written: it is kept in the :class:`~harness.running.multirun.SweepRun` (``python -m
harness`` prints it as one line and exits 2, :func:`harness.sweep` raises it) and no job is launched.
"""

from __future__ import annotations

import copy
import logging
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

log = logging.getLogger(__name__)


def sweep(sweeper, arguments: list[str]) -> Any:
    """:meth:`HarnessSweeper.sweep`: list the jobs, check them into the :class:`~harness.running.multirun.SweepRun`
    (or keep its error and launch nothing), then launch them batch by batch as Hydra's basic sweeper does."""
    from hydra.errors import HydraException

    from harness.checks import ConfigError
    from harness.config import sweep_jobs
    from harness.running.multirun import SweepRun
    from harness.running.preflight import CommandError, one_line

    run = SweepRun.current()
    try:
        jobs = sweep_jobs(sweeper.params, arguments, config_loader=sweeper.hydra_context.config_loader)
        check(sweeper, jobs, arguments, run)
    except (ConfigError, CommandError) as err:
        run.error = err
        return []
    except HydraException as err:
        run.error = CommandError(one_line(err))
        return []
    run.start_progress(len(jobs))
    # as Hydra's basic sweeper: the sweep's config in its folder, then the jobs batch by batch
    sweep_dir = Path(sweeper.config.hydra.sweep.dir)
    sweep_dir.mkdir(parents=True, exist_ok=True)
    OmegaConf.save(sweeper.config, sweep_dir / "multirun.yaml")
    size = sweeper.max_batch_size if sweeper.max_batch_size and sweeper.max_batch_size > 0 else max(len(jobs), 1)
    returns = []
    for start in range(0, len(jobs), size):
        results = sweeper.launcher.launch(jobs[start:start + size], initial_job_idx=start)
        for result in results:
            _ = result.return_value  # raises if the job raised, as the basic sweeper does
        returns.append(results)
    return returns


def check(sweeper, jobs: list[list[str]], arguments: list[str], run) -> None:
    """Compose and check one job per distinct :func:`harness.config.job_key` with the sweeper's config loader,
    and keep its config and what its check built in ``run``; raises :class:`~harness.checks.ConfigError` or
    :class:`~harness.running.preflight.CommandError`."""
    from harness.config import job_key
    from harness.running.multirun import Prepared
    from harness.running.preflight import check_config, check_job_list, compose_job

    check_job_list(jobs, arguments)
    loader, master = sweeper.hydra_context.config_loader, sweeper.config
    checked: set[tuple[str, ...]] = set()
    for job in jobs:
        key = job_key(job)
        if key in checked:
            continue
        checked.add(key)
        cfg = compose_job(lambda overrides: loader.load_sweep_config(master, list(overrides)), list(job))
        problem, optimizer = check_config(cfg, optimizer_object=run.optimizer)
        run.prepared[tuple(job)] = Prepared(cfg, problem, optimizer)


def launch(launcher, job_overrides, initial_job_idx: int):
    """:meth:`HarnessLauncher.launch`: Hydra's basic launcher's loop (``run_job`` for each job, in this process),
    with the config the sweeper's check composed for a job it checked, and the configs of the jobs alike but for
    their seed derived from it (:class:`Reseeding`)."""
    from hydra.core.utils import configure_log, filter_overrides, run_job, setup_globals
    from omegaconf import open_dict

    from harness.running.multirun import SweepRun

    config, context = launcher.config, launcher.hydra_context
    setup_globals()
    configure_log(config.hydra.hydra_logging, config.hydra.verbose)
    Path(str(config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)
    log.info(f"Launching {len(job_overrides)} jobs locally")
    run = SweepRun.current()
    reseeding = run.reseeding
    if reseeding is None or reseeding.master is not config:
        reseeding = run.reseeding = Reseeding(config, lambda overrides: context.config_loader.load_sweep_config(
            config, list(overrides)))
    runs = []
    for idx, overrides in enumerate(job_overrides, start=initial_job_idx):
        log.info(f"\t#{idx} : {' '.join(filter_overrides(overrides))}")
        checked = run.prepared.get(tuple(overrides))
        if checked is not None and checked.config is not None:
            sweep_config, checked.config = checked.config, None
            reseeding.keep(list(overrides), sweep_config)
        else:
            sweep_config = reseeding.config(list(overrides))
        with open_dict(sweep_config):
            sweep_config.hydra.job.id = idx
            sweep_config.hydra.job.num = idx
        runs.append(run_job(hydra_context=context, task_function=launcher.task_function, config=sweep_config,
                            job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir"))
        configure_log(config.hydra.hydra_logging, config.hydra.verbose)
    return runs


class Reseeding:
    """The configs of a sweep's jobs that differ only in their seed, composed once.

    Hydra composes a job from its YAML files and overrides (``load_sweep_config``, about 90 ms of CPU); a
    ``seed=N`` override is a value override, which Hydra applies last, to the composed config
    (``OmegaConf.update``), and lists in ``hydra.overrides.task`` and ``hydra.job.override_dirname`` (sorted,
    ``kv_sep`` for ``=``, joined by ``item_sep``, the excluded keys left out: Hydra's documented naming). So a
    job alike but for its seed is the composed config of one such job (kept as composed, before ``run_job``
    writes into it) with its seed and those two fields changed. The first job derived for each
    :func:`harness.config.job_key` is also composed by Hydra and the two compared; any difference (another Hydra
    release, an interpolation of the seed in a defaults list) turns the derivation off for the sweep, and every job
    is composed by Hydra, as without it. docs/performance.md has what it saves.
    """

    def __init__(self, master, compose):
        self.master, self.compose = master, compose
        self.templates: dict[tuple[str, ...], tuple[list[str], Any]] = {}
        self.verified: set[tuple[str, ...]] = set()
        self.enabled = True

    def keep(self, overrides: list[str], cfg) -> None:
        """Keep ``cfg``, the composed config of ``overrides``, as its key's template (a copy: ``run_job`` writes
        into the job's config)."""
        from harness.config import job_key

        key = job_key(overrides)
        if self.enabled and key not in self.templates and _seed_position(overrides) is not None:
            self.templates[key] = (overrides, copy.deepcopy(cfg))  # one copy a key, not one a composed job

    def config(self, overrides: list[str]):
        """``overrides``' job config: derived from its key's template where one is kept, else composed."""
        from harness.config import job_key

        key = job_key(overrides)
        template = self.templates.get(key) if self.enabled else None
        derived = self.derive(template, overrides) if template is not None else None
        if derived is not None and key in self.verified:
            return derived
        composed = self.compose(overrides)
        if derived is not None:
            if _same_config(derived, composed):
                self.verified.add(key)
            else:
                log.debug("a reseeded job config differs from Hydra's composition: every job composed")
                self.enabled = False
        self.keep(overrides, composed)
        return composed

    def derive(self, template, overrides: list[str]):
        """The config of ``overrides`` from ``template`` (overrides, config) alike but for the seed, or ``None``
        where the two differ in anything else."""
        from omegaconf import open_dict, read_write

        template_overrides, template_config = template
        position = _seed_position(overrides)
        if (position is None or len(overrides) != len(template_overrides)
                or position != _seed_position(template_overrides)
                or any(a != b for i, (a, b) in enumerate(zip(overrides, template_overrides)) if i != position)):
            return None
        line, old_line = overrides[position], template_overrides[position]
        cfg = copy.deepcopy(template_config)
        OmegaConf.update(cfg, "seed", int(line.partition("=")[2]), merge=True)
        job = cfg.hydra.job
        with read_write(cfg.hydra), open_dict(cfg.hydra):
            task = list(cfg.hydra.overrides.task)
            if task.count(old_line) != 1:
                return None
            task[task.index(old_line)] = line
            cfg.hydra.overrides.task = task
            naming = job.config.override_dirname
            excluded = set(naming.exclude_keys)
            lines = sorted(o for o in task if o.split("=", 1)[0].lstrip("+~") not in excluded)
            job.override_dirname = naming.item_sep.join(lines).replace("=", naming.kv_sep)
        OmegaConf.copy_cache(from_config=self.master, to_config=cfg)
        return cfg


def _seed_position(overrides: list[str]) -> int | None:
    """Where the plain ``seed=N`` override is in ``overrides`` (``None``: none, or not one plain integer)."""
    found = [i for i, o in enumerate(overrides) if o.partition("=")[0] == "seed" and o.partition("=")[2].isdigit()]
    return found[0] if len(found) == 1 else None


def _same_config(a, b) -> bool:
    """The same config, unresolved, with the same flags (struct, read-only) where Hydra sets them."""
    return (OmegaConf.to_container(a, resolve=False) == OmegaConf.to_container(b, resolve=False)
            and all(OmegaConf.is_struct(x) == OmegaConf.is_struct(y) and OmegaConf.is_readonly(x) == OmegaConf.is_readonly(y)
                    for x, y in ((a, b), (a.hydra, b.hydra))))
