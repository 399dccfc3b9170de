"""Grounding beyond ADL (issue 14): costs, stratified axioms, auxiliary predicates, either.

Each test grounds a fixture or a small inline task and checks the ground task: operator
costs, the derived facts the axiom evaluator computes, and that a condition whose DNF
would explode grounds into few operators and some axioms instead of being refused.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.errors import UnsupportedError
from artiplan.grounding.conditions import AUXILIARY, MAX_DISJUNCTS
from artiplan.grounding.ground import ground
from artiplan.grounding.invariants import sas_variables
from artiplan.grounding.task import Operator, SuccessorGenerator, Task
from artiplan.pddl.parser import load_domain, load_problem, parse_domain, parse_problem

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"


def _fixture(name: str, problem: str = "p01.pddl") -> Task:
    domain = load_domain(FIXTURES / name / "domain.pddl")
    return ground(domain, load_problem(FIXTURES / name / problem, domain))


def _op(task: Task, text: str) -> Operator:
    (found,) = [op for op in task.operators if str(op) == text]
    return found


def _true(task: Task, state: int) -> set[str]:
    return {task.fact_name(i) for i in range(len(task.facts)) if state >> i & 1}


def test_costs_come_from_the_metric() -> None:
    task = _fixture("courier-costs")
    assert task.metric
    assert _op(task, "(drive van1 depot market)").cost == 9
    assert _op(task, "(drive van1 market harbour)").cost == 3
    assert _op(task, "(load cloth van1 depot)").cost == 1
    unit = _fixture("courier-costs", "p02.pddl")
    assert not unit.metric and {op.cost for op in unit.operators} == {1}
    # (distance mill harbour) has no value: Fast Downward does not ground that drive.
    assert not [op for op in unit.operators if str(op) == "(drive van1 mill harbour)"]


def test_an_action_without_cost_effect_costs_nothing_under_a_metric() -> None:
    domain = parse_domain(
        "(define (domain d) (:predicates (p) (q)) (:functions (total-cost))"
        " (:action free :effect (p)) (:action paid :effect (and (q) (increase (total-cost) 4))))"
    )
    problem = parse_problem(
        "(define (problem x) (:domain d) (:init (= (total-cost) 0)) (:goal (and (p) (q)))"
        " (:metric minimize (total-cost)))",
        domain=domain,
    )
    task = ground(domain, problem)
    assert {str(op): op.cost for op in task.operators} == {"(free)": 0, "(paid)": 4}


def test_derived_facts_follow_every_step() -> None:
    task = _fixture("circuit-derived")
    assert task.axioms is not None and task.derived_mask
    assert {"(powered n1)", "(powered n2)", "(powered n5)", "(dark n4)"} <= _true(
        task, task.init
    )
    assert "(powered n3)" not in _true(task, task.init)
    opened = _op(task, "(open s3)").apply(task.init)
    assert {"(dark n4)", "(dark n5)"} <= _true(task, opened)
    assert "(powered n5)" not in _true(task, opened)
    state = _op(task, "(close s1)").apply(opened)
    state = _op(task, "(close s2)").apply(state)
    assert {"(powered n3)", "(powered n4)"} <= _true(task, state)
    assert "(dark n4)" not in _true(task, state)
    applicable = {str(op) for op in SuccessorGenerator(task).applicable(state)}
    assert "(switch-on n4)" in applicable and "(switch-off n5)" in applicable


def test_derived_facts_are_no_sas_variables() -> None:
    task = _fixture("circuit-derived")
    for variable in sas_variables(task):
        assert not variable.mask & task.derived_mask


def test_a_condition_past_the_dnf_cap_becomes_auxiliary_axioms() -> None:
    # fit's precondition has 3^8 disjuncts over the 8 parts: once refused.
    task = _fixture("workshop-adl")
    assert MAX_DISJUNCTS < 3**8
    fits = [op for op in task.operators if op.name == "fit"]
    assert len(fits) <= 8 * 2  # one per part, times the top-level (or primed exists-tool)
    assert task.stats["axioms"] > 0
    assert any(f[0].startswith(AUXILIARY) for f in task.facts)
    # wheel1 needs the axle: not fittable before the axle is fitted (or spare).
    applicable = {str(op) for op in SuccessorGenerator(task).applicable(task.init)}
    assert "(fit wheel1)" not in applicable and "(fit frame)" not in applicable


def test_either_parameters_range_over_both_types() -> None:
    task = _fixture("stacker-either")
    lifts = {op.args[2] for op in task.operators if op.name == "lift"}
    assert {"p1", "p2", "c1", "c2"} <= lifts
    assert not {"h1", "dock", "yard"} & lifts


def test_recursion_through_a_universal_condition_is_refused() -> None:
    domain = parse_domain(
        "(define (domain d) (:predicates (edge ?a ?b) (safe ?a) (p ?a))\n"
        " (:derived (safe ?a) (forall (?b) (imply (edge ?a ?b) (safe ?b))))\n"
        " (:action a :parameters (?x) :precondition (safe ?x) :effect (p ?x)))"
    )
    objects = " ".join(f"o{i}" for i in range(9))
    edges = " ".join(f"(edge o{i} o{i + 1})" for i in range(8))
    problem = parse_problem(
        f"(define (problem x) (:domain d) (:objects {objects}) (:init {edges}) (:goal (p o0)))",
        domain=domain,
    )
    with pytest.raises(UnsupportedError, match="recurse through a universal condition"):
        ground(domain, problem)


def test_auxiliary_facts_with_one_literal_rules_are_inlined() -> None:
    # forall over 8 parts with a disjunctive body: 2^8 disjuncts, so an auxiliary predicate;
    # ground, each of its axioms is one literal (not fitted q), so the precondition becomes
    # "fitted q" for the parts p needs, and no axiom is left to evaluate.
    domain = parse_domain(
        "(define (domain d) (:requirements :adl) (:types part)"
        " (:predicates (needs ?p ?q - part) (fitted ?p - part))"
        " (:action fit :parameters (?p - part)"
        "  :precondition (forall (?q - part) (imply (needs ?p ?q) (fitted ?q)))"
        "  :effect (fitted ?p)))"
    )
    parts = " ".join(f"q{i}" for i in range(8))
    problem = parse_problem(
        f"(define (problem x) (:domain d) (:objects {parts} - part)"
        " (:init (needs q0 q1) (needs q0 q2) (needs q1 q2)) (:goal (fitted q0)))",
        domain=domain,
    )
    task = ground(domain, problem)
    assert task.axioms is None and task.stats["axioms"] == 0
    fit_q0 = _op(task, "(fit q0)")
    assert {task.fact_name(i) for i in range(len(task.facts)) if fit_q0.pre >> i & 1} == {
        "(fitted q1)",
        "(fitted q2)",
    }
    assert _op(task, "(fit q3)").pre == 0
