"""The Python entry points beside the command line, for notebooks and scripts: :func:`run` one job and
:func:`sweep` seeds or a grid, with the same config, checks, records, resume, claims and tables as
``python -m harness``.

    import harness
    result = harness.run("nsga2", problem="zdt1", seed=0, n_iter=20)
    result.metrics["igd"], result.trace            # the record's metrics; trace.csv as a DataFrame
    runs = harness.sweep(MyOptimizer(step=0.1), problem="zdt1", seeds=range(5))
    runs.summary                                    # summary.csv as a DataFrame; runs.table as printed

``optimizer`` is a config name (``"nsga2"``: ``conf/optimizer/nsga2.yaml`` or one under ``config_dirs``) or an
object with ``minimize(problem, rng) -> Front`` (a class instance you just wrote); its record's config is
its class and its constructor's parameters read back from its attributes (as scikit-learn's ``get_params``
does), so resuming a sweep recognises the same object. Values are given as keywords: a key of the optimizer
or of the problem by its bare name (``n_iter=20``, ``theta0=60``), any key by its dotted name
(``**{"problem.theta0": 60}``), or as Hydra override strings (``overrides=["problem.theta0=60"]``). A bad
value raises :class:`harness.checks.ConfigError` with the line the command line prints.
"""

from __future__ import annotations

import copy
import difflib
import inspect
import itertools
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable

from harness.checks import ConfigError

if TYPE_CHECKING:
    import pandas as pd

PLUGIN_GROUPS = ("problem", "optimizer")


@dataclass
class Run:
    """One job's outcome: its record (``record.json``) and where its files are."""

    record: dict
    path: Path
    status: str = "ok"

    @property
    def metrics(self) -> dict:
        return self.record.get("metrics") or {}

    @property
    def timings(self) -> dict:
        return self.record.get("timings") or {}

    @property
    def error(self) -> str | None:
        return self.record.get("error")

    @property
    def trace(self) -> "pd.DataFrame | None":
        """``trace.csv`` (one row per step of a closed loop), or ``None`` when the problem writes none."""
        return self.table("trace")

    def table(self, name: str) -> "pd.DataFrame | None":
        """The job's ``<name>.csv`` (``fronts``, ``trace``, ...) as a DataFrame, or ``None``."""
        import pandas as pd

        path = self.path / f"{name}.csv"
        return pd.read_csv(path) if path.exists() else None


@dataclass
class Sweep:
    """A sweep's folder, its jobs (in job order; ``status`` says ``ok``, ``failed``, ``skipped`` or
    ``claimed``), and the summary of its folder (what ``summary.csv`` holds) with the table printed for it."""

    path: Path
    runs: list[Run] = field(default_factory=list)
    summary: "pd.DataFrame | None" = None
    table: str = ""

    @property
    def failed(self) -> list[Run]:
        return [run for run in self.runs if run.status == "failed"]


