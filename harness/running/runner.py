"""One job: build the problem and the optimizer from the config, seed them, run, and write the record.

Seeding: the job's single integer ``seed`` is split with ``numpy.random.SeedSequence(seed).spawn(2)`` into
one stream for the problem (for example measurement noise) and one for the optimizer, so seed ``s`` gives
every optimizer the same noise and paired comparisons across arms are valid.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from harness.indicators.anytime import TABLE as ANYTIME_TABLE
from harness.running.anytime import AnytimeRecorder, declare as declare_anytime
from harness.api import NullProgress, declarations
from harness.running.locks import describe
from harness.checks import ConfigError
from harness.running.measure import MeasuredOptimizer, PluginError, supports_warm_start
from harness.running.numerics import kernels, one_thread
from harness.results.records import (
    OMITTED_AT_DEFAULT, atomic_write_csv, config_hash, headline_names, read_record, versions, write_record,
)
from harness.config.schema import run_only_keys, typed_config, validate_node, validate_top


@dataclass
class JobSpec:
    """What the runner needs besides the config: names, overrides and where to write."""

    problem_name: str
    optimizer_name: str
    output_dir: Path
    overrides: list[str]


def job_config(cfg: DictConfig) -> dict:
    """The resolved config that defines a job's result (no Hydra node, no run-only switches; a plugin's int
    given for a float parameter as that float, :func:`harness.config.schema.typed_config`)."""
    config = typed_config(OmegaConf.to_container(cfg, resolve=True))
    config.pop("hydra", None)
    for key in run_only_keys():
        config.pop(key, None)
    for key, default in OMITTED_AT_DEFAULT.items():
        if key in config and config[key] == default:
            del config[key]
    return config


def streams(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """Independent (problem, optimizer) generators from one integer seed."""
    problem_seq, optimizer_seq = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(problem_seq), np.random.default_rng(optimizer_seq)


def build(node: DictConfig, group: str, name: str | None = None):
    """Validate and instantiate one ``_target_`` node; errors become :class:`ConfigError` naming ``group.key``
    (``name``: the group's option, for the messages)."""
    validate_node(node, group, name)
    try:
        return instantiate(node, _convert_="all")
    except InstantiationException as err:
        cause = err.__cause__ or err
        if isinstance(cause, ConfigError):
            raise ConfigError(f"{group}.{cause.key}", cause.message) from None
        raise ConfigError(group, f"could not build {node.get('_target_')}: {_one_line(cause)}") from None


def check_job(cfg: DictConfig, problem_name: str | None = None, optimizer_name: str | None = None) -> None:
    """Every value of a job's config, checked as the job would check it (the framework's keys, each plugin
    node against its schema, each plugin's own checks by building it), before anything is written;
    :class:`ConfigError` names the key. Returns the problem and the optimizer it built."""
    validate_top(cfg)
    problem, optimizer = build(cfg.problem, "problem", problem_name), build(cfg.optimizer, "optimizer", optimizer_name)
    check_warm_start(cfg, optimizer, optimizer_name)
    return problem, optimizer


def check_warm_start(cfg: DictConfig, optimizer, optimizer_name: str | None = None) -> None:
    """:class:`ConfigError` when ``warm_start=true`` is asked of an optimizer that does not declare the
    capability (``supports_warm_start``): it would run cold under a warm label."""
    if cfg.get("warm_start") and not supports_warm_start(optimizer):
        name = optimizer_name or type(optimizer).__name__
        raise ConfigError("warm_start", f"optimizer {name!r} does not support warm starts (it declares no "
                                        f"supports_warm_start = True); run it with warm_start=false")


def _one_line(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return f"{type(err).__name__}: {text[0] if text else ''}".rstrip(": ")


def previous_ok(output_dir: Path, digest: str) -> dict | None:
    """The ``ok`` record already in ``output_dir`` for the same config, if any (for resuming sweeps)."""
    path = Path(output_dir) / "record.json"
    if not path.exists():
        return None
    record = read_record(path)
    if record and record.get("status") == "ok" and record.get("config_hash") == digest:
        return record
    return None


@dataclass
class Outcome:
    """What became of a job: ``ok`` or ``failed`` (it ran; ``record`` is what it wrote), ``skipped`` (an ``ok``
    record of the same config was there; ``record`` is that one) or ``claimed`` (another live process holds
    its claim, ``holder`` says which)."""

    status: str
    record: dict | None = None
    holder: dict | None = None
    #: the claim of a process that had ended, taken over
    stale: dict | None = None


def run_once(
    cfg: DictConfig, spec: JobSpec, progress=None, *, resume: bool = True, sweep_id: str = "", optimizer=None,
    problem=None,
) -> Outcome:
    """Claim the job's directory (:mod:`harness.running.locks`), skip it if ``resume`` and its ``ok`` record of the
    same config is there, else run it (with ``problem`` and ``optimizer`` if given, see :func:`run_job`); the
    claim is given up when the job is done."""
    from harness.running import locks

    try:
        claim = locks.acquire(spec.output_dir, sweep_id)
    except locks.Claimed as held:
        return Outcome("claimed", holder=held.holder)
    with claim:
        if resume:
            done = previous_ok(spec.output_dir, config_hash(job_config(cfg)))
            if done is not None:
                return Outcome("skipped", done, stale=claim.stale or None)
        record = run_job(cfg, spec, progress, optimizer, problem)
        return Outcome(record["status"], record, stale=claim.stale or None)


def job_line(outcome: Outcome, spec: JobSpec, seed) -> str:
    """``[job dir] optimizer on problem seed=S: status headline metrics or error (wall s)``."""
    record = outcome.record or {}
    if outcome.status == "claimed":
        status, detail, wall = "running in another sweep", f"({describe(outcome.holder or {})})", None
    else:
        status = "skipped (done)" if outcome.status == "skipped" else record["status"]
        detail = record.get("error") if record["status"] != "ok" else " ".join(headline(record))
        wall = (record.get("timings") or {}).get("wall_s") or 0.0
    took = "" if wall is None else f" ({wall:.1f} s)"
    return f"[{spec.output_dir.name}] {spec.optimizer_name} on {spec.problem_name} seed={seed}: {status} {detail}{took}"


def headline(record: dict) -> list[str]:
    """``name=value`` of the metrics the record's problem declares as headline."""
    metrics = record.get("metrics") or {}
    declared = ((record.get("declarations") or {}).get("metrics")) or {}
    names = headline_names(declared, list(metrics))
    return [f"{name}={metrics[name]:.4g}" for name in names if isinstance(metrics.get(name), (int, float))]


def run_job(cfg: DictConfig, spec: JobSpec, progress=None, optimizer=None, problem=None) -> dict:
    """Run one job and write its record; never raises for a failure of the job itself (it is recorded).

    The record's ``metrics`` are the problem's results and the optimizer's evaluation counts (identical for
    identical seeds and configs); ``timings`` are seconds: the optimizer's (measured here, at the
    boundary), the problem's own phases (``RunResult.timings``), the anytime scoring's (:mod:`harness.running.anytime`:
    ``anytime_s``, and its CPU seconds ``anytime_cpu_s``), the rest of the run, and the whole job (wall and CPU
    seconds: ``wall_s``, ``cpu_s``; the run's CPU seconds: ``run_cpu_s``).
    ``optimizer``, if given, is an object to run instead of building ``cfg.optimizer`` (the Python API's, or
    the one the sweeper's check built from it); ``problem`` likewise for ``cfg.problem``.
    """
    config = job_config(cfg)
    record = {
        "problem": spec.problem_name,
        "optimizer": spec.optimizer_name,
        "seed": int(cfg.seed),
        "status": "failed",
        "error": None,
        "metrics": {},
        "timings": {},
        "declarations": None,
        "config": config,
        "config_hash": config_hash(config),
        "overrides": list(spec.overrides),
        "versions": dict(versions()),
    }
    start, start_cpu = time.perf_counter(), time.process_time()
    try:
        validate_top(cfg)
        if problem is None:
            problem = build(cfg.problem, "problem", spec.problem_name)
        record["declarations"] = declarations(problem)
        if optimizer is None:
            optimizer = build(cfg.optimizer, "optimizer", spec.optimizer_name)
        check_warm_start(cfg, optimizer, spec.optimizer_name)
        problem_rng, optimizer_rng = streams(int(cfg.seed))
        recorder = AnytimeRecorder() if cfg.get("anytime", True) else None
        measured = MeasuredOptimizer(optimizer, optimizer_rng, name=spec.optimizer_name,
                                     warm_start=bool(cfg.get("warm_start", False)), anytime=recorder)
        run_start, run_start_cpu = time.perf_counter(), time.process_time()
        with one_thread():  # results independent of the machine's cores (harness.running.numerics)
            result = problem.run(measured, problem_rng, progress or NullProgress())
        anytime_metrics, anytime_table = recorder.summary() if recorder is not None else ({}, None)
        run_seconds, run_cpu = time.perf_counter() - run_start, time.process_time() - run_start_cpu
        if result.trace is not None:
            atomic_write_csv(spec.output_dir / "trace.csv", result.trace)
        for name, table in result.tables.items():
            atomic_write_csv(spec.output_dir / f"{name}.csv", table)
        if anytime_table is not None:
            atomic_write_csv(spec.output_dir / f"{ANYTIME_TABLE}.csv", anytime_table)
            record["declarations"] = declare_anytime(record["declarations"])
        record["metrics"] = {**measured.metrics(), **result.metrics, **anytime_metrics}
        phases = {**result.timings, **({"anytime_s": recorder.seconds} if recorder is not None else {})}
        record["timings"] = {**_timings(measured, phases, run_seconds), "run_cpu_s": run_cpu}
        if recorder is not None:
            record["timings"]["anytime_cpu_s"] = recorder.cpu_seconds
        record["status"] = "ok"
    except (ConfigError, PluginError) as err:
        record["error"] = str(err)
    except Exception as err:  # a crashing plugin or problem: record it, keep the sweep going
        record["error"] = _one_line(err)
        record["traceback"] = traceback.format_exc()
    record["timings"]["wall_s"] = time.perf_counter() - start
    record["timings"]["cpu_s"] = time.process_time() - start_cpu  # this process's CPU seconds for the job
    record["finished"] = time.time()
    record["versions"]["kernels"] = kernels()  # after the run, which may have loaded another BLAS (scipy's)
    write_record(spec.output_dir, record)
    return record


def _timings(measured: MeasuredOptimizer, phases: dict[str, float], run_seconds: float) -> dict[str, float]:
    """The optimizer's time, the problem's phases, and what is left of the run (the problem's own rest)."""
    timings = {"run_s": run_seconds, **measured.timings(), **{k: float(v) for k, v in phases.items()}}
    timings["other_s"] = run_seconds - measured.seconds - sum(float(v) for v in phases.values())
    return timings
