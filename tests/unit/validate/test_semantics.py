"""Simulator: VAL's semantics on small hand-made tasks."""

from __future__ import annotations

import pytest

from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.plan import PlanStep
from artiplan.validate.semantics import InvalidStepError, Simulator

DOMAIN = """(define (domain sem)
  (:requirements :adl)
  (:types robot - agent agent box)
  (:constants home - box)
  (:predicates (on ?b - box) (flag) (holds ?a - agent ?b - box) (mark ?b - box))
  (:action toggle
    :parameters ()
    :effect (forall (?b - box) (and (when (on ?b) (not (on ?b)))
                                    (when (not (on ?b)) (on ?b)))))
  (:action keep
    :parameters (?b - box)
    :precondition (on ?b)
    :effect (and (not (on ?b)) (on ?b) (flag)))
  (:action chain
    :parameters (?b - box)
    :effect (and (when (flag) (mark ?b)) (not (flag))))
  (:action grab
    :parameters (?r - robot ?b - box)
    :precondition (and (not (holds ?r ?b)) (not (= ?b home)))
    :effect (holds ?r ?b))
  (:action any-held
    :parameters (?a - agent)
    :precondition (exists (?b - box) (holds ?a ?b))
    :effect (flag))
  (:action all-on
    :parameters ()
    :precondition (forall (?b - box) (on ?b))
    :effect (flag)))
"""

PROBLEM = """(define (problem s1) (:domain sem)
  (:objects r1 - robot a1 - agent b1 b2 - box)
  (:init (on b1) (flag))
  (:goal (and (flag))))
"""


@pytest.fixture
def sim() -> Simulator:
    domain = parse_domain(DOMAIN)
    return Simulator(domain, parse_problem(PROBLEM, domain=domain))


def step(action: str, *args: str) -> PlanStep:
    return PlanStep(action, args)


def test_initial_state_and_goal(sim: Simulator) -> None:
    state = sim.initial_state()
    assert state == frozenset({("on", "b1"), ("flag",)})
    assert sim.goal_holds(state)
    assert not sim.goal_holds(frozenset())


def test_conditional_effects_read_the_old_state(sim: Simulator) -> None:
    # Both whens of a box are decided before either applies, so every box flips once;
    # the domain constant home is one of the boxes.
    after = sim.successor(sim.initial_state(), step("toggle"))
    assert {a for a in after if a[0] == "on"} == {("on", "b2"), ("on", "home")}
    # chain: (when (flag) ...) sees flag although the same action deletes it.
    after = sim.successor(sim.initial_state(), step("chain", "b2"))
    assert ("mark", "b2") in after
    assert ("flag",) not in after


def test_add_wins_over_delete_of_the_same_atom(sim: Simulator) -> None:
    after = sim.successor(sim.initial_state(), step("keep", "b1"))
    assert ("on", "b1") in after


def test_negative_preconditions_and_equality(sim: Simulator) -> None:
    state = sim.successor(sim.initial_state(), step("grab", "r1", "b1"))
    assert ("holds", "r1", "b1") in state
    assert not sim.is_applicable(state, step("grab", "r1", "b1"))
    assert not sim.is_applicable(state, step("grab", "r1", "home"))
    with pytest.raises(InvalidStepError) as info:
        sim.successor(state, step("grab", "r1", "b1"))
    assert info.value.kind == "precondition"


def test_quantified_preconditions(sim: Simulator) -> None:
    start = sim.initial_state()
    assert not sim.is_applicable(start, step("any-held", "r1"))
    held = sim.successor(start, step("grab", "r1", "b2"))
    assert sim.is_applicable(held, step("any-held", "r1"))
    assert not sim.is_applicable(held, step("any-held", "a1"))
    assert not sim.is_applicable(start, step("all-on"))
    every = start | {("on", "b2"), ("on", "home")}
    assert sim.is_applicable(every, step("all-on"))


def test_typing_of_arguments(sim: Simulator) -> None:
    start = sim.initial_state()
    assert sim.is_applicable(start, step("any-held", "r1")) is False  # robot is an agent
    cases = {
        ("grab", "a1", "b1"): "type-mismatch",  # an agent is not necessarily a robot
        ("grab", "r1"): "wrong-arity",
        ("grab", "r1", "nowhere"): "unknown-object",
        ("fly", "r1"): "unknown-action",
    }
    for (action, *args), kind in cases.items():
        with pytest.raises(InvalidStepError) as info:
            sim.successor(start, step(action, *args))
        assert info.value.kind == kind


def test_applicable_lists_every_ground_action(sim: Simulator) -> None:
    found = set(sim.applicable(sim.initial_state()))
    assert step("toggle") in found
    assert step("keep", "b1") in found
    assert step("keep", "b2") not in found
    grabs = {s for s in found if s.action == "grab"}
    assert grabs == {step("grab", "r1", "b1"), step("grab", "r1", "b2")}
    assert len({s for s in found if s.action == "chain"}) == 3


def test_quantified_variable_shadows_a_parameter() -> None:
    domain = parse_domain("""(define (domain shadow) (:requirements :adl)
      (:predicates (p ?x) (done))
      (:action a :parameters (?x)
        :precondition (and (p ?x) (exists (?x) (not (p ?x))))
        :effect (forall (?x) (when (p ?x) (done)))))""")
    problem = parse_problem(
        "(define (problem s) (:domain shadow) (:objects o1 o2) (:init (p o1)) (:goal (done)))",
        domain=domain,
    )
    sim = Simulator(domain, problem)
    after = sim.successor(sim.initial_state(), step("a", "o1"))
    assert ("done",) in after
    assert not sim.is_applicable(sim.initial_state() | {("p", "o2")}, step("a", "o1"))
