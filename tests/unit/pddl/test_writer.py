"""Writer: parsing the formatted text gives back the same tree."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.pddl.parser import load_domain, load_problem, parse_domain, parse_problem
from artiplan.pddl.samples import BASIC_DOMAIN, basic_problem
from artiplan.pddl.writer import format_domain, format_problem

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"

ADL = """(define (domain adl)
  (:requirements :adl)
  (:types b - a a c)
  (:constants k - b)
  (:predicates (p ?x - a) (q ?x ?y) (r))
  (:action act
    :parameters (?x - a ?y - c)
    :precondition (and (or (p ?x) (not (q ?x ?y))) (imply (r) (= ?x k))
                       (exists (?z - b) (q ?z ?z)) (forall (?z) (not (q ?z k))))
    :effect (and (r) (not (p ?x))
                 (forall (?z - b) (when (and (p ?z) (q ?z ?y)) (and (not (p ?z)) (q ?y ?z)))))))
"""


@pytest.mark.parametrize("text", [ADL, BASIC_DOMAIN], ids=["adl", "basic"])
def test_domain_round_trip(text: str) -> None:
    domain = parse_domain(text)
    again = parse_domain(format_domain(domain))
    assert again == domain
    assert format_domain(again) == format_domain(domain)


def test_problem_round_trip() -> None:
    domain = parse_domain(BASIC_DOMAIN)
    problem = parse_problem(basic_problem(7, 45), domain=domain)
    again = parse_problem(format_problem(problem), domain=domain)
    assert again == problem
    assert len(again.init) == 8 + 3 * 7


def test_teriyaki_round_trip(teriyaki: Path) -> None:
    for name in ("domain_m_0", "domain_m_25_B"):
        domain = load_domain(teriyaki / "domains" / f"{name}.pddl")
        assert parse_domain(format_domain(domain)) == domain
    text = (teriyaki / "problems" / "p00007.pddl").read_text()
    problem = parse_problem(text, domain=domain)
    assert parse_problem(format_problem(problem), domain=domain) == problem


@pytest.mark.parametrize(
    "path", sorted(FIXTURES.glob("*/domain.pddl")), ids=lambda p: p.parent.name
)
def test_fixture_round_trip(path: Path) -> None:
    domain = load_domain(path)
    assert parse_domain(format_domain(domain)) == domain
    for problem_path in sorted(path.parent.glob("p*.pddl")):
        problem = load_problem(problem_path, domain)
        assert parse_problem(format_problem(problem), domain=domain) == problem


def test_requirements_core_first_then_alphabetical() -> None:
    from artiplan.pddl.writer import format_requirements

    names = frozenset({":conditional-effects", ":typing", ":strips", ":adl", ":equality"})
    assert format_requirements(names) == (
        "(:requirements :strips :typing :equality :adl :conditional-effects)"
    )
    assert format_requirements(frozenset()) == ""


def test_block_layout_one_conjunct_per_line_after_comments() -> None:
    text = format_domain(parse_domain(ADL), comments=("made here", ""))
    lines = text.splitlines()
    assert lines[:3] == ["; made here", ";", "(define (domain adl)"]
    assert "  (:types b - a a c)" in lines
    assert "    :effect (and" in lines and "      (r)" in lines
    assert text.endswith(")))))))\n")
