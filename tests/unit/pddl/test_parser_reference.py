"""Our parser against AI-Planning's ``pddl`` library: the same structure on the same files.

``pddl`` is the well-kept reference; ours exists because it is several times faster (see
``artiplan bench parser``). Where ``pddl`` rejects an input we accept, the case says why.
"""

from __future__ import annotations

from pathlib import Path

import pddl
import pytest
from pddl.exceptions import PDDLMissingRequirementError, PDDLValidationError
from pddl.logic.base import And as PAnd

from artiplan.pddl.parser import load_domain, load_problem
from artiplan.pddl.samples import BASIC_DOMAIN, basic_problem
from artiplan.pddl.syntax import OBJECT, And, Atom, Domain, Problem, type_names

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"


def _compare_domain(ours: Domain, path: Path) -> None:
    ref = pddl.parse_domain(path)
    assert ours.name == ref.name
    assert ours.requirements == {str(r) for r in ref.requirements}
    assert {p.name: p.arity for p in ours.predicates} == {
        p.name: p.arity for p in ref.predicates
    }
    # pddl lists only declared types; we also list a parent named only after '-'.
    ours_parents = {t.name: t.type for t in ours.types}
    assert {name: ours_parents[name] for name in ref.types} == {
        name: str(parent) if parent else OBJECT for name, parent in ref.types.items()
    }
    assert {c.name for c in ours.constants} == {c.name for c in ref.constants}
    ref_actions = {a.name: a for a in ref.actions}
    assert {a.name for a in ours.actions} == set(ref_actions)
    for action in ours.actions:
        params = [(v.name.lstrip("?"), frozenset(type_names(v.type))) for v in action.parameters]
        ref_params = [
            (v.name, frozenset(v.type_tags) if v.type_tags else frozenset({OBJECT}))
            for v in ref_actions[action.name].parameters
        ]
        assert params == ref_params, action.name


def _compare_problem(ours: Problem, path: Path) -> None:
    ref = pddl.parse_problem(path)
    assert ours.name == ref.name
    assert ours.domain_name == ref.domain_name
    # pddl keeps names' case; PDDL is case-insensitive and we lower-case.
    assert {o.name for o in ours.objects} == {o.name.lower() for o in ref.objects}
    # pddl keeps the initial state as a set, so duplicates collapse there; it lists the
    # numeric values among the atoms.
    values = {f"(= ({' '.join([v.name, *v.args])}) {v.value})" for v in ours.values}
    assert {str(a) for a in ours.init} | values == {str(a).lower() for a in ref.init}
    if isinstance(ours.goal, And) and all(isinstance(g, Atom) for g in ours.goal.parts):
        assert isinstance(ref.goal, PAnd)
        assert {str(g) for g in ours.goal.parts} == {str(g).lower() for g in ref.goal.operands}


def test_teriyaki_domains_and_problems_match_pddl(teriyaki: Path) -> None:
    for name in ("domain_m_0", "domain_m_25_B"):
        path = teriyaki / "domains" / f"{name}.pddl"
        _compare_domain(load_domain(path), path)
    domain = load_domain(teriyaki / "domains" / "domain_m_0.pddl")
    # pddl builds a Lark parser per call and takes ~0.1 s a problem: a sample of 20 suffices.
    for path in sorted((teriyaki / "problems").glob("*.pddl"))[::10]:
        _compare_problem(load_problem(path, domain), path)


def _fixture_domains() -> list[Path]:
    return sorted(FIXTURES.glob("*/domain.pddl"))


#: Fixtures (or single problems) pddl 0.5 rejects although they are valid PDDL, and why.
PDDL_REJECTS = {
    # A goal with exists/forall: pddl checks it against the problem's own requirements
    # (none here) and does not take :adl from the domain, as VAL and FD do.
    "lights-adl": PDDLMissingRequirementError,
    "stacker-either/p01.pddl": PDDLMissingRequirementError,
    "workshop-adl": PDDLMissingRequirementError,
}

#: Fixture domains pddl 0.5 rejects although FD and VAL read them, and why.
PDDL_REJECTS_DOMAIN = {
    # A cost fluent other than total-cost, (distance ?from ?to): pddl wants
    # :numeric-fluents for it; :action-costs allows it (FD and VAL agree).
    "courier-costs": PDDLValidationError,
    # IPC 2008's cost fluents, (travel-slow ?f1 ?f2) and (road-length ?l1 ?l2): the same.
    "ipc-elevators": PDDLValidationError,
    "ipc-transport": PDDLValidationError,
}


@pytest.mark.parametrize("domain_path", _fixture_domains(), ids=lambda p: p.parent.name)
def test_fixture_files_match_pddl(domain_path: Path) -> None:
    domain = load_domain(domain_path)
    domain_rejection = PDDL_REJECTS_DOMAIN.get(domain_path.parent.name)
    if domain_rejection is not None:
        with pytest.raises(domain_rejection):
            pddl.parse_domain(domain_path)
        return
    _compare_domain(domain, domain_path)
    problems = sorted(domain_path.parent.glob("p*.pddl"))
    assert problems, "every fixture domain has a problem"
    folder = domain_path.parent.name
    for path in problems:
        problem = load_problem(path, domain)
        rejection = PDDL_REJECTS.get(f"{folder}/{path.name}", PDDL_REJECTS.get(folder))
        if rejection is not None:
            with pytest.raises(rejection):
                pddl.parse_problem(path)
            assert problem.init, "ours reads it"
        else:
            _compare_problem(problem, path)


def test_generated_like_basic_problem_matches_pddl(tmp_path: Path) -> None:
    (tmp_path / "domain.pddl").write_text(BASIC_DOMAIN)
    (tmp_path / "problem.pddl").write_text(basic_problem(50, 30))
    domain = load_domain(tmp_path / "domain.pddl")
    _compare_domain(domain, tmp_path / "domain.pddl")
    problem = load_problem(tmp_path / "problem.pddl", domain)
    assert len(problem.init) == 12 + 3 * 50
    _compare_problem(problem, tmp_path / "problem.pddl")
