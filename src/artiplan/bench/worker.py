"""Perform one :class:`~artiplan.bench.spec.Task`: plan, re-validate, and return a CSV row.

The row is built here, in the worker, so that the parent only journals it. The plan is
checked again with the validator (contract 3), independently of the planner's own check.
"""

from __future__ import annotations

import resource
import tempfile
from pathlib import Path

from artiplan.bench.spec import Task
from artiplan.engines.protocol import Limits, PlanResult, Status


def _validate(domain: Path, problem: Path, result: PlanResult) -> str:
    """``true``/``false`` for a returned plan, empty when there is none."""
    if result.plan is None:
        return ""
    from artiplan.validate import validate_files

    try:
        report = validate_files(domain, problem, result.plan)
    except Exception:  # a crash of the validator is a 'not valid' verdict for the report
        return "false"
    return "true" if report.valid else "false"


def _peak_rss_mb() -> float:
    """Peak resident memory of this process and its waited-for children, in MB."""
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, children) / 1024.0


def limits_for(task: Task) -> Limits:
    """The planner's limits: the CPU cutoff, plus a wall guard against hangs that leaves room
    for a loaded machine (the cutoff is CPU time, as in the paper)."""
    return Limits(
        cpu_seconds=task.cpu_seconds,
        wall_seconds=task.cpu_seconds * 6.0 + 30.0,
        memory_mb=task.memory_mb,
    )


def row_of(task: Task, result: PlanResult, valid: str, memory: float) -> dict[str, str]:
    """The CSV row of a finished run."""
    length = len(result.plan) if result.plan is not None else None
    message = " ".join(result.message.split())
    if result.status is Status.TIMEOUT and result.cpu_seconds < 0.95 * task.cpu_seconds:
        # Stopped by the wall guard on a loaded machine: say so, the CPU cutoff was not hit.
        message = f"wall guard before the CPU cutoff; {message}"
    row = task.key.as_row()
    row.update(
        status=result.status.value,
        cpu=f"{result.cpu_seconds:.3f}",
        wall=f"{result.wall_seconds:.3f}",
        memory=f"{memory:.1f}",
        length="" if length is None else str(length),
        optimum="" if task.optimum is None else str(task.optimum),
        valid=valid,
        message=message[:200],
    )
    row.update(dict(task.extra))
    return row


def failed_row(task: Task, status: Status, message: str, cpu: float = 0.0) -> dict[str, str]:
    """The row of a run that never returned a result (a crash, a hard kill)."""
    result = PlanResult(status=status, planner=task.key.planner, cpu_seconds=cpu,
                        wall_seconds=cpu, message=message)
    return row_of(task, result, "", 0.0)


def run_task(task: Task) -> dict[str, str]:
    """Run the task's planner on its PDDL and return the results row; never raises."""
    from artiplan.engines.registry import create

    with tempfile.TemporaryDirectory(prefix="artiplan-bench-") as tmp:
        domain = Path(tmp) / "domain.pddl"
        problem = Path(tmp) / "problem.pddl"
        domain.write_text(task.domain_text, encoding="utf-8")
        problem.write_text(task.problem_text, encoding="utf-8")
        try:
            planner = create(task.key.planner)
            result = planner.solve(domain, problem, limits_for(task))
        except Exception as exc:  # a planner bug is a data point, not the end of a sweep
            return failed_row(task, Status.ERROR, f"{type(exc).__name__}: {exc}")
        if result.status is Status.SOLVED and result.plan is not None:
            valid = _validate(domain, problem, result)
        else:
            valid = ""
        memory = result.peak_memory_mb or _peak_rss_mb()
        return row_of(task, result, valid, memory)
