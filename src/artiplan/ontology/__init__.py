"""The scene knowledge base as an OWL ontology: TBox, scene, shapes, rules and queries as
data files, a SPARQL store, an append-only journal on disk (docs/ontology.md)."""

from artiplan.ontology.kb import (
    Deviation,
    HistoryEntry,
    PerceptionResult,
    QueryResult,
    SceneKB,
    Verdict,
)
from artiplan.ontology.perception import (
    JointReading,
    LinkReading,
    PerceptionInput,
    perception_from_json,
)
from artiplan.ontology.shapes import Violation
from artiplan.ontology.vocabulary import Source

__all__ = [
    "Deviation",
    "HistoryEntry",
    "JointReading",
    "LinkReading",
    "PerceptionInput",
    "PerceptionResult",
    "QueryResult",
    "SceneKB",
    "Source",
    "Verdict",
    "Violation",
    "perception_from_json",
]
