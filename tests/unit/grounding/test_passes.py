"""normalize → ground → task on small hand-written domains, one feature at a time."""

from __future__ import annotations

import pytest

from artiplan.errors import UnsolvableError
from artiplan.grounding.ground import ground
from artiplan.grounding.invariants import sas_variables
from artiplan.grounding.task import SuccessorGenerator, Task
from artiplan.pddl.parser import parse_domain, parse_problem


def _task(domain: str, problem: str) -> Task:
    parsed = parse_domain(domain)
    return ground(parsed, parse_problem(problem, domain=parsed))


def _names(task: Task, state: int) -> set[str]:
    return {str(op) for op in SuccessorGenerator(task).applicable(state)}


def _state(task: Task, *atoms: str) -> int:
    wanted = {tuple(a.split()) for a in atoms}
    return sum(1 << i for i, f in enumerate(task.facts) if f in wanted)


SWITCH = """
(define (domain switch)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types device - object lamp fan - device)
  (:predicates (on ?d - device) (linked ?a ?b - device))
  (:action turn-on :parameters (?d - device)
    :precondition (not (on ?d)) :effect (on ?d))
  (:action turn-off-fan :parameters (?f - fan)
    :precondition (on ?f) :effect (not (on ?f)))
  (:action pair :parameters (?a ?b - device)
    :precondition (and (on ?a) (not (= ?a ?b)) (not (linked ?a ?b)))
    :effect (linked ?a ?b)))
"""
SWITCH_P = """
(define (problem s1) (:domain switch)
  (:objects l1 - lamp f1 - fan)
  (:init (on l1))
  (:goal (and (on f1) (linked f1 l1))))
"""


def test_types_hierarchy_and_negative_preconditions() -> None:
    task = _task(SWITCH, SWITCH_P)
    names = _names(task, task.init)
    # turn-on needs (not (on ?d)): only the fan; the subtype lamp binds ?d - device too.
    assert "(turn-on f1)" in names
    assert "(turn-on l1)" not in names
    assert "(turn-off-fan l1)" not in {str(op) for op in task.operators}  # lamp is no fan
    assert "(pair l1 f1)" in names
    assert "(pair l1 l1)" not in {str(op) for op in task.operators}  # equality at grounding


def test_negated_fluent_is_a_must_be_false_mask() -> None:
    task = _task(SWITCH, SWITCH_P)
    (turn_on,) = [op for op in task.operators if str(op) == "(turn-on f1)"]
    assert turn_on.neg == _state(task, "on f1")
    assert not turn_on.applicable(turn_on.apply(task.init))


TOGGLE = """
(define (domain toggle)
  (:requirements :adl)
  (:predicates (a) (b) (lit ?x))
  (:action swap :parameters ()
    :precondition (and)
    :effect (and (when (a) (and (not (a)) (b)))
                 (when (b) (and (not (b)) (a)))
                 (forall (?x) (when (not (lit ?x)) (lit ?x))))))
"""
TOGGLE_P = """
(define (problem t1) (:domain toggle) (:objects x1 x2)
  (:init (a) (lit x1)) (:goal (and (b) (lit x2))))
"""


def test_conditional_effects_read_the_old_state() -> None:
    task = _task(TOGGLE, TOGGLE_P)
    (swap,) = task.operators
    after = swap.apply(task.init)
    # Both `when`s read the old state: a→b happens, b→a does not also fire.
    assert task.state_atoms(after) == {("b",), ("lit", "x1"), ("lit", "x2")}
    assert task.state_atoms(swap.apply(after)) == {("a",), ("lit", "x1"), ("lit", "x2")}


DISJUNCTIVE = """
(define (domain disj)
  (:requirements :adl)
  (:predicates (p ?x) (q ?x) (done ?x) (key))
  (:action go :parameters (?x)
    :precondition (or (p ?x) (and (q ?x) (key)))
    :effect (done ?x))
  (:action find-key :parameters () :precondition (exists (?y) (q ?y)) :effect (key)))
"""
DISJUNCTIVE_P = """
(define (problem d1) (:domain disj) (:objects o1 o2)
  (:init (p o1) (q o2))
  (:goal (exists (?z) (and (done ?z) (q ?z)))))
"""


def test_disjunction_splits_into_operator_copies() -> None:
    task = _task(DISJUNCTIVE, DISJUNCTIVE_P)
    goes = [op for op in task.operators if op.name == "go"]
    assert sorted(str(op) for op in goes) == ["(go o1)", "(go o2)"]
    assert _names(task, task.init) >= {"(go o1)", "(find-key)"}
    assert "(go o2)" not in _names(task, task.init)
    with_key = _state(task, "p o1", "q o2", "key")
    assert "(go o2)" in _names(task, with_key)


def test_existential_goal_is_compiled_to_a_hidden_operator() -> None:
    task = _task(DISJUNCTIVE, DISJUNCTIVE_P)
    hidden = [op for op in task.operators if not op.visible]
    assert hidden and all(op.name == "@goal" for op in hidden)
    state = _state(task, "p o1", "q o2", "key", "done o2")
    (goal_op,) = [op for op in hidden if op.applicable(state)]
    assert task.goal_reached(goal_op.apply(state))


def test_relaxed_unreachable_goal_is_unsolvable() -> None:
    problem = SWITCH_P.replace("(linked f1 l1)", "(linked f1 f1)")
    with pytest.raises(UnsolvableError, match="unreachable"):
        _task(SWITCH, problem)


def test_exactly_one_groups() -> None:
    from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
    from artiplan.instances import generate_instance

    instance = generate_instance(Model.CONDITIONAL, 4, 60, 1, Variant.EXACT)
    domain = parse_domain(domain_pddl(Model.CONDITIONAL, Variant.EXACT))
    task = ground(domain, parse_problem(problem_pddl(instance), domain=domain))
    groups = sas_variables(task)
    # One variable per joint: its six angle-joint facts.
    assert len(groups) == 4
    assert all(len(g.facts) == 6 for g in groups)
    assert {task.facts[g.facts[0]][2] for g in groups} == {"j1", "j2", "j3", "j4"}
