"""Perform one :class:`~artiplan.bench.spec.Task`: plan, re-validate, return its record.

The record is built here, in the worker, so that the parent only journals it. The plan is
checked again with artiplan's validator (docs/how-to/validate.md), or with the real VAL
when the task says so (its final value becomes the record's ``cost`` column), independently
of the planner's own check. The planner is timed as a whole process
(:mod:`artiplan.bench.measure`).
"""

from __future__ import annotations

import dataclasses
import re
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

from artiplan.bench.records import RunRecord, failed_record
from artiplan.bench.spec import Referee, Task
from artiplan.engines.protocol import Limits, PlanResult, Status
from artiplan.usage import peak_memory_mb

if TYPE_CHECKING:
    from artiplan.plan import Plan

#: VAL's line with the plan's metric value (the plan length without a metric).
_FINAL_VALUE = re.compile(r"Final value:\s*(-?[0-9.]+)")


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


def _val_verdict(domain: Path, problem: Path, plan: Plan) -> tuple[bool, str]:
    """VAL's verdict on ``plan`` and its final value ('' when VAL gives none)."""
    from artiplan.validate.val import Verdict, run_val

    plan_file = domain.parent / "plan"
    plan_file.write_text(plan.to_ipc(), encoding="utf-8")
    try:
        verdict = run_val(domain, problem, plan_file)
    except Exception:  # VAL missing, hung or crashed: the plan is not confirmed valid
        return False, ""
    value = _FINAL_VALUE.search(verdict.output)
    return verdict.verdict is Verdict.VALID, value.group(1) if value else ""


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
        cost = ""
        if result.status is not Status.SOLVED or result.plan is None:
            valid = None
        elif task.referee is Referee.VAL:
            valid, cost = _val_verdict(domain, problem, result.plan)
        else:
            valid = _validate(domain, problem, result)
        # A run that never started a process (e.g. unsupported) has no figure of its own.
        memory = result.peak_memory_mb or peak_memory_mb(children=True)
        record = RunRecord.of(task, result, valid, memory)
        if task.referee is Referee.VAL:
            record = dataclasses.replace(record, extra=(*record.extra, ("cost", cost)))
        return record
