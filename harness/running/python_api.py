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

import contextlib
import copy
import difflib
import inspect
import sys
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
    """A sweep's folder, its jobs (in job order; those a parallel launcher ran in other processes as they ended;
    ``status`` says ``ok``, ``failed``, ``skipped`` or ``claimed``), and the summary of its folder (what
    ``summary.csv`` holds) with the table printed for it."""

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
    from harness.running.preflight import compose_job
    from harness.config.schema import plugin_keys

    cfg = compose_job(command, overrides)
    return {group: plugin_keys(cfg[group]) or list(cfg[group]) for group in PLUGIN_GROUPS}


def _overrides(command, base: list[str], values: dict[str, Any], is_object: bool) -> list[str]:
    """``values`` as dotted overrides: bare names are looked up in the optimizer's and the problem's keys."""
    from harness.running.preflight import top_level_keys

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
    """The :class:`harness.running.preflight.Command`, the fixed overrides, the optimizer's name and object."""
    from harness.running.preflight import Command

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
    """The composed, checked config of one job (with an object's node in place of the optimizer's), its
    choices, and the problem and optimizer the check built."""
    from omegaconf import OmegaConf, open_dict

    from harness.running.preflight import check_config, compose_job

    cfg = compose_job(command, job)
    problem, optimizer = check_config(cfg, optimizer_object=optimizer_object)
    choices = dict(cfg.hydra.runtime.choices)
    with open_dict(cfg):
        del cfg["hydra"]
        if optimizer_object is not None:
            cfg.optimizer = OmegaConf.create(object_node(optimizer_object))
    return cfg, choices, problem, optimizer


def _spec(choices: dict, optimizer_name: str, output_dir: Path, overrides: list[str]):
    from harness.running.runner import JobSpec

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
    from harness.running.progress import terminal_progress
    from harness.running.runner import run_once

    launch = Path.cwd()
    command, fixed, name, obj = _prepare(optimizer, problem, values, overrides, config_dirs, launch)
    cfg, choices, built_problem, built_optimizer = _job_config(command, [*fixed, f"seed={seed}"], obj)
    output_dir = Path(out) if out else launch / "results" / "runs" / choices["problem"] / name / _stamp()
    spec = _spec(choices, name, output_dir, [*fixed, f"seed={seed}"])
    outcome = run_once(cfg, spec, terminal_progress(progress), resume=False, problem=built_problem,
                       optimizer=copy.deepcopy(obj) if obj is not None else built_optimizer)
    if outcome.status == "claimed":
        raise RuntimeError(f"{output_dir} is claimed by a running job")
    return _run(output_dir, outcome)


def _run(output_dir: Path, outcome=None, status: str | None = None) -> Run:
    """The job's :class:`Run` with its record as written (NaN as ``null``, as every reader sees it); ``status``
    (a ledger entry's) for a job that ran in another process."""
    from harness.results.records import RECORD_NAME, read_record

    written = read_record(output_dir / RECORD_NAME) if (output_dir / RECORD_NAME).exists() else None
    if written is not None:
        written.pop("path", None)
    if outcome is None:
        return Run(written or {}, output_dir, status or "failed")
    return Run(written or outcome.record or {}, output_dir, outcome.status)


#: the provider of the optimizer configs :func:`sweep` stores for optimizer objects
OBJECT_PROVIDER = "harness.sweep"


def _object_option(optimizer: Any, name: str, config_dirs) -> str:
    """Store the object's config node (:func:`object_node`) as the optimizer option ``name`` in Hydra's
    ConfigStore, so that its sweep is the command line's (``optimizer=NAME`` composes it and names its jobs);
    a config file of that name on the search path would win, so it is refused."""
    from hydra.core.config_store import ConfigStore

    from harness.config import group_options

    store = ConfigStore.instance()
    try:
        ours = store.load(f"optimizer/{name}.yaml").provider == OBJECT_PROVIDER
    except Exception:  # noqa: BLE001 - not stored (Hydra's ConfigLoadError)
        ours = False
    if not ours and name in group_options("optimizer", [str(d) for d in config_dirs]):
        raise ConfigError("optimizer", f"an optimizer config named {name} exists on the search path, and the object's "
                                       f"class {type(optimizer).__name__} would name its jobs alike: rename the class")
    store.store(group="optimizer", name=name, node=object_node(optimizer), provider=OBJECT_PROVIDER)
    return name


