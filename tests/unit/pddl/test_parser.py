"""Parser: the tree it builds, case and comments, types and constants, and located errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.errors import PDDLSemanticError, PDDLSyntaxError, UnsupportedError
from artiplan.pddl.parser import load_domain, load_problem, parse_domain, parse_problem
from artiplan.pddl.syntax import (
    And,
    AndEffect,
    Atom,
    Constant,
    Equals,
    ForAllEffect,
    Literal,
    Not,
    Or,
    TypedName,
    Variable,
    When,
)

DOMAIN = """; a comment before everything
(define (domain Toy) ; trailing comment
  (:requirements :strips :typing :equality :adl)
  (:types link joint - part  part)
  (:constants L0 - link)
  (:predicates (At ?l - link ?j - joint) (free ?l - link) (part-ok ?p - part))
  (:action MOVE
    :parameters (?l - link ?j ?k - joint)
    :precondition (and (at ?l ?j) (not (= ?j ?k)) (or (free ?l) (free l0)))
    :effect (and (not (at ?l ?j)) (AT ?l ?k)
                 (forall (?m - link) (when (free ?m) (not (free ?m))))))
)
"""

PROBLEM = """(define (problem p1) (:domain toy)
  (:objects l1 - link j1 j2 - joint)
  (:init (at l1 j1) (free l0))
  (:goal (and (at l1 j2))))
