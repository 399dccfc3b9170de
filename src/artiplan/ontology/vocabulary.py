"""The ontology's names: the TBox namespace, the scene's individuals and the perception
sources (docs/explanation/layout.md, ``artiplan.ontology``; docs/ontology.md)."""

from __future__ import annotations

import enum

from pyoxigraph import Literal, NamedNode

#: The TBox (``data/tbox.ttl``).
AP = "http://artiplan.org/ontology#"
#: The individuals of one knowledge base (one scene per file, so one namespace suffices).
SCENE = "http://artiplan.org/scene#"
RDF_TYPE = NamedNode("http://www.w3.org/1999/02/22-rdf-syntax-ns#type")
XSD = "http://www.w3.org/2001/XMLSchema#"


def ap(name: str) -> NamedNode:
    """The TBox term ``ap:name``."""
    return NamedNode(AP + name)


def scene(name: str) -> NamedNode:
    """The scene individual ``name`` (``l3``, ``j2``, ``d90``, ``perception-7``…)."""
    return NamedNode(SCENE + name)


#: The named graph of the current belief (``rules/belief.ru`` keeps it): each link's
#: believed bin and the perception it was believed from.
BELIEF_GRAPH = NamedNode(SCENE + "belief")


def integer(value: int) -> Literal:
    """An ``xsd:integer`` literal."""
    return Literal(str(value), datatype=NamedNode(XSD + "integer"))


def decimal(value: float | int | str) -> Literal:
    """An ``xsd:decimal`` literal (finite values only: the caller checks)."""
    text = value if isinstance(value, str) else repr(float(value))
    if "e" in text or "E" in text:  # xsd:decimal has no exponent
        text = format(float(text), "f")
    return Literal(text, datatype=NamedNode(XSD + "decimal"))


def string(value: str) -> Literal:
    """An ``xsd:string`` literal."""
    return Literal(value)


def boolean(value: bool) -> Literal:
    """An ``xsd:boolean`` literal."""
    return Literal("true" if value else "false", datatype=NamedNode(XSD + "boolean"))


def date_time(value: str) -> Literal:
    """An ``xsd:dateTime`` literal from its ISO text."""
    return Literal(value, datatype=NamedNode(XSD + "dateTime"))


class Source(enum.Enum):
    """Where a perception comes from (the TBox's ``ap:Source`` individuals)."""

    TAGS = "tags"  # ArUco tags on the links
    DEPTH = "depth"  # a depth image
    TRUTH = "truth"  # the simulator's true pose
    TASK = "task"  # a task file's initial configuration
    LOOP = "loop"  # the robot loop's post-processed percept, already on the grid

    @property
    def term(self) -> NamedNode:
        """The source's individual in the TBox."""
        return ap(self.value.capitalize())

    @classmethod
    def parse(cls, text: object) -> Source:
        """The source named ``text``; anything else is a ValueError naming the known ones."""
        for source in cls:
            if source.value == text:
                return source
        known = ", ".join(s.value for s in cls)
        raise ValueError(f"unknown source {text!r} (known: {known})")
