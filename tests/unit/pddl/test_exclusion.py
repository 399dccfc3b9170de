"""Excluding ground actions from a task: planners plan around them, the exact solver refuses
the changed task, and nothing changes while nothing is excluded."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.engines import registry
from artiplan.engines.protocol import Limits, PlanResult, Status
from artiplan.errors import InputError
from artiplan.formulations import Model, Variant, formulation
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.pddl.exclusion import exclude, exclusion_predicate
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.pddl.syntax import Domain, Problem
from artiplan.pddl.writer import format_domain, format_problem
from artiplan.validate import validate

GRID = Grid(90)
MADE = formulation(Model.CONDITIONAL, Variant.EXACT)
OBJ = ArticulatedObject.uniform(3, 0.2)
INSTANCE = Instance(
    "three",
    OBJ,
    GRID,
    Configuration.from_degrees((0, 0, 0), GRID),
    Configuration.from_degrees((0, 0, 90), GRID),
    Model.CONDITIONAL,
    Variant.EXACT,
)


def _solve(planner: str, domain: Domain, problem: Problem, tmp_path: Path) -> PlanResult:
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    d.write_text(format_domain(domain), encoding="utf-8")
    p.write_text(format_problem(problem), encoding="utf-8")
    options = {"search": "astar"} if planner == "builtin" else {}
    return registry.create(planner, **options).solve(d, p, Limits(cpu_seconds=30))


def test_nothing_excluded_is_the_same_task() -> None:
    domain, problem = MADE.domain(), MADE.problem(INSTANCE)
    assert exclude(domain, problem, ()) == (domain, problem)


def test_the_planner_plans_around_an_excluded_step(tmp_path: Path) -> None:
    domain, problem = MADE.domain(), MADE.problem(INSTANCE)
    direct = _solve("builtin", domain, problem, tmp_path)
    assert direct.plan is not None and len(direct.plan) == 1
    (step,) = direct.plan
    new_domain, new_problem = exclude(domain, problem, [(step.action, step.args)])
    around = _solve("builtin", new_domain, new_problem, tmp_path)
    assert around.status is Status.SOLVED and around.plan is not None
    assert step not in around.plan.steps
    # Turning l3 alone is forbidden: the whole chain turns, then l1 and l2 turn back.
    assert len(around.plan) == 2
    assert validate(domain, problem, around.plan).valid  # a plan of the original task


def test_the_exact_solver_refuses_a_task_with_exclusions(tmp_path: Path) -> None:
    domain, problem = MADE.domain(), MADE.problem(INSTANCE)
    step = ("increase-angle", ("l3", "l2", "j3", "d0", "d90"))
    result = _solve("exact", *exclude(domain, problem, [step]), tmp_path)
    # The guard makes the moves state-dependent: the solver says so instead of solving.
    assert result.status is Status.UNSUPPORTED
    assert "not an articulated-object problem" in result.message


def test_the_guard_and_the_facts_are_written_and_read_back() -> None:
    domain, problem = MADE.domain(), MADE.problem(INSTANCE)
    step = ("decrease-angle", ("l2", "l1", "j2", "d0", "d270"))
    new_domain, new_problem = exclude(domain, problem, [step, step])
    text = format_domain(new_domain)
    assert "(not (excluded-decrease-angle ?link1 ?link2 ?joint ?a1 ?a2))" in text
    assert "excluded-increase-angle" not in text  # only the schema with an exclusion
    parsed = parse_domain(text, "<excluded>")
    read = parse_problem(format_problem(new_problem), "<excluded>", parsed)
    facts = [a for a in read.init if a.predicate == "excluded-decrease-angle"]
    assert [tuple(t.name for t in a.args) for a in facts] == [step[1]]


def test_the_predicate_name_never_clashes() -> None:
    domain = MADE.domain()
    declared = "(:predicates\n    (excluded-increase-angle)"
    clash = parse_domain(format_domain(domain).replace("(:predicates", declared), "<clash>")
    assert exclusion_predicate(domain, "increase-angle") == "excluded-increase-angle"
    assert exclusion_predicate(clash, "increase-angle") == "excluded-increase-angle-"


@pytest.mark.parametrize(
    "step",
    [("turn", ("l1",)), ("increase-angle", ("l2", "l1", "j2"))],
    ids=["unknown action", "wrong arity"],
)
def test_an_exclusion_the_domain_cannot_have_is_bad_input(
    step: tuple[str, tuple[str, ...]],
) -> None:
    with pytest.raises(InputError, match="cannot exclude"):
        exclude(MADE.domain(), MADE.problem(INSTANCE), [step])
