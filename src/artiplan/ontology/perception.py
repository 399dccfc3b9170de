"""A perception as it arrives (the perception JSON of docs/ontology.md, or the robot loop's
configuration) and as triples: what the scene saw, before the shapes check it.

Nothing here judges the values against the object: a link name that is not the object's, a
missing link or an angle out of range all become triples, and the shapes refuse them with
a report naming the link (:mod:`artiplan.ontology.shapes`). Only what cannot be said in
RDF at all (not JSON, a string for a number, NaN) is an :class:`InputError` here.
"""

from __future__ import annotations

import datetime
import math
from dataclasses import dataclass

from pyoxigraph import Quad

from artiplan.errors import InputError
from artiplan.instances.jsonio import read_json
from artiplan.model import Configuration
from artiplan.ontology.vocabulary import (
    RDF_TYPE,
    Source,
    ap,
    boolean,
    date_time,
    decimal,
    integer,
    scene,
)

FORMAT = "artiplan-perception"
VERSION = 1


@dataclass(frozen=True, slots=True)
class LinkReading:
    """One link in one perception: its orientation in degrees, or None if it was not seen."""

    link: str
    degrees: float | None
    confidence: float | None = None


@dataclass(frozen=True, slots=True)
class JointReading:
    """One joint's relative angle in degrees (a perception in the basic model's frame)."""

    joint: str
    degrees: float


@dataclass(frozen=True, slots=True)
class PerceptionInput:
    """A perception before it is checked: its source, time (ISO 8601, UTC) and readings —
    of links (absolute orientations) or of joints (relative angles), not both."""

    source: Source
    links: tuple[LinkReading, ...] = ()
    joints: tuple[JointReading, ...] = ()
    time: str | None = None

    @classmethod
    def of_configuration(cls, configuration: Configuration, source: Source) -> PerceptionInput:
        """Every link seen at the grid orientation ``configuration`` gives it."""
        links = tuple(
            LinkReading(f"l{i}", float(d)) for i, d in enumerate(configuration.degrees(), 1)
        )
        return cls(source, links)


def now() -> str:
    """The current UTC time in ISO 8601, to the microsecond."""
    return datetime.datetime.now(datetime.UTC).isoformat().replace("+00:00", "Z")


