"""Checking a perception against the shapes (``data/shapes.ttl``) before it is accepted.

The shapes are SHACL-SPARQL constraints on ``ap:AcceptedPerception``: every row a
constraint's SELECT returns for a focus node ``$this`` is one violation (SHACL 1.0, §5).
They are run here with ``$this`` pre-bound to the one perception being checked, on the
scene's own store over the structure and that perception's graph only, so that checking
costs the same with 1 or 1,000 perceptions stored;
``pyshacl`` validates the same file unchanged (the tests compare the two).
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass

from pyoxigraph import Literal, NamedNode, RdfFormat, Store

from artiplan.ontology import resources
from artiplan.ontology.sparql import STATIC, Graphs, solutions

SH = "http://www.w3.org/ns/shacl#"
_PLACEHOLDER = re.compile(r"\{[?$](\w+)\}")


@dataclass(frozen=True, slots=True)
class Constraint:
    """One SHACL-SPARQL constraint: its name, message template and SELECT (with prefixes)."""

    name: str
    message: str
    select: str


@dataclass(frozen=True, slots=True)
class Violation:
    """One broken constraint: which (its name), on which link or joint, and the message."""

    constraint: str
    link: str
    message: str

    def __str__(self) -> str:
        return f"{self.message} [{self.constraint}]"


@functools.cache
def constraints() -> tuple[Constraint, ...]:
    """The constraints of ``data/shapes.ttl``, in name order."""
    shapes = Store()
    shapes.load(resources.text("shapes.ttl"), format=RdfFormat.TURTLE)
    prefixes = "".join(
        f"PREFIX {row['prefix'].value}: <{row['namespace'].value}>\n"
        for row in solutions(
            shapes,
            f"SELECT ?prefix ?namespace WHERE {{ ?o <{SH}declare> ?d . "
            f"?d <{SH}prefix> ?prefix ; <{SH}namespace> ?namespace }}"
        )
    )
    rows = solutions(
        shapes,
        f"SELECT ?c ?message ?select WHERE {{ ?shape <{SH}sparql> ?c . "
        f"?c <{SH}message> ?message ; <{SH}select> ?select }} ORDER BY ?c"
    )
    return tuple(
        Constraint(row["c"].value.rsplit("#", 1)[-1], row["message"].value,
                   prefixes + row["select"].value)
        for row in rows
    )


def _text(term: object) -> str:
    if isinstance(term, Literal | NamedNode):
        return term.value
    return str(term)


def violations(store: Store, focus: NamedNode, graphs: Graphs = STATIC,
               ) -> tuple[Violation, ...]:
    """Every violation of the shapes by the perception ``focus`` in ``store``, read from
    ``graphs`` (the structure and the perception's own graph)."""
    found: list[Violation] = []
    for constraint in constraints():
        for row in solutions(store, constraint.select, {"this": focus}, graphs):
            def fill(match: re.Match[str], row: object = row) -> str:
                value = row[match.group(1)]  # type: ignore[index]
                return "?" if value is None else _text(value)

            link = row["link"]
            found.append(Violation(
                constraint.name,
                "?" if link is None else _text(link),
                _PLACEHOLDER.sub(fill, constraint.message),
            ))
    return tuple(sorted(found, key=lambda v: (v.link, v.constraint, v.message)))
