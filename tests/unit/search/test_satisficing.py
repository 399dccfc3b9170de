"""The default search's rule, cost-aware improvement and cost-optimal A*."""

from __future__ import annotations

from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
from artiplan.grounding.ground import ground
from artiplan.grounding.task import Task
from artiplan.instances import generate_instance
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.search import SearchLimits, SearchStatus, astar, general, no_progress, satisficing
from artiplan.search.common import plan_is_valid
from artiplan.search.costs import plan_cost
from artiplan.search.heuristics import HEURISTICS
from artiplan.search.heuristics.projection import ProjectionSum
from search_tasks import cheapest_cost, fixture_task


def _articulated(model: Model, joints: int, step: int) -> Task:
    domain = parse_domain(domain_pddl(model, Variant.EXACT))
    instance = generate_instance(model, joints, step, 1, Variant.EXACT)
    return ground(domain, parse_problem(problem_pddl(instance), domain=domain))


def test_the_projection_guides_the_articulated_tasks_only() -> None:
    for task in (_articulated(Model.CONDITIONAL, 6, 60), _articulated(Model.BASIC, 6, 60)):
        assert satisficing.projection_guides(task, ProjectionSum(task))
    for name in ("courier-costs", "stacker-either", "circuit-derived", "relay-placeholders"):
        task = fixture_task(name)
        assert not satisficing.projection_guides(task, ProjectionSum(task)), name


def test_default_minimises_cost_not_length() -> None:
    task = fixture_task("courier-costs")
    result = satisficing.search(task, ProjectionSum(task), SearchLimits(10), no_progress)
    assert result.status is SearchStatus.SOLVED and result.plan is not None
    assert plan_is_valid(task, result.plan)
    # The fixture's direct road is one step shorter and 5 dearer than the detour.
    assert plan_cost(result.plan) <= int(result.stats["first_plan_cost"])
    assert plan_cost(result.plan) == cheapest_cost(task) == 11


def test_astar_proves_the_cheapest_plan() -> None:
    for problem in ("p01", "p02"):
        task = fixture_task("courier-costs", problem)
        for name in ("hmax", "pmax", "blind"):
            result = astar.search(task, HEURISTICS[name](task), SearchLimits(10), no_progress)
            assert result.optimal and result.plan is not None
            assert plan_cost(result.plan) == cheapest_cost(task), (problem, name)


def test_the_improvement_never_returns_a_costlier_plan() -> None:
    task = fixture_task("workshop-adl", "p02")
    heuristic = general.guidance(task)
    result = general.search(task, heuristic, SearchLimits(20), no_progress)
    assert result.plan is not None and plan_is_valid(task, result.plan)
    assert plan_cost(result.plan) <= int(result.stats["first_plan_cost"])
