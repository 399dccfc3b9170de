"""The parser on what Fast Downward's translator accepts beyond ADL (issue 14).

Action costs, ``either`` types, derived predicates, repeated placeholder variables and
names declared both as constants and as objects, on the fixtures and small inline texts.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from artiplan.errors import PDDLSemanticError, UnsupportedError
from artiplan.pddl.derived import strata
from artiplan.pddl.parser import load_domain, load_problem, parse_domain, parse_problem
from artiplan.pddl.syntax import Either, FunctionTerm, Increase, Variable
from artiplan.pddl.typesets import objects_by_type

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"


def test_action_costs_functions_values_and_metric() -> None:
    domain = load_domain(FIXTURES / "courier-costs" / "domain.pddl")
    assert [f.name for f in domain.functions] == ["total-cost", "distance"]
    drive, load = domain.action("drive"), domain.action("load")
    assert drive is not None and load is not None
    amount = FunctionTerm("distance", (Variable("?from"), Variable("?to")))
    assert drive.costs == (Increase(amount),)
    assert load.costs == (Increase(1),)
    problem = load_problem(FIXTURES / "courier-costs" / "p01.pddl", domain)
    assert problem.metric is not None
    values = {(v.name, *v.args): v.value for v in problem.values}
    assert values[("distance", "depot", "market")] == 9 and values[("total-cost",)] == 0
    assert load_problem(FIXTURES / "courier-costs" / "p02.pddl", domain).metric is None


@pytest.mark.parametrize(
    ("effect", "cause"),
    [
        ("(increase (total-cost) (length ?x))", "unknown function 'length'"),
        ("(increase (total-cost) (distance ?x))", "takes 2 argument(s) but is given 1"),
        ("(increase (total-cost) -2)", "must not be negative"),
    ],
)
def test_bad_cost_effects_name_their_line(effect: str, cause: str) -> None:
    text = (
        "(define (domain d) (:predicates (p ?x))\n"
        " (:functions (total-cost) - number (distance ?a ?b) - number)\n"
        f" (:action a :parameters (?x) :precondition (p ?x)\n :effect (and (p ?x) {effect})))"
    )
    with pytest.raises(PDDLSemanticError, match=re.escape(cause)) as info:
        parse_domain(text, "d.pddl")
    assert info.value.line == 4


def test_either_types_in_predicates_parameters_and_quantifiers() -> None:
    domain = load_domain(FIXTURES / "stacker-either" / "domain.pddl")
    surface = Either(("pallet", "crate"))
    clear = domain.predicate("clear")
    lift = domain.action("lift")
    assert clear is not None and lift is not None
    assert clear.parameters[0].type == surface
    assert [p.type for p in lift.parameters] == ["hoist", "crate", surface, "place"]
    problem = load_problem(FIXTURES / "stacker-either" / "p01.pddl", domain)
    objects = objects_by_type(domain, problem)
    assert objects[surface] == ("p1", "p2", "p3", "c1", "c2", "c3")
    with pytest.raises(PDDLSemanticError, match="unknown type 'box'") as info:
        parse_domain("(define (domain d) (:types a)\n (:predicates (p ?x - (either a box))))")
    assert info.value.line == 2


def test_either_parent_type_makes_both_ancestors() -> None:
    domain = parse_domain("(define (domain d) (:types a b - object c - (either a b)))")
    assert domain.type_ancestors()["c"] == {"a", "b", "c", "object"}


def test_derived_predicates_and_their_strata() -> None:
    domain = load_domain(FIXTURES / "circuit-derived" / "domain.pddl")
    assert [r.name for r in domain.derived] == ["linked", "powered", "powered", "dark"]
    # powered reads itself positively (one stratum with linked); dark reads it negatively.
    assert strata(domain) == (("linked", "powered"), ("dark",))


@pytest.mark.parametrize(
    ("rules", "cause", "line"),
    [
        (
            "(:derived (p ?x) (not (q ?x)))\n (:derived (q ?x) (p ?x))",
            "not stratified: 'p' -> 'q' -> 'p'",
            2,
        ),
        ("(:derived (r ?x) (p ?x))", "'r' is not declared", 2),
        ("(:derived (p) (q ?x))", "takes 1 argument(s) but its rule has 0", 2),
        (
            "(:derived (p ?x) (q ?x))\n (:action a :parameters (?x) :effect (p ?x))",
            "derived predicate 'p' appears in an effect of action 'a'",
            3,
        ),
    ],
)
def test_bad_derived_predicates(rules: str, cause: str, line: int) -> None:
    text = f"(define (domain d) (:predicates (p ?x) (q ?x))\n {rules})"
    with pytest.raises(PDDLSemanticError, match=re.escape(cause)) as info:
        parse_domain(text, "d.pddl")
    assert info.value.line == line


def test_derived_atoms_are_not_given_in_init() -> None:
    domain = load_domain(FIXTURES / "circuit-derived" / "domain.pddl")
    text = (FIXTURES / "circuit-derived" / "p01.pddl").read_text()
    with pytest.raises(PDDLSemanticError, match="derived predicate 'powered' appears in ':init'"):
        parse_problem(text.replace("(source n1)", "(source n1) (powered n3)"), "p.pddl", domain)


def test_repeated_placeholders_only_in_declarations() -> None:
    domain = load_domain(FIXTURES / "relay-placeholders" / "domain.pddl")
    declared = domain.predicate("in")
    assert declared is not None and declared.arity == 2
    with pytest.raises(PDDLSemanticError, match="variable '\\?x' declared twice") as info:
        parse_domain(
            "(define (domain d) (:predicates (p ?x ?y))\n (:action a :parameters (?x ?x)))"
        )
    assert info.value.line == 2


def test_a_name_declared_as_constant_and_object_is_one_object() -> None:
    domain = load_domain(FIXTURES / "stacker-either" / "domain.pddl")
    text = (FIXTURES / "stacker-either" / "p02.pddl").read_text()
    problem = parse_problem(text.replace("yard - place", "yard dock - place"), domain=domain)
    assert objects_by_type(domain, problem)["place"] == ("dock", "yard")


def test_numeric_fluents_beyond_action_costs_stay_unsupported() -> None:
    text = (
        "(define (domain d) (:predicates (p)) (:functions (fuel))\n"
        " (:action a :effect (assign (fuel) 1)))"
    )
    with pytest.raises(UnsupportedError) as info:
        parse_domain(text)
    assert info.value.requirement == ":numeric-fluents"


def test_a_question_mark_starts_a_variable_inside_a_word() -> None:
    from artiplan.pddl.sexpr import Token, read_sexpr

    node = read_sexpr("(and (aircraft?a) (at ?x?y))", "<test>")
    first, second = node.items[1], node.items[2]
    assert [t.text for t in first.items if isinstance(t, Token)] == ["aircraft", "?a"]
    assert [t.text for t in second.items if isinstance(t, Token)] == ["at", "?x", "?y"]
