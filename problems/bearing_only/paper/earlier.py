"""The verdicts of an earlier publication of ``REPRODUCTION.md``, and which of today's differ from them.

A reproduction grows: the library arms (SQP, NSGA-II) reach 100 seeds over several sessions, and a verdict judged
on 10 paired seeds can turn at 100. So that each regeneration says what turned, the verdicts of one earlier
publication are kept beside this module (``earlier-verdicts.json``: the publication's commit, date, seeds per
arm and the verdict of every claim under every reading), and ``REPRODUCTION.md`` lists the claims whose verdict
now differs from it. The file is made from that commit's ``REPRODUCTION.md`` by this module's command::

    git show f908284:REPRODUCTION.md | python -m problems.bearing_only.paper.earlier f908284 > \\
        problems/bearing_only/paper/earlier-verdicts.json

so it is the publication's own text, parsed, not a summary of it.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

from problems.bearing_only.paper.claims import Claim

EARLIER = Path(__file__).with_name("earlier-verdicts.json")
_VERDICT = re.compile(r"^\*\*(holds|does not hold|not judged)\*\*")
_SEEDS = re.compile(r"^- `(?P<reading>[^`]+)`: (?P<seeds>.+)$")


def _cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.strip().strip("|").split(" | ")]


def parse(text: str) -> dict:
    """The seeds per arm (``{"default": "table2: ncmogwo 100; ..."}``) and the verdicts (``[{"claim", "reading",
    "verdict"}]``, "not run" where a reading's cell says so) of a ``REPRODUCTION.md``'s text."""
    lines = text.splitlines()
    seeds = {m["reading"]: m["seeds"] for m in map(_SEEDS.match, lines) if m}
    start = lines.index("## The claims under each reading")
    header = next(i for i in range(start, len(lines)) if lines[i].startswith("| claim |"))
    readings = [re.sub(r"^reading `(.+)`$", r"\1", cell) for cell in _cells(lines[header])[1:]]
    verdicts = []
    for line in lines[header + 2:]:
        if not line.startswith("|"):
            break
        claim, *cells = _cells(line)
        for reading, cell in zip(readings, cells):
            found = _VERDICT.match(cell)
            verdicts.append({"claim": claim, "reading": reading, "verdict": found[1] if found else cell})
    return {"seeds": seeds, "verdicts": verdicts}


def load(path: Path = EARLIER) -> dict | None:
    """The earlier publication's verdicts, or ``None`` when none is kept."""
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None


def changes_section(claims: dict[str, dict[str, list[Claim]]], readings: list[str], earlier: dict | None) -> list[str]:
    """Markdown lines (ending in a blank one): every claim whose verdict under a reading differs from
    ``earlier``'s, with both verdicts; the claims that ``earlier`` did not judge are named as new. Empty without
    ``earlier``."""
    if not earlier:
        return []
    then = {(v["claim"], v["reading"]): v["verdict"] for v in earlier["verdicts"]}
    changed, new = [], []
    for name, by_reading in claims.items():
        judged = [(claim, reading) for reading in readings for claim in by_reading.get(reading, [])]
        statements = list(dict.fromkeys(claim.statement for claim, _ in judged))
        for claim, reading in sorted(judged, key=lambda j: statements.index(j[0].statement)):
            key = (f"{name}: {claim.statement}", reading)
            if key not in then:
                new.append(f"- {key[0]} (`{reading}`): **{claim.verdict}**")
            elif then[key] != claim.verdict:
                changed.append(f"- {key[0]} (`{reading}`): {then[key]} → **{claim.verdict}**")
    seeds = "; ".join(f"`{r}`: {s}" for r, s in earlier["seeds"].items() if r in readings)
    lines = [
        f"### Verdicts changed since the publication of {earlier['date']}", "",
        f"Against `REPRODUCTION.md` as committed in {earlier['commit']} (seeds per arm then: {seeds}).", "",
    ]
    lines += (changed or ["- none"]) + [""]
    return lines + (["Claims that publication did not judge:", "", *new, ""] if new else [])


def main(argv: list[str] | None = None) -> int:
    """``git show REV:REPRODUCTION.md | python -m problems.bearing_only.paper.earlier REV``: that publication's
    verdicts as JSON, its commit and date taken from git."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: git show REV:REPRODUCTION.md | python -m problems.bearing_only.paper.earlier REV", file=sys.stderr)
        return 2
    commit, date = subprocess.run(["git", "log", "-1", "--format=%h %cs", argv[0]], capture_output=True, text=True,
                                  check=True).stdout.split()
    print(json.dumps({"commit": commit, "date": date, **parse(sys.stdin.read())}, indent=1, ensure_ascii=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
