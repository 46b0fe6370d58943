"""The committed archive of published runs (results/archive) still describes the code: archived runs, rerun
from their overrides, give the archived metrics. Bit for bit where the kernels are pinned (harness.running.numerics:
numpy and OpenBLAS on their AVX2 kernels, as on the machines the archive was made on: every x86-64 CPU with AVX2);
elsewhere the headline metrics within 5 % (a closed loop drifts once one discrete choice flips). An undeclared
change of the problem's behaviour fails here; a declared one (a new ``version``) is reported as stale until the
archive has new runs."""

from __future__ import annotations

import pytest

from harness import archive as command
from harness.results import archive as store
from harness.running.numerics import pinned
from tests.conftest import REPO

ARCHIVE = REPO / "results" / "archive"
#: the short runs of the library arms, kept to check them at a CI's cost (docs/archive.md): not the study's
SHORT_ARCHIVE = REPO / "tests" / "archive"
PARTS = [p.relative_to(ARCHIVE).as_posix() for p in store.part_dirs(ARCHIVE)]
SHORT = [p.relative_to(SHORT_ARCHIVE).as_posix() for p in store.part_dirs(SHORT_ARCHIVE)]
CHEAP = ["ncmogwo", "mopso", "moaoa"]
LIBRARY = ["sqp", "nsga2"]
RTOL = 0.05


def _check(part: str, archive=ARCHIVE, **which) -> None:
    expected = {"identical"} if pinned() else {"identical", "close"}
    results = list(command.verify(archive / part, rtol=RTOL, **which))
    assert results, f"{part}: no archived run of {which}"
    bad = [f"{arm} seed {seed}: {verdict} ({detail})" for arm, seed, verdict, detail in results if verdict not in expected]
    assert not bad, "; ".join(bad)


def test_the_archive_holds_parts():
    assert PARTS, f"no archive parts under {ARCHIVE}"


def test_the_archive_holds_every_arm_of_the_study_at_100_seeds():
    """What the archive is published for (docs/archive.md): every arm of every part of both readings."""
    experiments = ("table2", "table3", "fig11", "table5")
    assert sorted(PARTS) == sorted(f"{reading}/{e}" for reading in ("default", "literal") for e in experiments)
    short = {f"{p} {arm}": len(seeds) for p in PARTS for arm, (seeds, _) in store.holdings(ARCHIVE / p).items()
             if seeds != list(range(100))}
    assert not short, f"arms without seeds 0-99: {short}"


@pytest.mark.parametrize("part", PARTS)
def test_one_archived_run_of_each_part_reruns_as_archived(part):
    _check(part, seeds=1, arms=CHEAP, max_arms=1)


@pytest.mark.skipif(not pinned(), reason="a 2-s flight on other kernels is not within 5 %: only bit for bit holds")
@pytest.mark.parametrize("part", SHORT)
def test_a_short_run_of_each_library_arm_reruns_as_archived(part):
    """SQP's and NSGA-II's 2-s runs: a changed library, other kernels or a BLAS on more threads (which give SQP
    other last bits, harness/running/numerics.py) fail here and not only in the slow full-length reruns."""
    _check(part, SHORT_ARCHIVE, seeds=1, arms=LIBRARY)


def test_the_tests_hold_short_runs_of_the_library_arms():
    assert SHORT and {arm.split()[0] for p in SHORT for arm in store.holdings(SHORT_ARCHIVE / p)} >= set(LIBRARY)


@pytest.mark.slow
@pytest.mark.parametrize("part", PARTS)
def test_every_cheap_arm_reruns_as_archived(part):
    _check(part, seeds=2, arms=CHEAP)


@pytest.mark.slow
@pytest.mark.parametrize("part", [p for p in PARTS if p.endswith("/table5")])
def test_each_library_arm_reruns_as_archived(part):
    _check(part, seeds=1, arms=LIBRARY)
