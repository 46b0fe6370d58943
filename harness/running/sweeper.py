"""The work of ``hydra/sweeper=harness`` and ``hydra/launcher=harness`` (their plugin classes are in
``hydra_plugins/harness_sweeper``, where Hydra finds plugins). The sweeper, the default: Hydra's basic sweep (the product of the sweep's overrides and
of a preset's ``hydra.sweeper.params``, in batches of ``max_batch_size``) whose jobs are checked once, before
any folder is made, and then handed to the configured launcher (in this process, joblib, submitit, Ray).

A sweeper plugin through Hydra's public API (:class:`hydra.plugins.sweeper.Sweeper`, its config stored in the
ConfigStore by :mod:`harness.config.schema`). Each job is composed by Hydra's own config loader
(``load_sweep_config``, as every launcher composes it) and checked as it would run (:func:`harness.running.preflight.
check_config`: the framework's keys, each plugin node, each plugin built); jobs that differ only in their seed
compose alike, so one of them is checked for all and the others' seeds are checked as integers. A checked
job's config and the problem and optimizer its check built go into the process's
:class:`harness.running.multirun.SweepRun`, and that job, when it runs in this process, runs them instead of building
them again. A config error stops the sweep before anything is written: it is kept in the
:class:`~harness.running.multirun.SweepRun` (``python -m harness`` prints it as one line and exits 2,
:func:`harness.sweep` raises it) and no job is launched.
"""

from __future__ import annotations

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
    with the config the sweeper's check composed for a job it checked."""
    from hydra.core.utils import configure_log, filter_overrides, run_job, setup_globals
    from omegaconf import open_dict

    from harness.running.multirun import SweepRun

    config, context = launcher.config, launcher.hydra_context
    setup_globals()
    configure_log(config.hydra.hydra_logging, config.hydra.verbose)
    Path(str(config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)
    log.info(f"Launching {len(job_overrides)} jobs locally")
    prepared = SweepRun.current().prepared
    runs = []
    for idx, overrides in enumerate(job_overrides, start=initial_job_idx):
        log.info(f"\t#{idx} : {' '.join(filter_overrides(overrides))}")
        checked = prepared.get(tuple(overrides))
        if checked is not None and checked.config is not None:
            sweep_config, checked.config = checked.config, None
        else:
            sweep_config = context.config_loader.load_sweep_config(config, list(overrides))
        with open_dict(sweep_config):
            sweep_config.hydra.job.id = idx
            sweep_config.hydra.job.num = idx
        runs.append(run_job(hydra_context=context, task_function=launcher.task_function, config=sweep_config,
                            job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir"))
        configure_log(config.hydra.hydra_logging, config.hydra.verbose)
    return runs
