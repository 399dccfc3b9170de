"""``artiplan bench planners``: every usable planner on the same instances, as ratios to one.

Instances: ``--seeds`` generated tasks of one model (default conditional, exact variant,
5 joints at 90°). Runs are interleaved (all planners on seed 1, then on seed 2, …) so that
each sees the same machine load, and every run is timed as a whole process
(:mod:`artiplan.bench.measure`). The report gives, per planner, how many it solved and the
medians of CPU seconds, wall seconds, plan length and peak memory, with CPU and wall as
ratios to the ``--reference`` planner's medians in the same run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from artiplan import values
from artiplan.bench.options import CommandPlannerOptions, option

if TYPE_CHECKING:
    from artiplan.bench.records import RunRecord

DEFAULT_PLANNERS = "fd-lama-first,fd-lama,lpg,bfws,siw,builtin,exact"


@dataclass(frozen=True, slots=True)
class PlannersOptions(CommandPlannerOptions):
    """The options of ``bench planners``."""

    model: str = option("conditional", "model of the task (default conditional)",
                        choices=("basic", "conditional"))
    variant: str = option("exact", "formulation variant (default exact)",
                          choices=("exact", "paper"))
    joints: int = option(5, "joints (default 5)", parse=values.count)
    step: int = option(90, "angle step in degrees (default 90)", parse=values.angle_step)
    seeds: int = option(5, "instances, seeds 1..N (default 5)", parse=values.count)
    planners: str = option(DEFAULT_PLANNERS, "comma-separated names")
    reference: str = option("fd-lama-first", "the ratios' denominator")
    cpu_limit: float = option(60.0, "CPU seconds per run", parse=values.seconds)
    output: Path | None = option(None, "also write the report to this file", short="-o",
                                 aliases=("--out",))


def _ratio(value: float | None, reference: float | None) -> str:
    if value is None or not reference:
        return "-"
    return f"{value / reference:.2f}x"


def _fmt(value: float | None, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _row(name: str, runs: Sequence[RunRecord], ref_cpu: float | None,
         ref_wall: float | None) -> str:
    """One table row; an UNSUPPORTED task was never run, so it has no resource figures."""
    from artiplan.bench.stats import median
    from artiplan.engines.protocol import Status

    solved = sum(r.status is Status.SOLVED for r in runs)
    statuses = ",".join(sorted({r.status.value for r in runs}))
    ran = [r for r in runs if r.supported]
    cpu = median([r.cpu for r in ran])
    wall = median([r.wall for r in ran])
    memory = median([r.memory for r in ran])
    length = median([float(r.length) for r in ran if r.length is not None])
    return (
        f"| {name} | {solved}/{len(runs)} | {statuses} | {_fmt(cpu)} "
        f"| {_ratio(cpu, ref_cpu)} | {_fmt(wall)} | {_ratio(wall, ref_wall)} "
        f"| {_fmt(length, 1)} | {_fmt(memory, 0)} |"
    )


def run(options: PlannersOptions, log: TextIO) -> str:
    """Run the planners; returns the table (also written to ``--out``)."""
    import tempfile

    from artiplan.bench.spec import RunKey, Task
    from artiplan.bench.stats import median
    from artiplan.bench.sweep import availability, check_known, named_planners, planner_options
    from artiplan.bench.worker import run_task
    from artiplan.fileio import atomic_write_text
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance, write_instance_files
    from artiplan.instances.size import BENCH_HINT, check_task_size

    named = named_planners(options)
    names = [name.strip() for name in options.planners.split(",") if name.strip()]
    check_known(names, named=named)
    check_known([options.reference], "--reference", named)
    check_task_size(Model(options.model), Variant(options.variant), options.joints,
                    options.step, hint=BENCH_HINT)
    if options.reference not in names:
        names.insert(0, options.reference)
    usable = [name for name in names if availability(name, named).usable]
    options_of = planner_options(named)
    runs: dict[str, list[RunRecord]] = {name: [] for name in usable}
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-planners-") as scratch:
        for seed in range(1, options.seeds + 1):
            instance = generate_instance(Model(options.model), options.joints, options.step,
                                         seed, Variant(options.variant))
            folder = write_instance_files(instance, Path(scratch) / f"seed{seed}")
            domain = (folder / "domain.pddl").read_text(encoding="utf-8")
            problem = (folder / "problem.pddl").read_text(encoding="utf-8")
            for name in usable:
                key = RunKey("planners", options.model, options.variant, options.joints,
                             options.step, seed, name)
                runs[name].append(run_task(Task(key, domain, problem, options.cpu_limit,
                                                options=options_of.get(name, ()))))
    lines = [
        f"# planners: {options.model} ({options.variant}), {options.joints} joints at "
        f"{options.step}°, seeds 1..{options.seeds}, CPU limit {options.cpu_limit:g} s; "
        f"ratios to {options.reference}; every run a whole process",
        "",
        "| planner | solved | statuses | CPU s | CPU ratio | wall s | wall ratio | length | MB |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    ref = runs.get(options.reference, [])
    ref_cpu = median([r.cpu for r in ref])
    ref_wall = median([r.wall for r in ref])
    lines += [_row(name, runs[name], ref_cpu, ref_wall) for name in usable]
    skipped = [name for name in names if name not in usable]
    if skipped:
        lines += ["", f"not usable here: {', '.join(skipped)}"]
    report = "\n".join(lines) + "\n"
    if options.output is not None:
        atomic_write_text(options.output, report)
    return report
