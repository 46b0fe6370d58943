"""The verdicts of an earlier publication of REPRODUCTION.md (problems/bearing_only/paper/earlier.py): the kept
file is what its command makes from that commit's text, and the changes section names exactly the claims whose
verdict turned."""

import json
import subprocess
from pathlib import Path

import pytest

from problems.bearing_only.paper import REPO
from problems.bearing_only.paper.claims import Claim
from problems.bearing_only.paper.earlier import EARLIER, changes_section, load, parse


def test_the_kept_verdicts_are_the_publications_own_text_parsed():
    kept = load()
    shown = subprocess.run(["git", "show", f"{kept['commit']}:REPRODUCTION.md"], cwd=REPO, capture_output=True,
                           text=True)
    if shown.returncode:
        pytest.skip(f"commit {kept['commit']} is not in this clone ({shown.stderr.strip()})")
    assert {"commit": kept["commit"], "date": kept["date"], **parse(shown.stdout)} == kept
    assert len(kept["verdicts"]) == 26 and {v["verdict"] for v in kept["verdicts"]} == {"holds", "does not hold"}


def test_parse_reads_the_committed_reproduction():
    parsed = parse((REPO / "REPRODUCTION.md").read_text(encoding="utf-8"))
    assert set(parsed["seeds"]) == {"default", "literal"}
    claims = {v["claim"] for v in parsed["verdicts"]}
    assert "table2: closed loop has lower position error than open loop (11.67 vs 14.71 m)" in claims
    assert {v["reading"] for v in parsed["verdicts"]} == {"default", "literal"}


def _claim(statement: str, holds: bool | None) -> Claim:
    return Claim("table5", statement, holds, "evidence")


def test_changes_section_names_turned_and_new_claims_only():
    earlier = {"commit": "abc1234", "date": "2026-01-01", "seeds": {"default": "table5: sqp 3"},
               "verdicts": [{"claim": "table5: a", "reading": "default", "verdict": "holds"},
                            {"claim": "table5: b", "reading": "default", "verdict": "holds"}]}
    claims = {"table5": {"default": [_claim("a", True), _claim("b", False), _claim("c", None)]}}
    lines = changes_section(claims, ["default"], earlier)
    text = "\n".join(lines)
    assert "- table5: b (`default`): holds → **does not hold**" in lines
    assert "table5: a" not in text
    assert "- table5: c (`default`): **not judged**" in lines
    assert "abc1234" in text and "table5: sqp 3" in text and lines[-1] == ""
    unchanged = changes_section({"table5": {"default": [_claim("a", True)]}}, ["default"], earlier)
    assert "- none" in unchanged
    assert changes_section(claims, ["default"], None) == []


def test_the_kept_file_ships_with_the_package():
    assert EARLIER.parent.name == "paper" and json.loads(EARLIER.read_text(encoding="utf-8"))["verdicts"]
    assert '"*.json"' in (REPO / "pyproject.toml").read_text(encoding="utf-8")
