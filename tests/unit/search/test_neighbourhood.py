"""Plan neighbourhood graph search: shorter plans, never costlier ones, within its budget."""

from __future__ import annotations

import pytest

from artiplan.exact import optimal_length
from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
from artiplan.grounding.ground import ground
from artiplan.grounding.task import Operator, Task
from artiplan.instances import generate_instance
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.search import SearchLimits, alternation, neighbourhood, no_progress
from artiplan.search.common import plan_is_valid
from artiplan.search.costs import plan_cost
from artiplan.search.heuristics.projection import ProjectionSum
from artiplan.search.postprocess import eliminate_actions


def _instance(model: Model, joints: int, step: int, seed: int) -> tuple[Task, int]:
    domain = parse_domain(domain_pddl(model, Variant.EXACT))
    problem = parse_problem(
        problem_pddl(generate_instance(model, joints, step, seed, Variant.EXACT)), domain=domain)
    return ground(domain, problem), optimal_length(domain, problem)


def _first_plan(task: Task) -> tuple[Operator, ...]:
    result = alternation.search(task, ProjectionSum(task), SearchLimits(20), no_progress)
    assert result.plan is not None
    return eliminate_actions(task, result.plan)


@pytest.mark.parametrize(("joints", "step"), [(3, 90), (8, 90)])
def test_it_removes_the_turns_that_action_elimination_keeps(joints: int, step: int) -> None:
    task, optimum = _instance(Model.CONDITIONAL, joints, step, 1)
    first = _first_plan(task)
    # These first plans turn a joint and, with other turns between, turn it back: action
    # elimination cannot drop either turn alone.
    assert len(first) > optimum
    improved, generated = neighbourhood.improve(task, first)
    assert plan_is_valid(task, improved)
    assert len(improved) == optimum
    assert 0 < generated <= neighbourhood.GENERATED_BUDGET


def test_without_a_budget_the_plan_is_returned_as_it_is() -> None:
    task, _ = _instance(Model.CONDITIONAL, 8, 90, 1)
    first = _first_plan(task)
    assert neighbourhood.improve(task, first, max_generated=0) == (first, 0)


@pytest.mark.parametrize("model", [Model.BASIC, Model.CONDITIONAL])
def test_the_improved_plan_is_valid_and_never_costlier(model: Model) -> None:
    for seed in (1, 2, 3):
        task, optimum = _instance(model, 6, 60, seed)
        first = _first_plan(task)
        improved, _ = neighbourhood.improve(task, first, max_generated=5_000)
        assert plan_is_valid(task, improved), seed
        assert optimum <= plan_cost(improved) <= plan_cost(first), seed


def test_the_graph_grows_only_by_new_states() -> None:
    task, _ = _instance(Model.CONDITIONAL, 8, 90, 1)
    first = _first_plan(task)
    graph = neighbourhood.PlanNeighbourhood(task)
    graph.grow(first, 1)
    once = graph.generated
    graph.grow(first, 1)
    assert once > 0 and graph.generated == once
    assert graph.cheapest_plan() is not None


def test_a_spent_time_limit_stops_it_before_it_generates_anything() -> None:
    task, _ = _instance(Model.CONDITIONAL, 8, 90, 1)
    first = _first_plan(task)
    assert neighbourhood.improve(task, first, limits=SearchLimits(0.0)) == (first, 0)