"""


def test_domain_tree_is_lower_cased_and_typed() -> None:
    domain = parse_domain(DOMAIN)
    assert domain.name == "toy"
    assert domain.requirements == {":strips", ":typing", ":equality", ":adl"}
    assert domain.type_parents() == {"link": "part", "joint": "part", "part": "object",
                                     "object": "object"}
    assert domain.constants == (TypedName("l0", "link"),)
    assert [p.name for p in domain.predicates] == ["at", "free", "part-ok"]
    action = domain.action("move")
    assert action is not None
    assert action.parameters == (
        TypedName("?l", "link"), TypedName("?j", "joint"), TypedName("?k", "joint")
    )
    assert action.precondition == And((
        Atom("at", (Variable("?l"), Variable("?j"))),
        Not(Equals(Variable("?j"), Variable("?k"))),
        Or((Atom("free", (Variable("?l"),)), Atom("free", (Constant("l0"),)))),
    ))
    assert isinstance(action.effect, AndEffect)
    assert action.effect.parts[0] == Literal(Atom("at", (Variable("?l"), Variable("?j"))), True)
    forall = action.effect.parts[2]
    assert isinstance(forall, ForAllEffect)
    assert isinstance(forall.body, When)
    assert action.line == 7


def test_problem_tree_and_domain_check() -> None:
    domain = parse_domain(DOMAIN)
    problem = parse_problem(PROBLEM, "p.pddl", domain)
    assert problem.domain_name == "toy"
    assert problem.objects[2] == TypedName("j2", "joint")
    assert problem.init == (Atom("at", (Constant("l1"), Constant("j1"))),
                            Atom("free", (Constant("l0"),)))
    assert problem.goal == And((Atom("at", (Constant("l1"), Constant("j2"))),))


def test_glued_type_dash_as_in_teriyaki() -> None:
    domain = parse_domain("(define (domain d) (:types a) (:predicates (p ?x -a)))")
    assert domain.predicates[0].parameters == (TypedName("?x", "a"),)


@pytest.mark.parametrize(
    ("text", "line", "cause"),
    [
        ("(define (domain d)\n (:predicates (p ?x)\n", 3, "expected ')'"),
        ("(define (domain d))\n)", 2, "unexpected ')'"),
        ("(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x)\n"
         "  :precondition (and (p ?y))))", 4, "undeclared variable '?y'"),
        ("(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x)\n"
         "  :effect (q ?x)))", 4, "unknown predicate 'q'"),
        ("(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x)\n"
         "  :effect (p ?x ?x)))", 4, "takes 1 argument(s) but is given 2"),
        ("(define (domain d)\n (:predicates (p ?x - thing)))", 2, "unknown type 'thing'"),
        ("(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters ()\n"
         "  :effect (p c1)))", 4, "unknown object or constant 'c1'"),
        ("(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x)\n"
         "  :foo (p ?x)))", 4, "expected ':parameters'"),
        ("(define (problem d)\n (:predicates))", 1, "expected '(domain name)'"),
    ],
)
def test_errors_name_line_and_cause(text: str, line: int, cause: str) -> None:
    with pytest.raises((PDDLSyntaxError, PDDLSemanticError)) as info:
        parse_domain(text, "bad.pddl")
    assert info.value.file == "bad.pddl"
    assert info.value.line == line
    assert cause in info.value.message
    assert str(info.value).startswith(f"bad.pddl:{line}: ")


@pytest.mark.parametrize(
    ("text", "requirement", "line"),
    [
        ("(define (domain d)\n (:requirements :strips :durative-actions))", ":durative-actions", 2),
        ("(define (domain d)\n (:requirements :strips)\n (:functions (fuel) - object))",
         ":object-fluents", 3),
        ("(define (domain d) (:predicates (p)) (:functions (fuel))\n (:action a :parameters ()\n"
         " :effect (increase (fuel) 1)))", ":numeric-fluents", 3),
        ("(define (domain d) (:predicates (p)) (:functions (total-cost))\n"
         " (:action a :parameters ()\n :effect (when (p)\n (increase (total-cost) 1))))",
         ":numeric-fluents", 4),
        ("(define (domain d) (:predicates (p)) (:functions (total-cost))\n"
         " (:action a :parameters ()\n :effect (and (p) (increase (total-cost) 1.5))))",
         ":numeric-fluents", 3),
        ("(define (domain d) (:predicates (p)) (:functions (f))\n (:action a :parameters ()\n"
         " :precondition (> (f) 1) :effect (p)))", ":numeric-fluents", 3),
        ("(define (domain d)\n (:requirements :fluents))", ":fluents", 2),
    ],
)
def test_unsupported_requirements_are_named(text: str, requirement: str, line: int) -> None:
    with pytest.raises(UnsupportedError) as info:
        parse_domain(text, "u.pddl")
    assert info.value.requirement == requirement
    assert info.value.line == line


def test_problem_semantic_errors() -> None:
    domain = parse_domain(DOMAIN)
    bad_object = PROBLEM.replace("(at l1 j2)", "(at l1 j9)")
    with pytest.raises(PDDLSemanticError, match="unknown object 'j9'") as info:
        parse_problem(bad_object, "p.pddl", domain)
    assert info.value.line == 4
    with pytest.raises(PDDLSemanticError, match="unknown predicate 'gone'"):
        parse_problem(PROBLEM.replace("(free l0)", "(gone l0)"), "p.pddl", domain)
    with pytest.raises(PDDLSemanticError, match="unknown function 'total-cost'"):
        parse_problem(PROBLEM.replace("(free l0)", "(= (total-cost) 0)"), "p.pddl", domain)
    with pytest.raises(UnsupportedError) as unsupported:
        parse_problem(
            PROBLEM.replace("(at l1 j2))))", "(at l1 j2)))\n (:metric maximize (total-cost)))")
        )
    assert unsupported.value.requirement == ":numeric-fluents"


def test_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(Exception, match="no such file"):
        load_domain(tmp_path / "absent.pddl")


def test_teriyaki_files_parse(teriyaki: Path) -> None:
    macro = load_domain(teriyaki / "domains" / "domain_m_25_B.pddl")
    assert len(macro.actions) == 7
    assert macro.predicate("affected") is not None
    assert macro.predicate("affected").arity == 3  # type: ignore[union-attr]
    problems = sorted((teriyaki / "problems").glob("*.pddl"))
    assert len(problems) == 200
    for path in problems:
        problem = load_problem(path, macro)
        assert len(problem.objects) == 2 + 4 + 3 + 24
        assert isinstance(problem.goal, And)