def _number(value: object, what: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{what} must be a number, got {value!r}", file=source)
    if not math.isfinite(value):
        raise InputError(f"{what} must be finite, got {value!r}", file=source)
    return float(value)


def _name(entry: dict[str, object], key: str, source: str, where: str) -> str:
    name = entry.get(key)
    if not isinstance(name, str) or not name or not name.isalnum():
        raise InputError(f"{where}: {key!r} must be a name like l1 or j1, got {name!r}",
                         file=source)
    return name


def _link(entry: object, source: str, where: str) -> LinkReading:
    if not isinstance(entry, dict):
        raise InputError(f"{where} must be an object", file=source)
    name = _name(entry, "link", source, where)
    unknown = sorted(set(entry) - {"link", "orientation_deg", "confidence", "seen"})
    if unknown:
        raise InputError(f"{where} ({name}): unknown field {unknown[0]!r}", file=source)
    seen = entry.get("seen", True)
    if not isinstance(seen, bool):
        raise InputError(f"{where} ({name}): 'seen' must be true or false", file=source)
    degrees = entry.get("orientation_deg")
    value = None if degrees is None else _number(degrees, f"{where} ({name}) orientation_deg",
                                                 source)
    if seen and value is None:
        raise InputError(f"{where} ({name}): a seen link needs orientation_deg "
                         "(or \"seen\": false)", file=source)
    if not seen and value is not None:
        raise InputError(f"{where} ({name}): an unseen link has no orientation_deg",
                         file=source)
    confidence = entry.get("confidence")
    conf = None if confidence is None else _number(confidence, f"{where} ({name}) confidence",
                                                   source)
    return LinkReading(name, value, conf)


def _joint(entry: object, source: str, where: str) -> JointReading:
    if not isinstance(entry, dict):
        raise InputError(f"{where} must be an object", file=source)
    name = _name(entry, "joint", source, where)
    unknown = sorted(set(entry) - {"joint", "angle_deg"})
    if unknown:
        raise InputError(f"{where} ({name}): unknown field {unknown[0]!r}", file=source)
    return JointReading(name, _number(entry.get("angle_deg"), f"{where} ({name}) angle_deg",
                                      source))


def perception_from_json(text: str, source: str = "<string>") -> PerceptionInput:
    """Read a perception document (docs/ontology.md); errors name ``source`` and the cause."""
    document = read_json(text, source)
    if not isinstance(document, dict):
        raise InputError("a perception must be a JSON object", file=source)
    if document.get("format") != FORMAT or document.get("version") != VERSION:
        raise InputError(f'not a perception: expected "format": "{FORMAT}", '
                         f'"version": {VERSION}', file=source)
    unknown = sorted(set(document) - {"format", "version", "source", "time", "links", "joints"})
    if unknown:
        raise InputError(f"unknown field {unknown[0]!r}", file=source)
    try:
        kind = Source.parse(document.get("source"))
    except ValueError as error:
        raise InputError(str(error), file=source) from None
    time = document.get("time")
    if time is not None:
        if not isinstance(time, str):
            raise InputError("'time' must be an ISO 8601 string", file=source)
        try:
            datetime.datetime.fromisoformat(time)
        except ValueError:
            raise InputError(f"'time' {time!r} is not ISO 8601", file=source) from None
    links, joints = document.get("links", []), document.get("joints", [])
    if not isinstance(links, list) or not isinstance(joints, list):
        raise InputError("'links' and 'joints' must be lists", file=source)
    if bool(links) == bool(joints):
        raise InputError("a perception gives either 'links' or 'joints' (one of them)",
                         file=source)
    return PerceptionInput(
        kind,
        tuple(_link(e, source, f"links[{k}]") for k, e in enumerate(links)),
        tuple(_joint(e, source, f"joints[{k}]") for k, e in enumerate(joints)),
        time,
    )


def header_quads(perception: PerceptionInput, sequence: int, kind: str) -> list[Quad]:
    """``perception`` as the ``sequence``-th, of class ``kind`` (``AcceptedPerception``
    or ``RefusedPerception``): its time and source, no readings; in its own named graph
    (the perception's node names it), as everything said about it."""
    p = scene(f"perception-{sequence}")
    return [
        Quad(p, RDF_TYPE, ap("Perception"), p),
        Quad(p, RDF_TYPE, ap(kind), p),
        Quad(p, ap("sequence"), integer(sequence), p),
        Quad(p, ap("time"), date_time(perception.time or now()), p),
        Quad(p, ap("source"), perception.source.term, p),
        Quad(p, ap("describes"), scene("object"), p),
    ]


def perception_quads(perception: PerceptionInput, sequence: int) -> list[Quad]:
    """The triples that state ``perception`` as the ``sequence``-th, before any rule (a
    candidate ``AcceptedPerception``: removed if the shapes refuse it)."""
    p = scene(f"perception-{sequence}")
    quads = header_quads(perception, sequence, "AcceptedPerception")
    for k, reading in enumerate(perception.links):
        # Numbered, not named by link: two readings of one link stay two (and are refused).
        o = scene(f"perception-{sequence}-o{k}")
        quads += [
            Quad(p, ap("orientation"), o, p),
            Quad(o, RDF_TYPE, ap("Orientation"), p),
            Quad(o, ap("ofLink"), scene(reading.link), p),
        ]
        if reading.degrees is None:
            quads.append(Quad(o, ap("unseen"), boolean(True), p))
        else:
            quads.append(Quad(o, ap("valueDeg"), decimal(reading.degrees), p))
        if reading.confidence is not None:
            quads.append(Quad(o, ap("confidence"), decimal(reading.confidence), p))
    for angle in perception.joints:
        # Named by joint, as the rules name derived joint angles: two readings of one
        # joint are one node with two values (and are refused).
        ja = scene(f"perception-{sequence}-{angle.joint}")
        quads += [
            Quad(p, ap("jointAngle"), ja, p),
            Quad(ja, RDF_TYPE, ap("JointAngle"), p),
            Quad(ja, ap("ofJoint"), scene(angle.joint), p),
            Quad(ja, ap("valueDeg"), decimal(angle.degrees), p),
        ]
    return quads
