"""Lazy best-first search: plans, lazy evaluation, preferred operators, bounds, dead ends."""

from __future__ import annotations

import pytest

from artiplan.search import SearchLimits, SearchStatus, lazy, no_progress
from artiplan.search.common import plan_is_valid
from artiplan.search.costs import CostType, adapt_costs, plan_cost
from artiplan.search.heuristics import HEURISTICS
from artiplan.search.heuristics.ff import HFF
from search_tasks import cheapest_cost, fixture_task, text_task


def test_greedy_plan_is_valid_and_evaluates_lazily() -> None:
    task = fixture_task("courier-costs")
    result = lazy.search(task, HFF(task), SearchLimits(10), no_progress)
    assert result.status is SearchStatus.SOLVED and result.plan is not None
    assert plan_is_valid(task, result.plan)
    # One evaluation per state taken off the queue, not per successor generated.
    assert result.evaluations <= result.expansions + 1 < result.generated + 1


def test_preferred_operators_save_evaluations() -> None:
    task = fixture_task("workshop-adl", "p02")
    helpful = lazy.search(task, HFF(task), SearchLimits(10), no_progress)

    class Unhelpful(HFF):
        helpful = False

    plain = lazy.search(task, Unhelpful(task), SearchLimits(10), no_progress)
    assert helpful.status is plain.status is SearchStatus.SOLVED
    assert helpful.evaluations < plain.evaluations


@pytest.mark.parametrize("problem", ["p01", "p02"])
def test_a_bound_keeps_only_cheaper_plans(problem: str) -> None:
    task = fixture_task("courier-costs", problem)
    optimum = cheapest_cost(task)
    h = HEURISTICS["hmax"](task)
    at_optimum = lazy.LazySettings(weight=1.0, bound=optimum, reopen=True)
    assert lazy.search(task, h, SearchLimits(20), no_progress, settings=at_optimum).status is (
        SearchStatus.NO_PLAN_BELOW_BOUND)
    above = lazy.LazySettings(weight=1.0, bound=optimum + 1, reopen=True)
    found = lazy.search(task, h, SearchLimits(20), no_progress, settings=above)
    assert found.plan is not None and plan_cost(found.plan) == optimum


USE_UP = """
(define (domain use-up) (:requirements :strips)
  (:predicates (p) (q) (r))
  (:action spend :parameters () :precondition (p) :effect (and (q) (not (p))))
  (:action keep :parameters () :precondition (p) :effect (r)))
"""


def test_dead_ends_are_pruned_and_plans_found_around_them() -> None:
    task = text_task(USE_UP, "(define (problem p) (:domain use-up) (:init (p)) "
                             "(:goal (and (q) (r))))")
    result = lazy.search(task, HFF(adapt_costs(task, CostType.PLUSONE)), SearchLimits(5),
                         no_progress)
    assert result.plan is not None and [op.name for op in result.plan] == ["keep", "spend"]


def test_an_exhausted_space_is_unsolvable() -> None:
    # (r) needs (q), which costs (p) for good; the goal wants both (p) and (r).
    domain = USE_UP.replace("(:action keep :parameters () :precondition (p) :effect (r))",
                            "(:action keep :parameters () :precondition (q) :effect (r))")
    task = text_task(domain, "(define (problem p) (:domain use-up) (:init (p)) "
                             "(:goal (and (p) (r))))")
    result = lazy.search(task, HEURISTICS["goalcount"](task), SearchLimits(5), no_progress)
    assert result.status is SearchStatus.UNSOLVABLE and result.plan is None
