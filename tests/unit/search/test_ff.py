"""h_FF: relaxed plan costs, helpful actions, dead ends, conditional effects."""

from __future__ import annotations

from artiplan.grounding.task import SuccessorGenerator
from artiplan.search.costs import CostType, adapt_costs
from artiplan.search.heuristics.ff import HFF
from search_tasks import CHAIN, fixture_task, text_task


def test_relaxed_plan_length_and_helpful_actions() -> None:
    task = text_task(CHAIN, "(define (problem p) (:domain chain) (:init) (:goal (and (b) (c))))")
    h = HFF(task)
    assert h(task.init) == 3  # make-a, make-b, make-c
    names = {task.operators[i].name for i in h.preferred(task.init)}
    assert names == {"make-a", "make-c"}  # in the relaxed plan and applicable; not make-z
    applicable = {op.name for op in SuccessorGenerator(task).applicable(task.init)}
    assert names <= applicable


def test_value_is_the_relaxed_plans_cost() -> None:
    task = fixture_task("courier-costs")
    normal, plus = HFF(task), HFF(adapt_costs(task, CostType.PLUSONE))
    assert normal(task.init) is not None and plus(task.init) is not None
    # Every relaxed-plan operator costs one more under plusone; the plans may differ, but
    # never by less than one per operator of the (cheaper) normal plan's length.
    assert plus(task.init) > normal(task.init) > 0  # type: ignore[operator]


USE_UP = """
(define (domain use-up) (:requirements :strips)
  (:predicates (p) (q) (r))
  (:action spend :parameters () :precondition (p) :effect (and (q) (not (p))))
  (:action keep :parameters () :precondition (p) :effect (r)))
"""


def test_a_relaxed_dead_end_is_none_and_names_no_operator() -> None:
    task = text_task(USE_UP, "(define (problem p) (:domain use-up) (:init (p)) "
                             "(:goal (and (q) (r))))")
    h = HFF(task)
    assert h(task.init) == 2
    spend = next(op for op in task.operators if op.name == "spend")
    spent = spend.apply(task.init)  # (p) is gone for good: (r) cannot be made any more
    assert h(spent) is None
    assert h.preferred(spent) == ()


def test_conditional_effects_reach_the_operator_that_owns_them() -> None:
    task = fixture_task("lights-adl")
    assert task.conditional_effect_count() > 0
    h = HFF(task)
    value = h(task.init)
    assert value is not None and value > 0
    preferred = h.preferred(task.init)
    assert preferred
    assert all(task.operators[i].pre & task.init == task.operators[i].pre for i in preferred)


EITHER = """
(define (domain either) (:requirements :strips)
  (:predicates (a) (b) (g))
  (:action from-a :parameters () :precondition (a) :effect (g))
  (:action from-b :parameters () :precondition (b) :effect (g))
  (:action drop :parameters () :precondition (g) :effect (and (not (a)) (not (b)))))
"""


def test_equally_cheap_supporters_go_to_the_last_fact_queued() -> None:
    # Fast Downward's bucket queue pops the last fact pushed first, and a fact keeps the
    # first supporter that reaches it at its cost: here the true fact of the higher index.
    task = text_task(EITHER, "(define (problem p) (:domain either) (:init (a) (b)) (:goal (g)))")
    h = HFF(task)
    assert h(task.init) == 1
    (chosen,) = h.preferred(task.init)
    last = max(range(len(task.facts)), key=lambda i: (task.init >> i & 1, i))
    assert task.operators[chosen].pre == 1 << last
