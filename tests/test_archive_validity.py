"""The committed archive of published runs (results/archive) still describes the code: archived runs, rerun
from their overrides, give the archived metrics. Bit for bit where numpy's float64 math is the C library's (as
on the machines the archive was made on, checked as the step-kernel test does); elsewhere the headline metrics
within 5 % (a closed loop drifts once one discrete choice flips). An undeclared change of the problem's
behaviour fails here; a declared one (a new ``version``) is reported as stale until the archive has new runs."""

from __future__ import annotations

import pytest

from harness import archive as command
from harness.results import archive as store
from tests.bearing_only.test_step_kernels import numpy_is_libm
from tests.conftest import REPO

ARCHIVE = REPO / "results" / "archive"
PARTS = [p.relative_to(ARCHIVE).as_posix() for p in store.part_dirs(ARCHIVE)]
CHEAP = ["ncmogwo", "mopso", "moaoa"]
LIBRARY = ["sqp", "nsga2"]
RTOL = 0.05


def _check(part: str, **which) -> None:
    expected = {"identical"} if numpy_is_libm() else {"identical", "close"}
    results = list(command.verify(ARCHIVE / part, rtol=RTOL, **which))
    assert results, f"{part}: no archived run of {which}"
    bad = [f"{arm} seed {seed}: {verdict} ({detail})" for arm, seed, verdict, detail in results if verdict not in expected]
    assert not bad, "; ".join(bad)


def test_the_archive_holds_parts():
    assert PARTS, f"no archive parts under {ARCHIVE}"


@pytest.mark.parametrize("part", PARTS)
def test_one_archived_run_of_each_part_reruns_as_archived(part):
    _check(part, seeds=1, arms=CHEAP, max_arms=1)


@pytest.mark.slow
@pytest.mark.parametrize("part", PARTS)
def test_every_cheap_arm_reruns_as_archived(part):
    _check(part, seeds=2, arms=CHEAP)


@pytest.mark.slow
@pytest.mark.parametrize("part", [p for p in PARTS if p.endswith("/table5")])
def test_each_library_arm_reruns_as_archived(part):
    _check(part, seeds=1, arms=LIBRARY)
