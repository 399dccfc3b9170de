"""A unified-planning problem through any artiplan planner: PDDL out, PlanResult back.

The problem is written with UP's own ``PDDLWriter`` into a scratch directory (removed
afterwards) and solved through :func:`artiplan.engines.registry.create`, so the planner
validates its plan against exactly that PDDL.
"""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from artiplan.engines.protocol import Limits, PlanResult, Status
from artiplan.engines.registry import create
from artiplan.plan import Plan


@dataclass(frozen=True, slots=True)
class UPSolution:
    """A planner's result on a UP problem, and the UP plan mapped back (None unless SOLVED)."""

    result: PlanResult
    up_plan: Any = None


def solve_up_problem(
    problem: Any, planner: str = "builtin", limits: Limits | None = None, **options: Any
) -> PlanResult:
    """Solve a ``unified_planning.model.Problem`` with artiplan planner ``planner``.

    Returns the planner's :class:`PlanResult` (plan in the PDDL names UP's writer chose);
    :func:`solve_up_problem_mapped` also maps the plan back to UP action instances.
    """
    return solve_up_problem_mapped(problem, planner, limits, **options).result


def solve_up_problem_mapped(
    problem: Any, planner: str = "builtin", limits: Limits | None = None, **options: Any
) -> UPSolution:
    """Like :func:`solve_up_problem`, plus the plan as a UP ``SequentialPlan``."""
    from unified_planning.io import PDDLReader, PDDLWriter

    writer = PDDLWriter(problem)
    engine = create(planner, **options)
    scratch = Path(tempfile.mkdtemp(prefix="artiplan-up-"))
    try:
        domain_path, problem_path = scratch / "domain.pddl", scratch / "problem.pddl"
        writer.write_domain(str(domain_path))
        writer.write_problem(str(problem_path))
        result = engine.solve(domain_path, problem_path, limits or Limits())
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    if result.status is not Status.SOLVED or result.plan is None:
        return UPSolution(result)
    reader = PDDLReader(problem.environment)
    up_plan = reader.parse_plan_string(problem, _plan_text(result.plan), _lookup(writer))
    return UPSolution(result, up_plan)


def _plan_text(plan: Plan) -> str:
    return plan.to_ipc()


def _lookup(writer: Any) -> Any:
    """``writer.get_item_named`` that also accepts the lower-cased names our parser reports."""
    lowered = {name.lower(): item for name, item in writer.nto_renamings.items()}

    def get_item_named(name: str) -> Any:
        try:
            return writer.get_item_named(name)
        except KeyError:
            return lowered[name.lower()]

    return get_item_named
