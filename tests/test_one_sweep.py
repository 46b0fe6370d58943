"""One way to run a sweep: the command line and :func:`harness.sweep` are the same Hydra multirun (the same
sweeper, launcher, job folders, records and ledger), and the harness reaches Hydra through its public API only
(nothing of Hydra is patched or wrapped, nothing of ``hydra._internal`` imported)."""

from __future__ import annotations

import ast
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import harness

ROOT = Path(__file__).resolve().parent.parent
SOURCES = [*sorted((ROOT / "harness").rglob("*.py")), *sorted((ROOT / "hydra_plugins").rglob("*.py"))]
COUNTS = re.compile(r"sweep \S+: (\d+ jobs, \d+ ok \(\d+ skipped as already done\), \d+ failed.*)")


def _records(folder: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in sorted(folder.glob("*/record.json"))}


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_the_command_line_and_harness_sweep_run_the_same_sweep(cli, monkeypatch, capsys):
    monkeypatch.chdir(cli.cwd)
    args = ("problem=zdt1", "optimizer=nsga2", "optimizer.n_iter=2", "-m", "problem.n_var=5,10", "seed=0,1")
    runs = {}
    for attempt in ("first", "again"):  # the second time every job is skipped as done, in both routes
        out = cli(*args, "hydra.sweep.dir=cli")
        assert out.returncode == 0, out.stderr
        runs[("cli", attempt)] = COUNTS.search(out.stdout).group(1)
        result = harness.sweep("nsga2", problem="zdt1", seeds=[0, 1], grid={"problem.n_var": [5, 10]}, n_iter=2,
                               out="api")
        runs[("api", attempt)] = COUNTS.search(capsys.readouterr().out).group(1)
        assert [run.status for run in result.runs] == ["ok" if attempt == "first" else "skipped"] * 4
    assert runs[("cli", "first")] == runs[("api", "first")] == "4 jobs, 4 ok (0 skipped as already done), 0 failed"
    assert runs[("cli", "again")] == runs[("api", "again")] == "4 jobs, 4 ok (4 skipped as already done), 0 failed"
    from_cli, from_api = _records(cli.cwd / "cli"), _records(cli.cwd / "api")
    # Hydra names the job folders of both routes (its override_dirname, the run-only keys left out)
    assert sorted(from_cli) == sorted(from_api) == sorted(
        f"optimizer.n_iter=2,optimizer=nsga2,problem.n_var={n},problem=zdt1,seed={s}" for n in (5, 10) for s in (0, 1))
    for job, record in from_cli.items():
        assert record["config_hash"] == from_api[job]["config_hash"] and record["config"] == from_api[job]["config"]
        assert record["metrics"] == from_api[job]["metrics"]
    assert [run.path.name for run in result.runs] == [
        f"optimizer.n_iter=2,optimizer=nsga2,problem.n_var={n},problem=zdt1,seed={s}" for n in (5, 10) for s in (0, 1)]
    for route in ("cli", "api"):
        assert (cli.cwd / route / "multirun.yaml").exists() and not (cli.cwd / route / ".harness").exists()


def _private_imports(path: Path) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names = [node.module or ""]
        found += [f"line {node.lineno}: imports {n}" for n in names if n.startswith("hydra._internal")]
        if isinstance(node, (ast.Assign, ast.AugAssign)):  # Hydra's classes changed in place: X.attr = ...
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                if isinstance(target, ast.Attribute) and isinstance(target.value, ast.Name) and target.value.id in (
                        "ConfigStore", "ConfigRepository", "Sweeper", "Launcher", "BasicSweeper", "BasicLauncher",
                        "ConfigLoaderImpl", "Hydra", "GlobalHydra", "Plugins", "OverridesParser"):
                    found.append(f"line {node.lineno}: sets {target.value.id}.{target.attr}")
    return found


