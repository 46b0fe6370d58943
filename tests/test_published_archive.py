"""The archive of published runs (harness.results.archive): add is atomic and idempotent, refuses contradictions and
stale problems; archived runs read back as their records; a comparison joins the archived arms seed by seed."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from harness import archive as command
from harness.results import archive as store
from harness.results.records import read_records, run_table
from harness.results.resultset import against, load
from tests.conftest import checkout_env, run_cli

SHORT = ("problem.duration=2", "problem.front_every=10")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """A two-arm, two-seed table5 sweep of 2 s episodes (20 steps), as the study writes it."""
    root = tmp_path_factory.mktemp("archived")
    result = run_cli("+experiment=table5", "-m", "optimizer=ncmogwo,mopso", "seed=range(2)", *SHORT,
                     f"hydra.sweep.dir={root / 'sweep'}", cwd=root)
    assert result.returncode == 0, result.stdout + result.stderr
    return root


@pytest.fixture
def archived(sweep, tmp_path):
    archive = tmp_path / "archive"
    assert command.main(["--archive", str(archive), "add", str(sweep / "sweep")]) == 0
    return archive


def test_add_is_idempotent_and_list_names_the_part(archived, sweep, capsys):
    capsys.readouterr()
    assert command.main(["--archive", str(archived), "add", str(sweep / "sweep")]) == 0
    assert "default/table5: added 0 run(s), 4 already there" in capsys.readouterr().out
    assert command.main(["--archive", str(archived), "list"]) == 0
    listing = capsys.readouterr().out
    assert "default/table5: problem bearing_only version 1; 4 runs in 1 batch(es)" in listing
    assert "  mopso: 2 (0-1); " in listing and "  ncmogwo: 2 (0-1); " in listing
    cpu = [r["timings"]["cpu_s"] for r in read_records(sweep / "sweep") if r["optimizer"] == "mopso"]
    assert f"  mopso: 2 (0-1); {np.median(cpu):.3g} s of CPU a run (median)" in listing


@pytest.mark.skipif(not hasattr(signal, "SIGPIPE"), reason="no SIGPIPE on this platform")
@pytest.mark.parametrize("module, args", [("harness.archive", ["list"]),
                                          ("harness.report", ["default/table5", "--out", "report"])])
def test_output_piped_into_a_reader_that_stopped_ends_without_a_traceback(archived, tmp_path, module, args):
    """``archive list | head -1``: the reader is gone before the output ends (here, before it starts)."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        done = subprocess.run([sys.executable, "-m", module, *args], stdout=write_end, stderr=subprocess.PIPE,
                              text=True, cwd=tmp_path, env=checkout_env({"HARNESS_ARCHIVE": str(archived)}),
                              timeout=120)
    finally:
        os.close(write_end)
    assert done.stderr == "" and done.returncode == -signal.SIGPIPE


def test_archived_runs_read_back_as_their_records(archived, sweep):
    folder = {(r["config_hash"], r["seed"]): r for r in read_records(sweep / "sweep")}
    part = store.read_part(archived / "default" / "table5")
    assert len(part) == len(folder) == 4
    for record in part:
        original = folder[(record["config_hash"], record["seed"])]
        for key in ("problem", "optimizer", "seed", "status", "config", "config_hash", "metrics", "timings"):
            assert record[key] == original[key], key
        assert sorted(record["overrides"]) == sorted(original["overrides"])
        trace, kept = run_table(original, "trace"), run_table(record, "trace")
        assert list(kept["t"]) == list(trace["t"])  # times exactly
        # the error curves at every step, in half precision
        np.testing.assert_allclose(kept["pos_err"], trace["pos_err"], rtol=1e-3)
        # the figure-only curves every 5th step, the rest missing
        assert kept["x_u"].notna().to_numpy().nonzero()[0].tolist() == list(range(0, len(trace), 5))
        np.testing.assert_allclose(kept["x_u"].dropna(), trace["x_u"].iloc[::5], rtol=1e-3)


