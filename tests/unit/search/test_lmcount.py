"""LM-count and LM-sum: values along paths, needed-again landmarks, preferred operators."""

from __future__ import annotations

import pytest

from artiplan.grounding.task import Operator, Task
from artiplan.search.heuristics import HEURISTICS
from artiplan.search.heuristics.lmcount import LMCount, LMSum
from search_tasks import CHAIN, PAINT, cheapest_cost, fixture_task, text_task

KEY = """
(define (domain key) (:requirements :strips)
  (:predicates (key) (open) (spare))
  (:action get-key :parameters () :precondition (spare) :effect (key))
  (:action drop-key :parameters () :precondition (key) :effect (not (key)))
  (:action open-door :parameters () :precondition (key) :effect (open)))
"""


def op(task: Task, name: str) -> Operator:
    return next(o for o in task.operators if o.name == name)


def step(h: LMCount, state: int, operator: Operator) -> int:
    """Apply ``operator`` and report the transition, as the LAMA search does."""
    child = operator.apply(state)
    h.progress(state, child)
    return child


def test_count_falls_as_landmarks_are_reached() -> None:
    task = text_task(CHAIN, "(define (problem p) (:domain chain) (:init) (:goal (and (b) (c))))")
    h = LMCount(task)
    assert h(task.init) == 3
    assert sorted(task.operators[i].name for i in h.preferred(task.init)) == ["make-a", "make-c"]
    s = step(h, task.init, op(task, "make-a"))
    assert h(s) == 2
    s = step(h, s, op(task, "make-z"))
    assert h(s) == 2  # a useless step changes nothing
    s = step(h, step(h, s, op(task, "make-b")), op(task, "make-c"))
    assert task.goal_reached(s) and h(s) == 0


def test_a_lost_greedy_necessary_landmark_is_needed_again() -> None:
    problem = "(define (problem p) (:domain key) (:init (spare)) (:goal (open)))"
    task = text_task(KEY, problem)
    h = LMCount(task)
    assert h(task.init) == 2  # key, open
    holding = step(h, task.init, op(task, "get-key"))
    assert h(holding) == 1
    dropped = step(h, holding, op(task, "drop-key"))
    assert h(dropped) == 2  # the key is past but must be had again before the door opens
    assert [task.operators[i].name for i in h.preferred(dropped)] == ["get-key"]


def test_a_landmark_needed_again_without_achievers_is_a_dead_end() -> None:
    problem = "(define (problem p) (:domain key) (:init (key)) (:goal (open)))"
    task = text_task(KEY, problem)
    h = LMCount(task)
    assert h(task.init) == 1
    assert h(step(h, task.init, op(task, "drop-key"))) is None




def test_reasonable_orders_keep_an_early_landmark_future() -> None:
    problem = "(define (problem p) (:domain paint) (:init) (:goal (and (clean) (painted))))"
    task = text_task(PAINT, problem)
    h = LMCount(task)
    assert h(task.init) == 2
    washed = step(h, task.init, op(task, "wash"))
    assert h(washed) == 2  # clean came before painted: it will be undone, still to do
    assert h(step(h, task.init, op(task, "paint"))) == 1
    plain = LMCount(task, reasonable=False)
    assert plain(step(plain, task.init, op(task, "wash"))) == 1


def test_a_state_reported_without_its_path_counts_as_a_start() -> None:
    task = text_task(CHAIN, "(define (problem p) (:domain chain) (:init) (:goal (and (b) (c))))")
    h = LMCount(task)
    a = op(task, "make-a").apply(task.init)
    assert h(a) == 2  # (a) true: past on a path that starts there


@pytest.mark.parametrize("fixture", ["courier-costs", "depot-typed", "arm-costs"])
def test_lmsum_never_exceeds_the_optimum(fixture: str) -> None:
    task = fixture_task(fixture)
    h = LMSum(task)
    assert h.admissible and not LMCount(task).admissible
    value = h(task.init)
    assert value is not None and 0 < value <= cheapest_cost(task)


def test_lmsum_off_the_path_counts_only_false_goal_landmarks() -> None:
    problem = "(define (problem p) (:domain key) (:init (spare)) (:goal (open)))"
    task = text_task(KEY, problem)
    h = LMSum(task)
    assert h(task.init) == 2  # key and door, one step each
    holding = op(task, "get-key").apply(task.init)
    assert h(holding) == 1  # unreported path: only (open) is sure to be missing


def test_registered() -> None:
    assert HEURISTICS["lmcount"] is LMCount and HEURISTICS["lmsum"] is LMSum


@pytest.mark.parametrize("fixture", ["circuit-derived"])
def test_landmarks_derived_by_axioms_are_achievable(fixture: str) -> None:
    """Regression: a derived landmark has no operator achiever, yet is no dead end."""
    task = fixture_task(fixture)
    graph = LMCount(task).graph
    assert any(lm.derived and not lm.achievers for lm in graph)
    assert LMCount(task)(task.init) is not None and LMSum(task)(task.init) is not None