def test_the_harness_imports_nothing_private_of_hydra_and_patches_nothing():
    offences = {str(p.relative_to(ROOT)): _private_imports(p) for p in SOURCES}
    assert not {p: o for p, o in offences.items() if o}
    probe = (
        "from hydra.core.config_store import ConfigStore\n"
        "from hydra._internal.config_repository import ConfigRepository\n"
        "from hydra._internal.config_loader_impl import ConfigLoaderImpl\n"
        "from hydra.plugins.sweeper import Sweeper\n"
        "from hydra.plugins.launcher import Launcher\n"
        "def seen():\n"
        "    return {(c.__name__, n): v for c in (ConfigStore, ConfigRepository, ConfigLoaderImpl, Sweeper, Launcher)\n"
        "            for n, v in vars(c).items() if n not in ('_abc_impl', '__slotnames__')}\n"
        "before = seen()\n"
        "import harness, harness.running.app, harness.config, harness.running.preflight, harness.running.python_api, harness.running.sweeper\n"
        "import hydra_plugins.harness_sweeper\n"
        "from harness.config import compose, group_options\n"
        "compose(['problem=zdt1'], with_hydra=True); group_options('optimizer')\n"
        "after = seen()\n"
        "print(sorted(str(k) for k in set(before) | set(after) if before.get(k) is not after.get(k)) or 'SAME')\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "SAME", out.stdout


def _job_files(folder: Path) -> dict[str, str]:
    """Every job's ``.hydra`` files and record fields, the sweep's folder and id taken out."""
    found, sweep_id = {}, re.compile(r"(sweep_id\W+)[0-9a-f]{12}")
    for job in sorted(p for p in folder.iterdir() if (p / ".hydra").is_dir()):
        for name in ("config.yaml", "hydra.yaml", "overrides.yaml"):
            found[f"{job.name}/{name}"] = sweep_id.sub(r"\1ID", (job / ".hydra" / name).read_text().replace(
                str(folder), "SWEEP").replace(f"dir: {folder.name}", "dir: SWEEP").replace(f"dir={folder.name}", "dir=SWEEP"))
        record = json.loads((job / "record.json").read_text())
        found[f"{job.name}/record"] = sweep_id.sub(r"\1ID", json.dumps(
            [record["config_hash"], record["config"], record["metrics"]]))
    return found


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_jobs_alike_but_for_the_seed_get_the_config_hydra_composes(tmp_path, monkeypatch, capsys):
    """The launcher derives a job's config from its seed-alike sibling's (harness.running.sweeper.Reseeding)
    instead of composing it again; the jobs' .hydra files and records are those of composing every job."""
    from harness.running import sweeper

    monkeypatch.chdir(tmp_path)
    derived = []
    derive = sweeper.Reseeding.derive

    def counting(self, template, overrides):
        cfg = derive(self, template, overrides)
        derived.append(cfg is not None)
        return cfg

    def sweep(out):
        harness.sweep("nsga2", problem="zdt1", seeds=[0, 1, 2, 3], grid={"problem.n_var": [5, 7]}, n_iter=2, out=out)

    monkeypatch.setattr(sweeper.Reseeding, "derive", counting)
    sweep("derived")
    assert derived == [True] * 6  # seeds 1-3 of each n_var; seed 0 of each is the sweeper's checked job
    monkeypatch.setattr(sweeper.Reseeding, "derive", lambda self, template, overrides: None)
    sweep("composed")
    assert _job_files(tmp_path / "derived") == _job_files(tmp_path / "composed")
    assert len(_job_files(tmp_path / "derived")) == 8 * 4
    # a derivation that differs from Hydra's composition turns it off for the sweep: every job composed
    monkeypatch.setattr(sweeper.Reseeding, "derive", counting)
    monkeypatch.setattr(sweeper, "_same_config", lambda a, b: False)
    derived.clear()
    sweep("checked")
    assert derived == [True]
    assert _job_files(tmp_path / "checked") == _job_files(tmp_path / "composed")