def _records_dir(sweep, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(sweep / "sweep", copy)
    return copy


def _edit(path, change):
    record = json.loads(path.read_text())
    change(record)
    path.write_text(json.dumps(record))


def test_a_contradicting_run_is_refused_by_name_and_nothing_is_written(archived, sweep, tmp_path, capsys):
    copy = _records_dir(sweep, tmp_path)
    target = next(copy.glob("*optimizer=mopso,*seed=1/record.json"))
    _edit(target, lambda r: r["metrics"].update(pos_rmse=r["metrics"]["pos_rmse"] + 1.0))
    before = sorted(p.name for p in (archived / "default" / "table5").iterdir())
    capsys.readouterr()
    assert command.main(["--archive", str(archived), "add", str(copy)]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "mopso seed 1" in error and "pos_rmse" in error, error
    assert sorted(p.name for p in (archived / "default" / "table5").iterdir()) == before


def _as_int_then(record):
    """A record as jobs wrote it before an int given for a float parameter was recorded as the float."""
    record["config"]["problem"]["duration"] = int(record["config"]["problem"]["duration"])
    record["config_hash"] = store.config_hash(record["config"])


def test_a_part_archived_with_ints_for_floats_is_rehashed_and_reads_as_the_jobs_record_now(sweep, tmp_path,
                                                                                         monkeypatch, capsys):
    then = _records_dir(sweep, tmp_path)
    for path in then.glob("*/record.json"):
        _edit(path, _as_int_then)
    archive = tmp_path / "archive"
    with monkeypatch.context() as patched:  # an archive made before: add kept the records' config as they were
        patched.setattr(store, "_typed", lambda record: record)
        assert command.main(["--archive", str(archive), "add", str(then)]) == 0
    part = archive / "default" / "table5"
    old = {(r["seed"], r["optimizer"]): r for r in store.read_part(part)}
    assert {type(r["config"]["problem"]["duration"]) for r in old.values()} == {int}
    traces = {key: run_table(record, "trace") for key, record in old.items()}
    batches = sorted(p.name for p in part.glob("*.parquet"))
    capsys.readouterr()
    assert command.main(["--archive", str(archive), "rehash"]) == 0
    assert capsys.readouterr().out == "default/table5: 4 run(s) under the config hash their jobs record now\n"
    assert sorted(p.name for p in part.glob("*.parquet")) == batches  # the batches are not rewritten
    now = {(r["seed"], r["optimizer"]): r for r in store.read_part(part)}
    folder = {(r["seed"], r["optimizer"]): r for r in read_records(sweep / "sweep")}
    for key, record in now.items():
        assert record["config"] == folder[key]["config"] and record["config_hash"] == folder[key]["config_hash"]
        assert record["metrics"] == old[key]["metrics"]
        assert run_table(record, "trace").equals(traces[key])
    assert command.main(["--archive", str(archive), "rehash"]) == 0
    assert capsys.readouterr().out == "default/table5: up to date\n"
    for source in (sweep / "sweep", then):  # runs written either way are the runs archived
        assert command.main(["--archive", str(archive), "add", str(source)]) == 0
        assert "added 0 run(s), 4 already there" in capsys.readouterr().out
    joined = against(load(then), "default/table5", archive)  # the runs of the folder, not again the archived ones
    assert len(joined.records) == 4 and "joined archive part default/table5: 0 run(s)" in joined.notes[-1]
    assert command.main(["--archive", str(archive), "add", str(_more_seeds(sweep, tmp_path))]) == 0
    assert len(store.read_part(part)) == 5 and store.read_part_file(part)["batches"][-1]["id"] == "0001"


def _more_seeds(sweep, tmp_path):
    """One run of the sweep's under another seed, in a folder of its own."""
    more = tmp_path / "more"
    source = next((sweep / "sweep").glob("*optimizer=mopso,*seed=1"))
    shutil.copytree(source, more / source.name)
    _edit(more / source.name / "record.json", _as_seed_7)
    return more


def _as_seed_7(record):
    record.update(seed=7, config={**record["config"], "seed": 7},
                  config_hash=store.config_hash({**record["config"], "seed": 7}))


@pytest.mark.parametrize("change, named", [
    (lambda r: r["config"]["problem"].update(r_safe=60.0), "problem.r_safe = 60.0"),
    (lambda r: r["declarations"].update(version="2"), "problem version 2"),
])
def test_a_run_of_another_problem_is_refused_from_the_part(archived, sweep, tmp_path, capsys, change, named):
    copy = _records_dir(sweep, tmp_path)
    target = next(copy.glob("*optimizer=mopso,*seed=1/record.json"))
    _edit(target, change)
    _edit(target, _as_seed_7)
    for other in copy.glob("*/record.json"):
        if other != target:
            other.unlink()
    capsys.readouterr()
    assert command.main(["--archive", str(archived), "add", str(copy)]) == 2
    assert named in capsys.readouterr().err


def test_a_reader_sees_only_listed_batches(archived):
    part = archived / "default" / "table5"
    shutil.copy(part / "0000.runs.parquet", part / "0001.runs.parquet")  # an add that died before part.json
    (part / ".part.json.x.tmp").write_text("{")
    assert len(store.read_part(part)) == 4


def test_report_against_a_part_pairs_the_new_arm_seed_by_seed(archived, sweep, tmp_path):
    new = tmp_path / "mine"
    result = run_cli("+experiment=table5", "-m", "optimizer=moaoa", "seed=range(1)", *SHORT,
                     f"hydra.sweep.dir={new}", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    env = {"HARNESS_ARCHIVE": str(archived)}
    result = run_cli(str(new), "--against", "default/table5", cwd=tmp_path, module="harness.report", env=env)
    assert result.returncode == 0, result.stderr
    assert "joined archive part default/table5: 2 run(s) of 2 arm(s) at the 1 seed(s)" in result.stderr
    summary = pd.read_csv(new / "summary.csv")
    assert set(summary["optimizer"]) == {"ncmogwo", "mopso", "moaoa"}
    assert set(summary.loc[summary["metric"] == "pos_rmse", "n"]) == {1}


def test_report_against_a_part_refuses_another_problem_and_writes_nothing(archived, tmp_path):
    new = tmp_path / "other"
    result = run_cli("+experiment=table5", "-m", "optimizer=moaoa", "seed=range(1)", *SHORT, "problem.theta0=40",
                     f"hydra.sweep.dir={new}", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    for name in ("summary.csv", "summary.tex"):
        (new / name).unlink(missing_ok=True)
    env = {"HARNESS_ARCHIVE": str(archived)}
    result = run_cli(str(new), "--against", "default/table5", cwd=tmp_path, module="harness.report", env=env)
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0, result.stderr
    assert "problem.theta0 = 40" in result.stderr and "30.0 in archive part default/table5" in result.stderr
    assert not (new / "summary.csv").exists()


def test_a_part_reads_as_a_folder_in_the_report(archived, tmp_path):
    env = {"HARNESS_ARCHIVE": str(archived)}
    result = run_cli("default/table5", "--out", str(tmp_path / "rep"), cwd=tmp_path, module="harness.report", env=env)
    assert result.returncode == 0, result.stderr
    assert set(pd.read_csv(tmp_path / "rep" / "summary.csv")["optimizer"]) == {"ncmogwo", "mopso"}


def test_verify_reruns_archived_runs_identically(archived, capsys):
    capsys.readouterr()
    assert command.main(["--archive", str(archived), "verify", "default/table5", "--optimizers", "mopso"]) == 0
    assert "mopso seed 0: identical" in capsys.readouterr().out


def test_the_study_skips_the_seeds_the_archive_holds(archived):
    from harness.running.study import Sweep, archived_seeds

    held, short, note = archived_seeds(Sweep("table5", "default/table5", ("optimizer=mopso",), 3), list(SHORT), archived)
    assert (held, short, note) == ({0, 1}, set(), None)
    held, short, note = archived_seeds(Sweep("table5", "default/table5", ("optimizer=mopso,sqp",), 2), list(SHORT),
                                       archived)
    assert held == set() == short  # sqp is not archived
    held, short, note = archived_seeds(Sweep("table5", "default/table5", ("optimizer=mopso",), 2),
                                       ["problem.duration=3"], archived)
    assert held == set() and "problem.duration = 3" in note


def test_the_study_reruns_last_the_archived_seeds_without_the_metrics_measured_since(sweep, tmp_path, monkeypatch):
    """A run archived before a metric existed (seed 1 of mopso here, in a batch of its own without its anytime
    quality) is held but short: the study runs it again after the seeds the archive lacks, and the rerun
    supplements it."""
    from harness.running.study import Sweep, archived_seeds
    from problems.bearing_only.paper import study

    def run_of(folder, optimizer, seed):
        return next((p, r) for p in folder.rglob("record.json") for r in [json.loads(p.read_text())]
                    if r["optimizer"] == optimizer and r["seed"] == seed)

    early, rest = (shutil.copytree(sweep / "sweep", tmp_path / name) for name in ("early", "rest"))
    path, record = run_of(early, "mopso", 1)
    for other in [p for p in early.rglob("record.json") if p != path]:
        shutil.rmtree(other.parent)
    record["metrics"] = {k: v for k, v in record["metrics"].items() if not k.startswith("anytime_")}
    assert len(record["metrics"]) < len(run_of(rest, "mopso", 1)[1]["metrics"])
    path.write_text(json.dumps(record))
    shutil.rmtree(run_of(rest, "mopso", 1)[0].parent)
    archive = tmp_path / "archive"
    for folder in (early, rest):
        assert command.main(["--archive", str(archive), "add", str(folder)]) == 0
    mopso = Sweep("table5", "default/table5", ("optimizer=mopso",), 4)
    assert archived_seeds(mopso, list(SHORT), archive) == ({0}, {1}, None)
    monkeypatch.setattr(study, "archived_seeds", lambda sweep, extra: archived_seeds(sweep, extra, archive))
    assert study._unarchived(mopso, list(SHORT)).only_seeds == (2, 3, 1)
    assert command.main(["--archive", str(archive), "add", str(sweep / "sweep")]) == 0  # the rerun, complete
    assert archived_seeds(mopso, list(SHORT), archive) == ({0, 1}, set(), None)


def test_a_chunked_study_advances_every_sweep_in_rounds():
    from harness.running.study import Sweep, chunked

    sweeps = [Sweep("table2", "a", (), 5), Sweep("table5", "b", ("optimizer=sqp",), 3, only_seeds=(1, 2))]
    assert [(s.directory, s.seed_override) for s in chunked(sweeps, 2)] == [
        ("a", "seed=0,1"), ("b", "seed=1,2"), ("a", "seed=2,3"), ("a", "seed=4")]


def test_a_reproduction_report_joins_the_run_folder_with_the_archive(archived, sweep, tmp_path, monkeypatch):
    from problems.bearing_only.paper.runs import StudyRuns

    monkeypatch.setenv("HARNESS_ARCHIVE", str(archived))
    out = tmp_path / "reproduction"
    one = next((sweep / "sweep").glob("*optimizer=mopso,*seed=0"))
    shutil.copytree(one, out / "default" / "table5" / one.name)
    joined = StudyRuns(out).results("default", "table5")
    assert joined.part and len(joined.records) == 4  # the folder's run, and the archive's three others
    assert sum(r.get("archive") is None for r in joined.records) == 1
    alone = StudyRuns(out, archive=False).results("default", "table5")
    assert not alone.part and len(alone.records) == 1
    assert StudyRuns(tmp_path / "empty").results("default", "table5").part  # no folder: the archive alone