def _value_text(value: Any) -> str:
    """A Python value as Hydra's override grammar reads it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_value_text(v) for v in value) + "]"
    return str(value)


def object_node(optimizer: Any) -> dict:
    """The config node recorded for an optimizer object: its class as ``_target_`` and the constructor's
    parameters it keeps as attributes of the same name."""
    cls = type(optimizer)
    node: dict[str, Any] = {"_target_": f"{cls.__module__}.{cls.__qualname__}"}
    try:
        parameters = inspect.signature(cls).parameters
    except (TypeError, ValueError):
        parameters = {}
    for name, parameter in parameters.items():
        if parameter.kind in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD) or not hasattr(optimizer, name):
            continue
        value = getattr(optimizer, name)
        if value is None or isinstance(value, (bool, int, float, str, list, tuple)):
            node[name] = list(value) if isinstance(value, tuple) else value
    return node


def _plugin_keys(command, overrides: list[str]) -> dict[str, list[str]]:
    from harness.preflight import compose_job
    from harness.schema import plugin_keys

    cfg = compose_job(command, overrides)
    return {group: plugin_keys(cfg[group]) or list(cfg[group]) for group in PLUGIN_GROUPS}


def _overrides(command, base: list[str], values: dict[str, Any], is_object: bool) -> list[str]:
    """``values`` as dotted overrides: bare names are looked up in the optimizer's and the problem's keys."""
    from harness.preflight import top_level_keys

    dotted = {k: v for k, v in values.items() if "." in k or k in top_level_keys()}
    bare = {k: v for k, v in values.items() if k not in dotted}
    if bare:
        keys = _plugin_keys(command, base)
        allowed = [g for g in PLUGIN_GROUPS if not (g == "optimizer" and is_object)]
        for name, value in bare.items():
            groups = [g for g in allowed if name in keys[g]]
            if len(groups) > 1:
                raise ConfigError(name, f"both the problem and the optimizer have this key; name it as "
                                        f"problem.{name} or optimizer.{name}")
            if not groups:  # misspelled: the group with the closest key names it, as the command line does
                closest = [(difflib.SequenceMatcher(None, name, k).ratio(), g) for g in allowed for k in keys[g]]
                groups = [max(closest)[1] if closest else allowed[-1]]
            dotted[f"{groups[0]}.{name}"] = value
    if is_object and any(k.startswith("optimizer.") for k in dotted):
        raise ConfigError("optimizer", "the optimizer is an object: set its values on the object, not as keys")
    return [*base, *(f"{key}={_value_text(value)}" for key, value in dotted.items())]


def _prepare(optimizer, problem: str, values: dict, overrides: Iterable[str], config_dirs, launch_dir: Path):
    """The :class:`harness.preflight.Command`, the fixed overrides, the optimizer's name and object."""
    from harness.preflight import Command

    is_object = not isinstance(optimizer, str)
    if is_object and not callable(getattr(optimizer, "minimize", None)):
        raise ConfigError("optimizer", f"{type(optimizer).__name__} has no minimize(problem, rng) method")
    base = [f"problem={problem}", *([] if is_object else [f"optimizer={optimizer}"]), *overrides,
            f"launch_dir={launch_dir}"]
    command = Command(overrides=[], config_dirs=[str(d) for d in config_dirs])
    fixed = _overrides(command, base, values, is_object)
    name = type(optimizer).__name__.lower() if is_object else optimizer
    return command, fixed, name, optimizer if is_object else None


def _job_config(command, job: list[str], optimizer_object):
    """The composed, checked config of one job (with an object's node in place of the optimizer's)."""
    from omegaconf import OmegaConf, open_dict

    from harness.preflight import check_config, compose_job
    from harness.runner import build
    from harness.schema import validate_top

    cfg = compose_job(command, job)
    if optimizer_object is None:
        check_config(cfg)
    else:
        validate_top(cfg)
        build(cfg.problem, "problem", cfg.hydra.runtime.choices.get("problem"))
        with open_dict(cfg):
            cfg.optimizer = OmegaConf.create(object_node(optimizer_object))
    choices = dict(cfg.hydra.runtime.choices)
    with open_dict(cfg):
        del cfg["hydra"]
    return cfg, choices


def _spec(choices: dict, optimizer_name: str, output_dir: Path, overrides: list[str]):
    from harness.runner import JobSpec

    kept = [o for o in overrides if not o.startswith("launch_dir=")]
    return JobSpec(choices.get("problem", "?"), optimizer_name, Path(output_dir), kept)


def _stamp() -> str:
    now = time.time()
    return time.strftime("%Y-%m-%d_%H-%M-%S", time.localtime(now)) + f".{int(now % 1 * 1e6):06d}"


def run(
    optimizer: Any = "ncmogwo", problem: str = "bearing_only", seed: int = 0, *, out: str | Path | None = None,
    overrides: Iterable[str] = (), config_dirs: Iterable[str | Path] = (), progress: bool = False, **values: Any,
) -> Run:
    """Run one job as ``python -m harness optimizer=... problem=... seed=...`` does and return its :class:`Run`.

    ``out`` is the job's folder (default ``results/runs/<problem>/<optimizer>/<time>`` under the current
    directory); ``progress`` shows the episode's bar on a terminal. A config error raises
    :class:`~harness.checks.ConfigError` before anything is written; a failing job returns a ``failed`` run
    whose ``error`` says why (as the command line records it).
    """
    from harness.progress import terminal_progress
    from harness.runner import run_once

    launch = Path.cwd()
    command, fixed, name, obj = _prepare(optimizer, problem, values, overrides, config_dirs, launch)
    cfg, choices = _job_config(command, [*fixed, f"seed={seed}"], obj)
    output_dir = Path(out) if out else launch / "results" / "runs" / choices["problem"] / name / _stamp()
    spec = _spec(choices, name, output_dir, [*fixed, f"seed={seed}"])
    outcome = run_once(cfg, spec, terminal_progress(progress), resume=False, optimizer=copy.deepcopy(obj))
    if outcome.status == "claimed":
        raise RuntimeError(f"{output_dir} is claimed by a running job")
    return _run(output_dir, outcome)


