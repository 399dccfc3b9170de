"""Plan validation with VAL's semantics for sequential plans (docs/how-to/validate.md).

``validate`` runs the plan in a :class:`~artiplan.validate.semantics.Simulator` and reports
the first step that fails (with the ground false conditions and what holds instead) or the
unmet goals. Malformed input (PDDL, plan file) raises InputError subclasses instead.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from artiplan.pddl.checks import check_problem, domain_mismatch
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.pddl.syntax import Domain, Problem
from artiplan.plan import Plan
from artiplan.validate.explain import FalseCondition, explain
from artiplan.validate.planfile import load_plan, parse_plan
from artiplan.validate.report import StepFailure, ValidationReport
from artiplan.validate.semantics import InvalidStepError, Simulator


def validate(
    domain: Domain, problem: Problem, plan: Plan, simulator: Simulator | None = None
) -> ValidationReport:
    """Validate ``plan``; pass ``simulator`` to reuse one across many plans of one task."""
    check_problem(domain, problem)
    mismatch = domain_mismatch(domain, problem)
    warnings = [] if mismatch is None else [mismatch]
    sim = simulator if simulator is not None else Simulator(domain, problem)
    metric = problem.metric is not None
    sources = (domain.source, problem.source, "<plan>")
    execution = sim.execution()
    for number, step in enumerate(plan.steps, 1):
        try:
            execution.apply(step)
        except InvalidStepError as exc:
            conditions: tuple[FalseCondition, ...] = ()
            if exc.kind == "precondition":
                action, env = sim.bind(step)
                conditions = tuple(explain(action.precondition, env, execution.view(), sim.world))
            failure = StepFailure(number, step, exc.kind, exc.message, conditions)
            return ValidationReport(
                False, len(plan), number - 1, failure, warnings=tuple(warnings), sources=sources,
                metric=metric,
            )
    if execution.goal_holds():
        return ValidationReport(
            True, len(plan), len(plan), warnings=tuple(warnings), sources=sources,
            cost=execution.cost if metric else len(plan), metric=metric,
        )
    unmet = tuple(explain(problem.goal, {}, execution.view(), sim.world))
    return ValidationReport(
        False, len(plan), len(plan), unmet_goals=unmet, warnings=tuple(warnings), sources=sources,
        metric=metric,
    )


def validate_files(
    domain_path: str | Path, problem_path: str | Path, plan: str | Path | Plan
) -> ValidationReport:
    """Parse the files (InputError with file:line if malformed) and validate the plan."""
    domain = load_domain(domain_path)
    problem = load_problem(problem_path, domain)
    plan_source = "<plan>"
    if not isinstance(plan, Plan):
        plan_source = str(plan)
        plan = load_plan(plan)
    report = validate(domain, problem, plan)
    return replace(report, sources=(str(domain_path), str(problem_path), plan_source))


__all__ = [
    "Simulator",
    "ValidationReport",
    "load_plan",
    "parse_plan",
    "validate",
    "validate_files",
]
