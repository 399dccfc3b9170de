"""Property: for random ADL domains, parse(format(domain)) == domain."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from artiplan.pddl.parser import parse_domain
from artiplan.pddl.syntax import (
    And,
    AndEffect,
    Atom,
    Constant,
    Domain,
    Effect,
    Equals,
    Exists,
    ForAll,
    ForAllEffect,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Predicate,
    Term,
    TypedName,
    Variable,
    When,
)
from artiplan.pddl.writer import format_domain

TYPES = (TypedName("block"), TypedName("cube", "block"), TypedName("place"))
PREDICATES = (
    Predicate("on", (TypedName("?a", "block"), TypedName("?b", "block"))),
    Predicate("clear", (TypedName("?a", "block"),)),
    Predicate("handempty"),
)
CONSTANTS = (TypedName("table", "place"), TypedName("c0", "cube"))
PARAMS = (TypedName("?x", "block"), TypedName("?y", "cube"))


def terms(names: tuple[str, ...]) -> st.SearchStrategy[Term]:
    variables = st.sampled_from(names).map(Variable)
    return variables | st.sampled_from(("table", "c0")).map(Constant)


def atoms(names: tuple[str, ...]) -> st.SearchStrategy[Atom]:
    return st.one_of(
        st.tuples(terms(names), terms(names)).map(lambda t: Atom("on", t)),
        terms(names).map(lambda t: Atom("clear", (t,))),
        st.just(Atom("handempty")),
    )


def formulas(names: tuple[str, ...], depth: int = 2) -> st.SearchStrategy[Formula]:
    leaf: st.SearchStrategy[Formula] = atoms(names) | st.tuples(
        terms(names), terms(names)
    ).map(lambda t: Equals(*t))
    if depth == 0:
        return leaf
    inner = formulas(names, depth - 1)
    fresh = f"?q{depth}"
    quantified = formulas((*names, fresh), depth - 1)
    variables = (TypedName(fresh, "cube"),)
    return st.one_of(
        leaf,
        inner.map(Not),
        st.lists(inner, max_size=3).map(lambda ps: And(tuple(ps))),
        st.lists(inner, min_size=1, max_size=3).map(lambda ps: Or(tuple(ps))),
        st.tuples(inner, inner).map(lambda t: Imply(*t)),
        quantified.map(lambda b: Exists(variables, b)),
        quantified.map(lambda b: ForAll(variables, b)),
    )


def effects(names: tuple[str, ...], depth: int = 2) -> st.SearchStrategy[Effect]:
    literal = st.tuples(atoms(names), st.booleans()).map(lambda t: Literal(*t))
    if depth == 0:
        return literal
    inner = effects(names, depth - 1)
    fresh = f"?e{depth}"
    return st.one_of(
        literal,
        st.lists(inner, max_size=3).map(lambda ps: AndEffect(tuple(ps))),
        st.tuples(formulas(names, 1), literal).map(lambda t: When(*t)),
        effects((*names, fresh), depth - 1).map(
            lambda b: ForAllEffect((TypedName(fresh, "block"),), b)
        ),
    )


@st.composite
def domains(draw: st.DrawFn) -> Domain:
    from artiplan.pddl.syntax import Action

    names = tuple(p.name for p in PARAMS)
    actions = tuple(
        Action(f"act{i}", PARAMS, draw(formulas(names)), draw(effects(names)))
        for i in range(draw(st.integers(1, 3)))
    )
    return Domain("random", frozenset({":adl"}), TYPES, CONSTANTS, PREDICATES, actions)


@settings(max_examples=25, deadline=None)
@given(domains())
def test_parse_of_format_is_identity(domain: Domain) -> None:
    assert parse_domain(format_domain(domain)) == domain
