"""The OWL 2 RL closure of the ontology and a scene, by an off-the-shelf reasoner (owlrl on
rdflib; the ``kb`` extra): what the TBox's axioms entail (sub-properties, inverses,
domains and ranges, types) and whether the scene contradicts it (disjoint classes sharing
an individual, a functional property with two values)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from artiplan.errors import InputError

_ERROR = "http://www.daml.org/2002/03/agents/agent-ont#error"


@dataclass(frozen=True, slots=True)
class Closure:
    """The closed graph (an ``rdflib.Graph``), how many triples the reasoner added, and
    the inconsistencies it found (none for a consistent scene)."""

    graph: Any
    inferred: int
    errors: tuple[str, ...]


def owl_rl_closure(turtle: bytes) -> Closure:
    """The OWL 2 RL closure of a Turtle document (``SceneKB.export``)."""
    try:
        import owlrl
        import rdflib
    except ImportError:
        raise InputError("reasoning needs rdflib and owlrl: pip install 'artiplan[kb]'"
                         ) from None
    graph = rdflib.Graph().parse(data=turtle, format="turtle")
    before = len(graph)
    owlrl.DeductiveClosure(owlrl.OWLRL_Semantics).expand(graph)
    errors = tuple(sorted(str(e) for e in graph.objects(None, rdflib.URIRef(_ERROR))))
    return Closure(graph, len(graph) - before, errors)
