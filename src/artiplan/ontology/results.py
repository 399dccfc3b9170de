"""What the knowledge base answers: verdicts on perceptions, history entries, the
monitor's deviations, and SPARQL rows as typed Python values."""

from __future__ import annotations

import datetime
import decimal
import enum
from dataclasses import dataclass

from pyoxigraph import BlankNode, Literal, NamedNode

from artiplan.ontology.shapes import Violation


class Verdict(enum.Enum):
    """What became of a perception."""

    ACCEPTED = "accepted"
    REFUSED = "refused"


@dataclass(frozen=True, slots=True)
class PerceptionResult:
    """The verdict on one perception, its number in the history and, if refused, why."""

    verdict: Verdict
    sequence: int
    violations: tuple[Violation, ...] = ()

    @property
    def accepted(self) -> bool:
        """Whether the belief now follows this perception."""
        return self.verdict is Verdict.ACCEPTED

    def report(self) -> str:
        """One line per violation (link: what is wrong [constraint]), or that it was accepted."""
        if self.accepted:
            return f"perception {self.sequence}: accepted"
        lines = [f"perception {self.sequence}: refused, the belief is unchanged"]
        lines += [f"  {v}" for v in self.violations]
        return "\n".join(lines)


@dataclass(frozen=True, slots=True)
class HistoryEntry:
    """One perception of the history."""

    sequence: int
    time: str
    source: str
    accepted: bool
    seen: int  # how many links it gave an orientation
    report: str  # why it was refused ("" if accepted)


@dataclass(frozen=True, slots=True)
class Deviation:
    """A link whose belief differs from a manipulation's expected effect."""

    link: str
    believed: str
    expected: str


#: A typed value of a query row: numbers as int/Decimal/float, booleans, dates, the rest
#: (IRIs, strings, blank nodes) as str; None where a variable is unbound.
Value = int | float | decimal.Decimal | bool | datetime.datetime | str | None


@dataclass(frozen=True, slots=True)
class QueryResult:
    """The answer to a SPARQL query: SELECT rows, an ASK boolean (one row, column ``ask``)
    or CONSTRUCT triples (columns subject, predicate, object)."""

    columns: tuple[str, ...]
    rows: tuple[tuple[Value, ...], ...]


_NUMBERS = {
    "integer": int, "int": int, "long": int, "short": int, "nonNegativeInteger": int,
    "positiveInteger": int, "decimal": decimal.Decimal, "double": float, "float": float,
}


def typed(term: object) -> Value:
    """The Python value of an RDF term (see :data:`Value`)."""
    if term is None:
        return None
    if isinstance(term, Literal):
        kind = term.datatype.value.rsplit("#", 1)[-1]
        try:
            if kind in _NUMBERS:
                return _NUMBERS[kind](term.value)  # type: ignore[no-any-return]
            if kind == "boolean":
                return term.value in ("true", "1")
            if kind == "dateTime":
                return datetime.datetime.fromisoformat(term.value)
        except (ValueError, decimal.InvalidOperation):
            return term.value
        return term.value
    if isinstance(term, NamedNode | BlankNode):
        return term.value if isinstance(term, NamedNode) else f"_:{term.value}"
    return str(term)
