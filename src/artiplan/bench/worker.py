"""Perform one :class:`~artiplan.bench.spec.Task`: plan, re-validate, return its record.

The record is built here, in the worker, so that the parent only journals it. The plan is
checked again with artiplan's validator (README, *Validating plans*), independently of the
planner's own check. The planner is timed as a whole process (:mod:`artiplan.bench.measure`).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from artiplan.bench.records import RunRecord, failed_record
from artiplan.bench.spec import Task
from artiplan.engines.protocol import Limits, PlanResult, Status
from artiplan.usage import peak_memory_mb


def _validate(domain: Path, problem: Path, result: PlanResult) -> bool | None:
    """Whether a returned plan is valid; None when there is none."""
    if result.plan is None:
        return None
    from artiplan.validate import validate_files

    try:
        report = validate_files(domain, problem, result.plan)
    except Exception:  # a crash of the validator is a 'not valid' verdict for the report
        return False
    return report.valid


def limits_for(task: Task) -> Limits:
    """The planner's limits: the CPU cutoff, plus a wall guard against hangs that leaves room
    for a loaded machine (the cutoff is CPU time, as in the paper)."""
    return Limits(
        cpu_seconds=task.cpu_seconds,
        wall_seconds=task.cpu_seconds * 6.0 + 30.0,
        memory_mb=task.memory_mb,
    )


def run_task(task: Task) -> RunRecord:
    """Run the task's planner on its PDDL and return the run's record; never raises."""
    from artiplan.bench.measure import solve_whole_process

    with tempfile.TemporaryDirectory(prefix="artiplan-bench-") as tmp:
        domain = Path(tmp) / "domain.pddl"
        problem = Path(tmp) / "problem.pddl"
        domain.write_text(task.domain_text, encoding="utf-8")
        problem.write_text(task.problem_text, encoding="utf-8")
        try:
            result = solve_whole_process(task.key.planner, domain, problem, limits_for(task),
                                         dict(task.options))
        except Exception as exc:  # a planner bug is a data point, not the end of a sweep
            return failed_record(task, Status.ERROR, f"{type(exc).__name__}: {exc}")
        valid = _validate(domain, problem, result) if result.status is Status.SOLVED else None
        # A run that never started a process (e.g. unsupported) has no figure of its own.
        memory = result.peak_memory_mb or peak_memory_mb(children=True)
        return RunRecord.of(task, result, valid, memory)