def _run(output_dir: Path, outcome) -> Run:
    """The job's :class:`Run` with its record as written (NaN as ``null``, as every reader sees it)."""
    from harness.records import RECORD_NAME, read_record

    written = read_record(output_dir / RECORD_NAME) if (output_dir / RECORD_NAME).exists() else None
    if written is not None:
        written.pop("path", None)
    return Run(written or outcome.record or {}, output_dir, outcome.status)


def _job_dir_name(job: list[str]) -> str:
    """The job's folder name as Hydra's ``override_dirname`` makes it (run-only keys left out), so that a
    Python sweep and a command-line sweep into one folder share their jobs."""
    from harness.schema import override_dirname_exclusions

    excluded = set(override_dirname_exclusions())
    return ",".join(sorted(o for o in job if o.split("=", 1)[0].lstrip("+") not in excluded))


def sweep(
    optimizer: Any = "ncmogwo", problem: str = "bearing_only", seeds: Iterable[int] = range(3), *,
    grid: dict[str, Iterable[Any]] | None = None, out: str | Path | None = None, resume: bool = True,
    report: dict | None = None, overrides: Iterable[str] = (), config_dirs: Iterable[str | Path] = (), **values: Any,
) -> Sweep:
    """Run every seed (and every point of ``grid``: ``{"problem.theta0": [15, 30]}``) as a multirun does: jobs
    in ``out`` (default ``results/multirun/<time>``) named as Hydra names them, finished jobs skipped when
    ``resume``, each job claimed, progress shown, then the summary tables (``report``: ``by``, ``metrics``,
    ``control``, ``reference``, as in ``conf/config.yaml``) written and printed. Every job's config is checked
    before the first one runs.
    """
    from harness import ledger
    from harness.progress import SweepProgress
    from harness.runner import job_line, run_once
    from harness.multirun import finish

    launch = Path.cwd()
    command, fixed, name, obj = _prepare(optimizer, problem, values, overrides, config_dirs, launch)
    sweep_dir = Path(out) if out else launch / "results" / "multirun" / _stamp()
    axes = [[f"{key}={_value_text(v)}" for v in values_] for key, values_ in (grid or {}).items()]
    shown = [o for o in fixed if not o.startswith(("launch_dir=", "optimizer="))] + [f"optimizer={name}"]
    jobs = [[*point, f"seed={seed}"] for point in itertools.product(*axes) for seed in seeds]
    configs = [_job_config(command, [*fixed, *job], obj) for job in jobs]  # every job checked before any runs
    sweep_id = ledger.new_sweep_id()
    watch = SweepProgress(sweep_dir, sweep_id, len(jobs))
    runs = []
    for job, (cfg, choices) in zip(jobs, configs):
        job_dir = sweep_dir / _job_dir_name([*shown, *job])
        spec = _spec(choices, name, job_dir, [*shown, *job])
        outcome = run_once(cfg, spec, resume=resume, sweep_id=sweep_id, optimizer=copy.deepcopy(obj))
        line = job_line(outcome, spec, cfg.seed)
        error = (outcome.record or {}).get("error") if outcome.status == "failed" else None
        ledger.note(sweep_dir, sweep_id, job_dir.name, outcome.status, line, error)
        runs.append(_run(job_dir, outcome))
    settings = {"by": ["problem", "optimizer"], **(report or {})}
    _, summary = finish(sweep_dir, sweep_id, watch.stop(), len(jobs), settings)
    table = ""
    if summary is not None:
        from harness.report import to_text

        table = to_text(summary)
    return Sweep(sweep_dir, runs, summary, table)
