"""Typed access to the store's SPARQL answers: a SELECT's solutions, a CONSTRUCT's triples
(a query of the other kind is a bug in the data files, an :class:`InternalError`)."""

from __future__ import annotations

from collections.abc import Mapping

from pyoxigraph import (
    BlankNode,
    Literal,
    NamedNode,
    QuerySolutions,
    QueryTriples,
    Store,
    Triple,
    Variable,
)

from artiplan.errors import InternalError

Term = NamedNode | BlankNode | Literal | Triple


def solutions(store: Store, query: str, bindings: Mapping[str, Term] | None = None,
              ) -> QuerySolutions:
    """The solutions of the SELECT ``query``, ``$name`` pre-bound from ``bindings``."""
    substitutions: dict[Variable, Term] = {Variable(k): v for k, v in (bindings or {}).items()}
    answer = store.query(query, substitutions=substitutions)
    if not isinstance(answer, QuerySolutions):
        raise InternalError(f"not a SELECT query: {query[:60]!r}")
    return answer


def construct(store: Store, query: str, bindings: Mapping[str, Term] | None = None,
              ) -> QueryTriples:
    """The triples of the CONSTRUCT ``query``, ``$name`` pre-bound from ``bindings``."""
    substitutions: dict[Variable, Term] = {Variable(k): v for k, v in (bindings or {}).items()}
    answer = store.query(query, substitutions=substitutions)
    if not isinstance(answer, QueryTriples):
        raise InternalError(f"not a CONSTRUCT query: {query[:60]!r}")
    return answer
