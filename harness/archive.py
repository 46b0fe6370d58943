"""``python -m harness.archive add DIR | list | verify PART | rehash``: the command of the archive of published runs
(:mod:`harness.results.archive`, docs/archive.md), ``verify``, which reruns archived runs and compares them, and
``rehash``, which gives archived runs the config hashes their jobs record now.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from harness.results.archive import (
    ARCHIVE_DIR, ArchiveError, add, arm_id, arm_label, default_archive, find_part, finite, holdings, part_dirs,
    read_part, read_part_file, rehash, seed_text, size_bytes,
)
from harness.results.records import config_hash


# --------------------------------------------------------------------------------------------- verify
def rerun(record: dict, out_dir: Path) -> dict:
    """Run an archived run again, from its overrides, into ``out_dir``; returns the new record. Raises
    :class:`ArchiveError` when its overrides no longer compose to its config (the configs changed)."""
    from harness.config import compose
    from harness.running.runner import JobSpec, job_config, run_job

    overrides = list(record["overrides"])
    cfg = compose(overrides)
    config = job_config(cfg)
    if config_hash(config) != record["config_hash"]:
        from harness.results.records import flatten

        now, then = flatten(config), flatten(record["config"])
        key = next((k for k in sorted(set(now) | set(then)) if now.get(k, "(unset)") != then.get(k, "(unset)")), "?")
        raise ArchiveError(f"{record['optimizer']} seed {record['seed']}: its overrides compose another config now "
                           f"({key} = {now.get(key, '(unset)')} now, {then.get(key, '(unset)')} archived)")
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    return run_job(cfg, JobSpec(record["problem"], record["optimizer"], Path(out_dir), overrides))


def compare_metrics(archived: dict, fresh: dict, rtol: float) -> tuple[str, str]:
    """``("identical" | "close" | "differs", detail)``: a rerun's metrics against the archived ones; ``close``
    when not every metric is equal but every headline metric the problem declares is within ``rtol`` (relative,
    or absolute below 1). A closed loop rerun on another math library drifts: one flipped discrete choice
    (a front member, a TCM rank) changes the rest of the flight, so only the headline results are held."""
    declared = (archived.get("declarations") or {}).get("metrics") or {}
    headline = [name for name, info in declared.items() if info.get("headline")] or list(archived["metrics"])
    first, worst, detail = "", 0.0, ""
    for name, value in archived["metrics"].items():
        new = finite((fresh.get("metrics") or {}).get(name))
        if value == new:
            continue
        first = first or f"{name} = {new} now, {value} archived"
        if name not in headline:
            continue
        if value is None or new is None:
            return "differs", f"{name} = {new} now, {value} archived"
        gap = abs(new - value) / max(abs(value), 1.0)
        if gap >= worst:
            worst, detail = gap, f"{name} = {new:.6g} now, {value:.6g} archived"
    if not first:
        return "identical", ""
    return ("close" if worst <= rtol else "differs"), detail or first


def verify(part_dir: Path, seeds: int = 1, arms: list[str] | None = None, rtol: float = 0.05,
           out_dir: Path | None = None, max_arms: int | None = None):
    """Rerun the first ``seeds`` archived seeds of each arm (whose optimizer is in ``arms``, if given; the
    first ``max_arms`` arms) and compare; yields (arm, seed, verdict, detail) as each run ends. Verdicts:
    :func:`compare_metrics`'s, ``stale`` (the problem declares another version now), ``config changed``,
    ``failed``."""
    chosen: dict[str, list[dict]] = {}
    varied = read_part_file(part_dir)["fingerprint"]["varied"]
    for record in sorted(read_part(part_dir), key=lambda r: int(r["seed"])):
        if arms and record["optimizer"] not in arms:
            continue
        label = arm_label(record, varied)
        if max_arms is not None and label not in chosen and len(chosen) >= max_arms:
            continue
        members = chosen.setdefault(label, [])
        if len(members) < seeds:
            members.append(record)
    scratch = Path(out_dir or tempfile.mkdtemp(prefix="harness-verify-"))
    for label, members in chosen.items():
        for record in members:
            try:
                fresh = rerun(record, scratch / f"{arm_id(record)}-{record['seed']}")
            except ArchiveError as err:
                yield label, record["seed"], "config changed", str(err)
                continue
            if fresh["status"] != "ok":
                yield label, record["seed"], "failed", str(fresh.get("error"))
                continue
            version = (fresh.get("declarations") or {}).get("version")
            if version != (record.get("declarations") or {}).get("version"):
                yield label, record["seed"], "stale", (f"the problem is at version {version} now, the archive at "
                                                       f"{record['declarations'].get('version')}: add new runs")
                continue
            yield (label, record["seed"], *compare_metrics(record, fresh, rtol))


# --------------------------------------------------------------------------------------------- command line
def main(argv: list[str] | None = None) -> int:
    """``python -m harness.archive add DIR [--part NAME]`` | ``list`` | ``verify PART`` | ``rehash [PART ...]``
    (each with ``--archive DIR``)."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(prog="python -m harness.archive", description=__doc__.splitlines()[0].split(": ", 1)[-1])
    parser.add_argument("--archive", type=Path, help=f"the archive folder (default: {ARCHIVE_DIR})")
    commands = parser.add_subparsers(dest="command", required=True)
    adding = commands.add_parser("add", help="add a folder's ok records (atomic; runs already there are skipped)")
    adding.add_argument("source", type=Path, help="a run, sweep or results folder")
    adding.add_argument("--part", help="the part to add to (default: <reading>/<experiment> of each record)")
    commands.add_parser("list", help="every part with its fingerprint, arms and seeds held")
    checking = commands.add_parser("verify", help="rerun a few archived runs of a part and compare their metrics")
    checking.add_argument("part", help="a part, as list prints it")
    checking.add_argument("--seeds", type=int, default=1, help="seeds per arm (the lowest; default 1)")
    checking.add_argument("--optimizers", nargs="+", help="only the arms of these optimizers")
    checking.add_argument("--rtol", type=float, default=0.05,
                          help="a rerun within this relative gap on every metric is 'close' (default 0.05)")
    renaming = commands.add_parser("rehash", help="give archived runs the config hash their jobs record now "
                                                  "(an int given for a float parameter: recorded as the float)")
    renaming.add_argument("parts", nargs="*", help="parts, as list prints them (default: every part)")
    args = parser.parse_args(argv)
    archive = Path(args.archive or default_archive())
    try:
        if args.command == "rehash":
            for part_dir in [find_part(name, archive) for name in args.parts] or part_dirs(archive):
                moved = rehash(part_dir)
                print(f"{read_part_file(part_dir)['name']}: " +
                      (f"{moved} run(s) under the config hash their jobs record now" if moved else "up to date"))
            return 0
        if args.command == "add":
            if not args.source.exists():
                raise ArchiveError(f"{args.source}: no such folder")
            for name, added, there, supplemented in add(args.source, archive, args.part):
                more = f" ({supplemented} given the metrics measured since)" if supplemented else ""
                print(f"{name}: added {added} run(s), {there} already there{more}")
            print(f"archive: {archive} ({size_bytes(archive) / 1e6:.1f} MB)")
            return 0
        if args.command == "verify":
            verdicts = []
            for label, seed, verdict, detail in verify(find_part(args.part, archive), args.seeds, args.optimizers,
                                                        args.rtol):
                verdicts.append(verdict)
                print(f"{label} seed {seed}: {verdict}" + (f" ({detail})" if detail else ""), flush=True)
            bad = [v for v in verdicts if v not in ("identical", "close")]
            print(f"{len(verdicts)} rerun(s): {verdicts.count('identical')} identical, {verdicts.count('close')} "
                  f"within {args.rtol:g}, {len(bad)} not")
            return 1 if bad or not verdicts else 0
        dirs = part_dirs(archive)
        if not dirs:
            print(f"no parts in {archive}")
        for part_dir in dirs:
            info = read_part_file(part_dir)
            print_ = info["fingerprint"]
            varied = f", varies {', '.join(print_['varied'])}" if print_["varied"] else ""
            print(f"{info['name']}: problem {print_['problem']} version {print_['version']}{varied}; "
                  f"{sum(b['runs'] for b in info['batches'])} runs in {len(info['batches'])} batch(es)")
            for label, (seeds, cpu_s) in holdings(part_dir).items():
                cost = f"; {cpu_s:.3g} s of CPU a run (median)" if cpu_s == cpu_s else ""
                print(f"  {label}: {seed_text(seeds)}{cost}")
        print(f"archive: {archive} ({size_bytes(archive) / 1e6:.1f} MB)")
        return 0
    except ArchiveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    import signal
    import sys

    if hasattr(signal, "SIGPIPE"):  # `... | head` ends the listing quietly, as it does any Unix tool's
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.exit(main())
