"""Typed access to the store's SPARQL answers, with ``$name`` variables pre-bound.

Pre-binding (SHACL 1.0 §5.3.1, and how the rules and queries here use ``$this``,
``$state``, ``$variant``) is done by substitution in the text: the variable becomes the
constant it is bound to, so every pattern that names it is an index lookup — nested groups
(OPTIONAL, UNION, EXISTS, sub-queries) included. Bound to a join after the fact, a rule on
one perception would scan every perception of the history. A ``$name`` in a SELECT's
projection or a GROUP BY is dropped first (SHACL requires ``$this`` projected).

Each query reads the graphs it is given as its default graph (:data:`Graphs`): the store's
default graph alone unless told, a perception's own graph with it, or the union of all
(the history).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Mapping
from typing import TypeVar

from pyoxigraph import DefaultGraph, Literal, NamedNode, QuerySolutions, QueryTriples, Store

from artiplan.errors import InternalError

Term = NamedNode | Literal
#: Which graphs a query reads as its default graph: the store's default graph (the TBox,
#: the scene's structure and the goal) and the named graphs given (a perception's own, the
#: belief's); None for the union of every graph (the history).
Graphs = tuple[NamedNode | DefaultGraph, ...] | None
#: The store's default graph alone.
STATIC: Graphs = (DefaultGraph(),)


@functools.cache
def _template(query: str, names: tuple[str, ...]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """``query`` split at its ``$name`` uses (the projection's and GROUP BY's dropped):
    the text pieces and, between them, which name goes there. Cached: the data files'
    queries are few and bound again for every perception."""
    for name in names:
        query = re.sub(rf"((?:SELECT|GROUP BY)(?:\s+DISTINCT)?(?:\s+[?$]\w+)*?)\s+"
                       rf"\${name}\b", r"\1", query)
    if not names:
        return (query,), ()
    pieces = re.split(r"\$(" + "|".join(map(re.escape, names)) + r")\b", query)
    return tuple(pieces[0::2]), tuple(pieces[1::2])


def bind(query: str, bindings: Mapping[str, Term] | None) -> str:
    """``query`` with every ``$name`` of ``bindings`` replaced by its constant."""
    given = bindings or {}
    pieces, names = _template(query, tuple(sorted(given)))
    constants = {n: f"<{t.value}>" if isinstance(t, NamedNode) else str(t)
                 for n, t in given.items()}
    out = [pieces[0]]
    for name, piece in zip(names, pieces[1:], strict=True):
        out += [constants[name], piece]
    return "".join(out)


Answer = TypeVar("Answer", QuerySolutions, QueryTriples)


def _answer(store: Store, query: str, bindings: Mapping[str, Term] | None,
            kind: type[Answer], graphs: Graphs) -> Answer:
    if graphs is None:
        answer = store.query(bind(query, bindings), use_default_graph_as_union=True)
    else:
        answer = store.query(bind(query, bindings), default_graph=list(graphs))
    if not isinstance(answer, kind):
        raise InternalError(f"not a {kind.__name__} answer: {query[:60]!r}")
    return answer


def solutions(store: Store, query: str, bindings: Mapping[str, Term] | None = None,
              graphs: Graphs = STATIC) -> QuerySolutions:
    """The solutions of the SELECT ``query`` over ``graphs``, ``$name`` pre-bound from
    ``bindings``."""
    return _answer(store, query, bindings, QuerySolutions, graphs)


def construct(store: Store, query: str, bindings: Mapping[str, Term] | None = None,
              graphs: Graphs = STATIC) -> QueryTriples:
    """The triples of the CONSTRUCT ``query`` over ``graphs``, ``$name`` pre-bound from
    ``bindings``."""
    return _answer(store, query, bindings, QueryTriples, graphs)


def update(store: Store, query: str, bindings: Mapping[str, Term] | None = None) -> None:
    """Run the SPARQL update ``query``, ``$name`` pre-bound from ``bindings``."""
    store.update(bind(query, bindings))


__all__ = ["STATIC", "Graphs", "Term", "bind", "construct", "solutions", "update"]