@contextlib.contextmanager
def _as_command(argv: list[str]):
    """Run Hydra's app with ``argv`` as its command line (``hydra.main`` reads ``sys.argv``), and leave the
    process's root logger as it found it (Hydra configures logging for the sweep and for each job)."""
    import logging

    saved, root = sys.argv, logging.getLogger()
    handlers, level = root.handlers[:], root.level
    sys.argv = argv
    try:
        yield
    finally:
        sys.argv = saved
        for handler in root.handlers[:]:
            if handler not in handlers:
                root.removeHandler(handler)
                handler.close()
        for handler in handlers:
            if handler not in root.handlers:
                root.addHandler(handler)
        root.setLevel(level)


def sweep(
    optimizer: Any = "ncmogwo", problem: str = "bearing_only", seeds: Iterable[int] = range(3), *,
    grid: dict[str, Iterable[Any]] | None = None, out: str | Path | None = None, resume: bool = True,
    report: dict | None = None, overrides: Iterable[str] = (), config_dirs: Iterable[str | Path] = (), **values: Any,
) -> Sweep:
    """Run every seed (and every point of ``grid``: ``{"problem.theta0": [15, 30]}``) as a multirun: the same
    Hydra multirun as ``python -m harness ... -m``, in this process, so the jobs are named, checked, claimed,
    resumed (finished jobs skipped when ``resume``), shown and tabled as the command line's. The jobs go into
    ``out`` (default ``results/multirun/<time>``); the summary tables (``report``: ``by``, ``metrics``,
    ``control``, ``reference``, as in ``conf/config.yaml``) are written and printed. Every job's config is
    checked before the first one runs; a bad one raises :class:`~harness.checks.ConfigError`. An optimizer
    object is stored as an option of the optimizer group named after its class (lower case).
    """
    from harness.running import app
    from harness.config import _searchpath
    from harness.running.ledger import new_sweep_id
    from harness.running.multirun import SweepRun
    from harness.running.preflight import Command, check_command

    launch = Path.cwd()
    config_dirs = [str(d) for d in config_dirs]
    command, fixed, name, obj = _prepare(optimizer, problem, values, overrides, config_dirs, launch)
    if obj is not None:
        _object_option(obj, name, config_dirs)
    # the optimizer after the fixed values, as the records' overrides have always listed it
    fixed = [o for o in fixed if not o.startswith("optimizer=")] + [f"optimizer={name}"]
    seeds = list(seeds)
    swept = [f"{key}={','.join(_value_text(v) for v in values_)}" for key, values_ in (grid or {}).items()]
    swept.append("seed=" + (",".join(_value_text(s) for s in seeds) if seeds else "range(0)"))
    settings = [f"report.{key}={_value_text(value)}" for key, value in (report or {}).items()]
    args = [*fixed, *settings, *([] if resume else ["resume=false"]), f"sweep_id={new_sweep_id()}", *swept,
            *([f"hydra.sweep.dir={out}"] if out else [])]
    check_command(Command(overrides=args, multirun=True, config_dirs=config_dirs))
    with SweepRun(optimizer=obj) as run, _as_command(["harness", "-m", *_searchpath(config_dirs), *args]):
        app.task()
    if run.error is not None:
        raise run.error
    table = ""
    if run.summary is not None:
        from harness.report import to_text

        table = to_text(run.summary)
    runs = [_run(path, outcome) for path, outcome in run.runs]
    here = {path.name for path, _ in run.runs}  # then the jobs a launcher ran in other processes, as they ended
    runs += [_run(run.sweep_dir / e["job"], status=e["status"]) for e in run.entries if e["job"] not in here]
    return Sweep(Path(out) if out else run.sweep_dir, runs, run.summary, table)
