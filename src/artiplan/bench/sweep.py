"""A journaled sweep: the options every sweep takes, its planners, and running its tasks.

Runs go through the runner into ``results.csv`` (one record per run, fsynced at once),
skipping what the journal already holds; ``bench paper``, ``cap`` and ``teriyaki`` are
sweeps (docs/how-to/reproduce-paper.md).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from artiplan.bench.experiments import instance_name, optimum_key, tasks_for
from artiplan.bench.journal import COLUMNS, Journal, done_keys
from artiplan.bench.options import CommandPlannerOptions, SweepOptions
from artiplan.bench.progress import Progress
from artiplan.bench.records import RunRecord
from artiplan.bench.runner import execute
from artiplan.bench.spec import RunKey, Task
from artiplan.engines.protocol import Status
from artiplan.errors import InputError

if TYPE_CHECKING:
    from artiplan.engines.command import NamedCommand
    from artiplan.engines.protocol import Availability

#: The journals a sweep writes in its output directory.
JOURNALS = ("results.csv", "optima.csv")


def check_sweep(options: SweepOptions) -> int:
    """Validate the shared options before anything is written; returns the job count."""
    if options.timeout is not None and options.timeout <= 0:
        raise InputError(f"--timeout must be positive, got {options.timeout:g}")
    if options.retry_errors and not options.resume:
        raise InputError("--retry-errors needs --resume")
    if options.resume and options.force:
        raise InputError("--resume keeps the earlier runs and --force discards them: give one")
    jobs = options.jobs if options.jobs is not None else (os.cpu_count() or 1)
    if jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {jobs}")
    output = options.output
    if output.exists() and not output.is_dir():
        raise InputError("output path exists and is not a directory", file=str(output))
    if not output.parent.exists():
        raise InputError("parent directory does not exist", file=str(output))
    earlier = [name for name in JOURNALS if (output / name).exists()]
    if earlier and not (options.resume or options.force):
        raise InputError(f"holds an earlier sweep's {earlier[0]}: add --resume to keep its runs "
                         "and do only the missing ones, or --force to start over",
                         file=str(output))
    if options.dask:
        from artiplan.bench.runner import check_dask

        check_dask(options.dask)
    return jobs


def named_planners(options: CommandPlannerOptions) -> dict[str, NamedCommand]:
    """The named command planners of ``--planner-cmd NAME=…`` (a bench has no use for the
    unnamed ``command`` template: every planner of a sweep is a column of its own)."""
    from artiplan.engines.command import command_options
    from artiplan.engines.registry import planner_names

    commands = command_options(options.planner_cmd, options.plan_glob, planner_names())
    if commands.template is not None or commands.plan_glob is not None:
        raise InputError("--planner-cmd and --plan-glob take NAME=… in a benchmark, e.g. "
                         "--planner-cmd probe='probe -d {domain} -i {problem} -o {plan}'")
    return commands.named


def planner_options(named: Mapping[str, NamedCommand]) -> dict[str, tuple[tuple[str, str], ...]]:
    """Each named planner's registry options, as a Task carries them."""
    return {name: command.options() for name, command in named.items()}


def availability(name: str, named: Mapping[str, NamedCommand]) -> Availability:
    """Whether registry planner or named command planner ``name`` can run here."""
    from artiplan.engines.availability import planner_availability
    from artiplan.engines.registry import create

    if name in named:
        return create(name, **dict(named[name].options())).availability()
    return planner_availability(name)


def check_known(requested: Sequence[str], option: str = "--planners",
                named: Iterable[str] = ()) -> None:
    """Every name in ``requested`` is a registered or named planner, and there is one."""
    from artiplan.engines.registry import planner_names

    known = [*planner_names(), *named]
    unknown = [p for p in requested if p not in known]
    if unknown:
        raise InputError(f"{option}: unknown planner(s) {', '.join(unknown)} "
                         f"(known: {', '.join(known) or 'none'})")
    if not requested:
        raise InputError(f"{option} is empty")


