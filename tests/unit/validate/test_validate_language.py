"""The validator beyond ADL (issue 14): derived atoms, costs as VAL computes them, either.

VAL itself judges the same fixtures in ``tests/integration``; here the report's fields
and the Simulator's states are checked directly.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.plan import PlanStep
from artiplan.validate import validate_files
from artiplan.validate.costs import PlanCost, plan_cost
from artiplan.validate.planfile import load_plan, parse_plan
from artiplan.validate.semantics import Simulator

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"
COURIER = FIXTURES / "courier-costs"
CIRCUIT = FIXTURES / "circuit-derived"


def test_derived_atoms_are_recomputed_after_each_step() -> None:
    domain = load_domain(CIRCUIT / "domain.pddl")
    sim = Simulator(domain, load_problem(CIRCUIT / "p01.pddl", domain))
    init = sim.initial_state()
    assert {("powered", "n5"), ("dark", "n4"), ("linked", "n2", "n5")} <= init
    opened = sim.successor(init, PlanStep("open", ("s3",)))
    assert ("powered", "n5") not in opened and ("dark", "n5") in opened
    assert ("linked", "n2", "n5") not in opened
    assert PlanStep("switch-off", ("n5",)) in sim.applicable(opened)


def test_a_false_derived_precondition_is_explained() -> None:
    report = validate_files(
        CIRCUIT / "domain.pddl", CIRCUIT / "p01.pddl", CIRCUIT / "invalid" / "p01-unpowered.plan"
    )
    assert report.failure is not None and report.failure.kind == "precondition"
    (condition,) = report.failure.false_conditions
    assert condition.condition == "(powered n4)"
    assert "(powered n2)" in condition.holds_instead


def test_cost_is_total_cost_under_the_metric() -> None:
    report = validate_files(COURIER / "domain.pddl", COURIER / "p01.pddl", COURIER / "p01.plan")
    assert report.valid and report.metric and report.cost == 20
    assert report.to_dict()["cost"] == 20
    assert "total-cost 20" in report.to_text()
    domain = load_domain(COURIER / "domain.pddl")
    problem = load_problem(COURIER / "p01.pddl", domain)
    cost = plan_cost(domain, problem, load_plan(COURIER / "p01.plan"))
    assert cost == PlanCost(20, True)
    assert cost.comment(optimal=True) == "; cost = 20 (general cost)"


def test_without_metric_the_cost_is_the_length() -> None:
    domain = load_domain(COURIER / "domain.pddl")
    problem = load_problem(COURIER / "p02.pddl", domain)
    plan = load_plan(COURIER / "invalid" / "p02-undefined-distance.plan")
    assert plan_cost(domain, problem, plan).comment() == "; cost = 4 (unit cost)"
    assert PlanCost(4, False).comment(optimal=True) == "; cost = 4 (optimal)"


def test_a_cost_without_value_fails_its_step() -> None:
    report = validate_files(
        COURIER / "domain.pddl",
        COURIER / "p02.pddl",
        COURIER / "invalid" / "p02-undefined-distance.plan",
    )
    assert not report.valid and report.cost is None
    assert report.failure is not None
    assert report.failure.kind == "undefined-value" and report.failure.number == 3
    assert "(distance mill harbour)" in report.failure.message


def test_either_parameter_types_are_checked() -> None:
    folder = FIXTURES / "stacker-either"
    good = validate_files(folder / "domain.pddl", folder / "p01.pddl", folder / "p01.plan")
    assert good.valid
    bad = validate_files(
        folder / "domain.pddl", folder / "p01.pddl", folder / "invalid" / "p01-pallet-lifted.plan"
    )
    assert bad.failure is not None and bad.failure.kind == "type-mismatch"


def test_solve_prints_the_general_cost(capsys: pytest.CaptureFixture[str]) -> None:
    domain, problem = COURIER / "domain.pddl", COURIER / "p01.pddl"
    assert main(["solve", str(domain), str(problem), "--quiet"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[-1].endswith("(general cost)")
    report = validate_files(domain, problem, parse_plan("\n".join(lines)))
    assert lines[-1] == f"; cost = {report.cost} (general cost)"


# A derived atom behind a conjunction of nested existentials (as in IPC optical-telegraphs):
# the validator joins their variables with the head's instead of enumerating them by type.
NESTED = """
(define (domain nested) (:requirements :typing :derived-predicates :existential-preconditions)
  (:types box item)
  (:predicates (in ?i - item ?b - box) (red ?i - item) (open ?b - box) (has-red ?b - box))
  (:derived (has-red ?b - box)
    (and (open ?b) (exists (?i - item) (exists (?j - item) (and (in ?i ?b) (red ?j) (= ?i ?j))))))
  (:action shut :parameters (?b - box) :precondition (open ?b) :effect (not (open ?b))))
"""


def test_nested_existentials_under_a_conjunction_are_joined() -> None:
    from artiplan.pddl.parser import parse_domain, parse_problem
    from artiplan.pddl.syntax import And, Exists
    from artiplan.validate.compiled import lift_existentials

    domain = parse_domain(NESTED)
    rule = domain.derived[0]
    variables, body = lift_existentials(rule.parameters, rule.condition)
    assert [v.name for v in variables] == ["?b", "?i", "?j"]
    assert isinstance(body, And) and not any(isinstance(p, Exists) for p in body.parts)
    problem = parse_problem("""(define (problem p) (:domain nested)
      (:objects x y - box i1 i2 - item)
      (:init (open x) (open y) (in i1 x) (in i2 y) (red i2)) (:goal (has-red y)))""", domain)
    state = Simulator(domain, problem).initial_state()
    assert ("has-red", "y") in state and ("has-red", "x") not in state
