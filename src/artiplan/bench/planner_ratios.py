"""``artiplan bench planners``: every usable planner on the same instances, as ratios to one.

Instances: ``--seeds`` generated tasks of one model (default conditional, exact variant,
5 joints at 90°). Runs are interleaved (all planners on seed 1, then on seed 2, …) so that
each sees the same machine load; the report gives, per planner, how many it solved and the
medians of CPU seconds (children's rusage), wall seconds, plan length and peak memory, with
CPU and wall as ratios to the ``--reference`` planner's medians in the same run.
"""

from __future__ import annotations

import statistics
import tempfile
from pathlib import Path
from typing import Any

DEFAULT_PLANNERS = "fd-lama-first,fd-lama,lpg,bfws,siw,builtin,exact"


def add_arguments(parser: Any) -> None:
    """Register the options of ``bench planners``."""
    parser.add_argument("--model", choices=("basic", "conditional"), default="conditional")
    parser.add_argument("--variant", choices=("exact", "paper"), default="exact")
    parser.add_argument("--joints", type=int, default=5, help="joints (default 5)")
    parser.add_argument("--step", type=int, default=90, help="angle step in degrees (default 90)")
    parser.add_argument("--seeds", type=int, default=5, help="instances, seeds 1..N (default 5)")
    parser.add_argument("--planners", default=DEFAULT_PLANNERS, help="comma-separated names")
    parser.add_argument("--reference", default="fd-lama-first", help="the ratios' denominator")
    parser.add_argument("--cpu-limit", type=float, default=60.0, help="CPU seconds per run")
    parser.add_argument("--out", type=Path, default=None, help="also write the report here")


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def _ratio(value: float | None, reference: float | None) -> str:
    if value is None or not reference:
        return "-"
    return f"{value / reference:.2f}x"


def _fmt(value: float | None, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _row(name: str, results: list[Any], ref_cpu: float | None, ref_wall: float | None) -> str:
    """One table row; an UNSUPPORTED task was never run, so it has no resource figures."""
    solved = sum(r.status.value == "solved" for r in results)
    statuses = ",".join(sorted({r.status.value for r in results}))
    runs = [r for r in results if r.status.value != "unsupported"]
    cpu = _median([r.cpu_seconds for r in runs])
    wall = _median([r.wall_seconds for r in runs])
    memory = _median([r.peak_memory_mb for r in runs])
    length = _median([float(len(r.plan)) for r in runs if r.plan is not None])
    return (
        f"| {name} | {solved}/{len(results)} | {statuses} | {_fmt(cpu)} "
        f"| {_ratio(cpu, ref_cpu)} | {_fmt(wall)} | {_ratio(wall, ref_wall)} "
        f"| {_fmt(length, 1)} | {_fmt(memory, 0)} |"
    )


def run(args: Any) -> int:
    """Run the planners, print the table (and write it to ``--out``)."""
    from artiplan.engines.availability import planner_availability
    from artiplan.engines.protocol import Limits, PlanResult
    from artiplan.engines.registry import create
    from artiplan.fileio import atomic_write_text
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance, write_instance_files

    names = [name.strip() for name in args.planners.split(",") if name.strip()]
    if args.reference not in names:
        names.insert(0, args.reference)
    usable = [name for name in names if planner_availability(name).usable]
    limits = Limits(cpu_seconds=args.cpu_limit, wall_seconds=2 * args.cpu_limit + 10)
    results: dict[str, list[PlanResult]] = {name: [] for name in usable}
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-planners-") as scratch:
        for seed in range(1, args.seeds + 1):
            instance = generate_instance(
                Model(args.model), args.joints, args.step, seed, Variant(args.variant)
            )
            folder = write_instance_files(instance, Path(scratch) / f"seed{seed}")
            for name in usable:
                planner = create(name)
                results[name].append(
                    planner.solve(folder / "domain.pddl", folder / "problem.pddl", limits)
                )
    lines = [
        f"# planners: {args.model} ({args.variant}), {args.joints} joints at {args.step}°, "
        f"seeds 1..{args.seeds}, CPU limit {args.cpu_limit:g} s; ratios to {args.reference}",
        "",
        "| planner | solved | statuses | CPU s | CPU ratio | wall s | wall ratio | length | MB |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    ref = results.get(args.reference, [])
    ref_cpu = _median([r.cpu_seconds for r in ref])
    ref_wall = _median([r.wall_seconds for r in ref])
    for name in usable:
        lines.append(_row(name, results[name], ref_cpu, ref_wall))
    skipped = [name for name in names if name not in usable]
    if skipped:
        lines += ["", f"not usable here: {', '.join(skipped)}"]
    report = "\n".join(lines) + "\n"
    print(report, end="")
    if args.out is not None:
        atomic_write_text(args.out, report)
    return 0