def resolve_planners(requested: tuple[str, ...] | None, default: tuple[str, ...],
                     log: TextIO, named: Mapping[str, NamedCommand] | None = None
                     ) -> tuple[str, ...]:
    """The planners to run: those requested (all must exist and be usable here; ``named``
    command planners too), or the defaults that are registered and usable (the others are
    named on ``log``)."""
    from artiplan.engines.availability import planner_availability
    from artiplan.engines.registry import planner_names

    named = named or {}
    known = planner_names()
    if requested is None:
        chosen = []
        for name in default:
            verdict = planner_availability(name) if name in known else None
            if verdict is not None and verdict.usable:
                chosen.append(name)
            else:
                why = "not registered" if verdict is None else verdict.reason
                log.write(f"artiplan bench: skipping planner {name}: {why}\n")
        if not chosen:
            raise InputError(f"none of the default planners can run ({', '.join(default)})")
        # A planner defined with --planner-cmd NAME=… is meant to run.
        return (*chosen, *(name for name in named if name not in chosen))
    check_known(requested, named=named)
    for name in requested:
        verdict = availability(name, named)
        if not verdict.usable:
            raise InputError(f"planner {name} cannot run here: {verdict.reason}")
    return requested


@dataclass(frozen=True, slots=True)
class SweepStart:
    """What a sweeping suite starts from: its worker count, its planners, and each named
    command planner's registry options (as a :class:`Task` carries them)."""

    jobs: int
    planners: tuple[str, ...]
    options: dict[str, tuple[tuple[str, str], ...]]


def start_sweep(options: SweepOptions, default: tuple[str, ...], log: TextIO) -> SweepStart:
    """Check the options every sweep shares (before anything is written) and choose the
    planners: those of ``--planners``, or the usable ones of ``default``."""
    jobs = check_sweep(options)
    named = named_planners(options)
    planners = resolve_planners(options.planners, default, log, named)
    return SweepStart(jobs, planners, planner_options(named))


def sweep(
    tasks: Sequence[Task],
    path: Path,
    *,
    resume: bool,
    jobs: int,
    dask_address: str | None,
    stream: TextIO,
    label: str,
    columns: Sequence[str] = COLUMNS,
    retry_errors: bool = False,
) -> list[RunRecord]:
    """Run every task whose key is not yet in ``path``; return all records of the journal.

    Each finished run is appended and fsynced at once. Keys already journaled are skipped,
    so a resumed sweep never duplicates a run; ``retry_errors`` also re-runs those that
    ended in ``error`` (a crash, a broken binary), replacing their rows.
    """
    def errored(row: dict[str, str]) -> bool:
        return row["status"] == Status.ERROR.value

    with Journal(path, columns) as journal:
        rows = journal.open(resume=resume, drop=errored if retry_errors else None)
        done = done_keys(rows)
        records = [RunRecord.from_row(row) for row in rows]
        todo = [task for task in tasks if task.key not in done]
        progress = Progress(len(todo), stream, label)
        for record in execute(todo, jobs, dask_address):
            journal.append(record.as_row())
            records.append(record)
            progress.advance(record.solved)
    return records


def sweep_with_optima(
    keys: Sequence[RunKey],
    texts: dict[str, tuple[str, str]],
    output: Path,
    timeout: float,
    options: Mapping[str, tuple[tuple[str, str], ...]] | None = None,
    **common: Any,
) -> list[RunRecord]:
    """Phase 1: one exact run per instance into ``optima.csv``; phase 2: every run of ``keys``
    into ``results.csv``, with the optimum column filled in from phase 1."""
    from artiplan.engines.registry import planner_names

    optimum_keys = list(dict.fromkeys(optimum_key(k) for k in keys))
    if "exact" not in planner_names():  # no exact solver here: the optimum column stays empty
        optimum_keys = []
    optimum_runs = sweep(tasks_for(optimum_keys, texts, timeout), output / "optima.csv",
                         label="optima", **common)
    optima = {instance_name(run.key): run.length for run in optimum_runs
              if run.status is Status.SOLVED and run.length is not None}
    return sweep(tasks_for(keys, texts, timeout, optima, options), output / "results.csv",
                 label="runs", **common)
