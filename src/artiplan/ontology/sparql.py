"""Typed access to the store's SPARQL answers, with ``$name`` variables pre-bound.

Pre-binding (SHACL 1.0 §5.3.1, and how the rules and queries here use ``$this``,
``$state``, ``$variant``) is done by substitution in the text: the variable becomes the
constant it is bound to, so every pattern that names it is an index lookup — nested groups
(OPTIONAL, UNION, EXISTS, sub-queries) included. Bound to a join after the fact, a rule on
one perception would scan every perception of the history. A ``$name`` in a SELECT's
projection or a GROUP BY is dropped first (SHACL requires ``$this`` projected).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Mapping
from typing import TypeVar

from pyoxigraph import Literal, NamedNode, QuerySolutions, QueryTriples, Store

from artiplan.errors import InternalError

Term = NamedNode | Literal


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
            kind: type[Answer]) -> Answer:
    answer = store.query(bind(query, bindings))
    if not isinstance(answer, kind):
        raise InternalError(f"not a {kind.__name__} answer: {query[:60]!r}")
    return answer


def solutions(store: Store, query: str, bindings: Mapping[str, Term] | None = None,
              ) -> QuerySolutions:
    """The solutions of the SELECT ``query``, ``$name`` pre-bound from ``bindings``."""
    return _answer(store, query, bindings, QuerySolutions)


def construct(store: Store, query: str, bindings: Mapping[str, Term] | None = None,
              ) -> QueryTriples:
    """The triples of the CONSTRUCT ``query``, ``$name`` pre-bound from ``bindings``."""
    return _answer(store, query, bindings, QueryTriples)


def update(store: Store, query: str, bindings: Mapping[str, Term] | None = None) -> None:
    """Run the SPARQL update ``query``, ``$name`` pre-bound from ``bindings``."""
    store.update(bind(query, bindings))


__all__ = ["Term", "bind", "construct", "solutions", "update"]
