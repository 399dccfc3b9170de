"""RHW landmarks and their orderings on small tasks whose landmark sets are checked by hand."""

from __future__ import annotations

import time

import pytest

from artiplan.grounding.task import Task
from artiplan.search.landmarks import LandmarkGraph, OrderingKind
from artiplan.search.landmarks.reasonable import lama_landmarks
from search_tasks import CHAIN, PAINT, fixture_task, text_task


def names(task: Task, graph: LandmarkGraph) -> set[frozenset[str]]:
    """Each landmark as the set of its facts' names."""
    return {frozenset(task.fact_name(f) for f in lm.facts) for lm in graph}


def ordering(task: Task, graph: LandmarkGraph, before: str, after: str) -> OrderingKind | None:
    """The kind of the ordering between two fact landmarks, by name (None: not ordered)."""
    index = {task.fact_name(lm.facts[0]): i for i, lm in enumerate(graph) if not lm.disjunctive}
    for o in graph.orderings:
        if (o.before, o.after) == (index[before], index[after]):
            return o.kind
    return None




def test_shared_preconditions_are_greedy_necessary_landmarks() -> None:
    task = text_task(CHAIN, "(define (problem p) (:domain chain) (:init) (:goal (and (b) (c))))")
    graph = lama_landmarks(task)
    assert names(task, graph) == {frozenset({"(a)"}), frozenset({"(b)"}), frozenset({"(c)"})}
    assert ordering(task, graph, "(a)", "(b)") is OrderingKind.GREEDY_NECESSARY
    assert ordering(task, graph, "(b)", "(a)") is None
    b = graph.landmarks[graph.find(task.facts.index(("b",))) or 0]
    assert b.goal and b.cost == 1
    assert [task.operators[i].name for i in b.first_achievers] == ["make-b"]


# Two ways to the goal: from (at x) with x one of two places (a disjunction of one
# predicate); every way needs the key (a fact landmark); nothing needs (at home) twice.
ROUTES = """
(define (domain routes) (:requirements :strips :typing)
  (:types place)
  (:constants home - place)
  (:predicates (at ?p - place) (key) (done) (link ?a ?b - place))
  (:action get-key :parameters () :precondition (at home) :effect (key))
  (:action go :parameters (?a ?b - place) :precondition (and (at ?a) (link ?a ?b))
    :effect (and (at ?b) (not (at ?a))))
  (:action finish :parameters (?p - place) :precondition (and (at ?p) (key) (link ?p home))
    :effect (done)))
"""
ROUTES_PROBLEM = """
(define (problem p) (:domain routes)
  (:objects left right - place)
  (:init (at home) (link home left) (link home right) (link left home) (link right home))
  (:goal (done)))
"""


def test_disjunctive_landmark_over_one_predicate() -> None:
    task = text_task(ROUTES, ROUTES_PROBLEM)
    graph = lama_landmarks(task)
    found = names(task, graph)
    assert frozenset({"(at left)", "(at right)"}) in found
    assert {frozenset({"(done)"}), frozenset({"(key)"}), frozenset({"(at home)"})} <= found
    disjunction = graph.find(task.facts.index(("at", "left")), task.facts.index(("at", "right")))
    done = graph.find(task.facts.index(("done",)))
    assert any(o.before == disjunction and o.after == done
               and o.kind is OrderingKind.GREEDY_NECESSARY for o in graph.orderings)
    assert graph.disjunctive_count == 1


# The goal is a conditional effect: its condition (armed) is a landmark too, the
# operator's precondition (ready) as well; (noise), a side effect, is not.
SWITCH = """
(define (domain switch) (:requirements :strips :conditional-effects)
  (:predicates (ready) (armed) (fired) (noise))
  (:action prepare :parameters () :precondition (and) :effect (ready))
  (:action arm :parameters () :precondition (and) :effect (armed))
  (:action pull :parameters () :precondition (ready)
    :effect (and (noise) (when (armed) (fired)))))
"""


def test_conditional_effect_conditions_are_landmarks() -> None:
    task = text_task(SWITCH, "(define (problem p) (:domain switch) (:init) (:goal (fired)))")
    graph = lama_landmarks(task)
    assert names(task, graph) == {frozenset({"(fired)"}), frozenset({"(ready)"}),
                                  frozenset({"(armed)"})}
    for fact in ("(ready)", "(armed)"):
        assert ordering(task, graph, fact, "(fired)") is OrderingKind.GREEDY_NECESSARY


# A line a - b - c: the robot's position is an SAS+ variable; every path passes b.
LINE = """
(define (domain line) (:requirements :strips :typing)
  (:types cell)
  (:predicates (at ?c - cell) (next ?a ?b - cell))
  (:action move :parameters (?a ?b - cell) :precondition (and (at ?a) (next ?a ?b))
    :effect (and (at ?b) (not (at ?a)))))
"""


def test_domain_transition_graph_landmarks() -> None:
    problem = """(define (problem p) (:domain line) (:objects a b c - cell)
      (:init (at a) (next a b) (next b a) (next b c) (next c b)) (:goal (at c)))"""
    task = text_task(LINE, problem)
    graph = lama_landmarks(task)
    assert names(task, graph) == {frozenset({"(at a)"}), frozenset({"(at b)"}),
                                  frozenset({"(at c)"})}
    assert ordering(task, graph, "(at b)", "(at c)") is OrderingKind.GREEDY_NECESSARY
    # (at a) is the initial value on every path to b: ordered naturally (DTG) before it.
    assert ordering(task, graph, "(at a)", "(at b)") is not None




def test_reasonable_order_when_every_achiever_deletes_the_other_goal() -> None:
    problem = "(define (problem p) (:domain paint) (:init) (:goal (and (clean) (painted))))"
    task = text_task(PAINT, problem)
    graph = lama_landmarks(task)
    assert ordering(task, graph, "(painted)", "(clean)") is OrderingKind.REASONABLE
    assert ordering(task, graph, "(clean)", "(painted)") is None
    plain = lama_landmarks(task, reasonable=False)
    assert not any(o.kind is OrderingKind.REASONABLE for o in plain.orderings)


def test_initially_true_landmarks_are_not_back_chained() -> None:
    problem = "(define (problem p) (:domain chain) (:init (a) (b)) (:goal (and (b) (c))))"
    task = text_task(CHAIN, problem)
    graph = lama_landmarks(task)
    assert names(task, graph) == {frozenset({"(b)"}), frozenset({"(c)"})}


def test_a_passed_deadline_keeps_only_the_goal_landmarks() -> None:
    task = fixture_task("depot-typed")
    full = lama_landmarks(task)
    cut = lama_landmarks(task, deadline=time.process_time() - 1.0)
    goal = {lm.facts for lm in full if lm.goal}
    assert {lm.facts for lm in cut} == goal
    assert len(full) > len(cut)


@pytest.mark.parametrize(
    "fixture", ["depot-typed", "courier-costs", "relay-placeholders", "arm-basic"])
def test_every_landmark_holds_on_the_states_of_a_plan(fixture: str) -> None:
    """A landmark is true at some state of every plan: check on a plan the search finds."""
    from artiplan.search import lama
    from artiplan.search.common import SearchLimits, SearchStatus, no_progress

    task = fixture_task(fixture)
    result = lama.first_plan(task, SearchLimits(60.0), no_progress)
    assert result.status is SearchStatus.SOLVED and result.plan is not None
    states = [task.init]
    for op in result.plan:
        states.append(op.apply(states[-1]))
    for lm in lama_landmarks(task):
        assert any(lm.holds(s) for s in states), lm
