"""The ontology as other tools see it: the shapes validated by pyshacl agree with the
knowledge base's own checking, the export loads in rdflib and owlready2, and an OWL 2 RL
reasoner (owlrl) derives from the TBox what the rules derive."""

from __future__ import annotations

from pathlib import Path

import pytest
from pyoxigraph import DefaultGraph, RdfFormat

from artiplan.formulations import Model
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.ontology import LinkReading, PerceptionInput, SceneKB, Source, resources, shapes
from artiplan.ontology.kb import run_rules
from artiplan.ontology.perception import perception_quads
from artiplan.ontology.vocabulary import AP, scene

rdflib = pytest.importorskip("rdflib")  # the kb extra

GRID = Grid(90)


def _kb(joints: int = 3) -> SceneKB:
    task = Instance("chain", ArticulatedObject.uniform(joints), GRID,
                    Configuration((3,) * joints, GRID), Configuration((1,) * joints, GRID),
                    Model.CONDITIONAL)
    return SceneKB.create(task)


BAD = [
    (("l1", 400.0), ("l2", 0.0), ("l3", 0.0)),
    (("l1", 10.0), ("l1", 20.0), ("l2", 0.0), ("l3", 0.0)),
    (("l1", 10.0), ("l3", 0.0)),
    (("l1", 10.0), ("l2", 0.0), ("l3", 0.0), ("l8", 1.0)),
    (("l1", 10.0), ("l2", 0.0), ("l3", 0.0)),  # a good one: no violation in either
]


@pytest.mark.slow
def test_pyshacl_agrees_with_the_knowledge_base() -> None:
    pyshacl = pytest.importorskip("pyshacl")
    shapes_graph = rdflib.Graph().parse(data=resources.text("shapes.ttl"), format="turtle")
    sh = rdflib.Namespace("http://www.w3.org/ns/shacl#")
    for readings in BAD:
        kb = _kb()
        node = scene("perception-1")
        perception = PerceptionInput(Source.TAGS,
                                     tuple(LinkReading(n, d) for n, d in readings))
        kb.store.extend(perception_quads(perception, 1))
        run_rules(kb.store, node, (resources.JOINT_ANGLE_RULE,), node)
        found = shapes.violations(kb.store, node, (DefaultGraph(), node))
        ours = {(v.constraint, v.link) for v in found}
        data = rdflib.Graph().parse(data=kb.export(RdfFormat.TURTLE), format="turtle")
        _, report, _ = pyshacl.validate(data, shacl_graph=shapes_graph, advanced=True)
        theirs = set()
        for result in report.subjects(rdflib.RDF.type, sh.ValidationResult):
            assert report.value(result, sh.focusNode) == rdflib.URIRef(node.value)
            constraint = str(report.value(result, sh.sourceConstraint)).rsplit("#", 1)[-1]
            message = str(report.value(result, sh.resultMessage))
            theirs.add((constraint, message.split(":", 1)[0]))
        assert ours == theirs, readings
        assert bool(ours) == (readings != BAD[-1])


def test_the_export_loads_in_rdflib_and_owlready2(tmp_path: Path) -> None:
    owlready2 = pytest.importorskip("owlready2")
    kb = _kb()
    kb.observe(Configuration((0, 1, 2), GRID), Source.TAGS)
    turtle = rdflib.Graph().parse(data=kb.export(RdfFormat.TURTLE), format="turtle")
    ap = rdflib.Namespace(AP)
    assert (rdflib.URIRef(scene("l2").value), rdflib.RDF.type, ap.Link) in turtle
    assert (ap.valueDeg, rdflib.RDF.type, rdflib.OWL.FunctionalProperty) in turtle
    xml = tmp_path / "scene.owl"
    xml.write_bytes(kb.export(RdfFormat.RDF_XML))
    assert len(rdflib.Graph().parse(xml, format="xml")) == len(turtle)
    world = owlready2.World()
    onto = world.get_ontology(xml.as_uri()).load()
    link = world.search_one(iri=AP + "Link")
    assert link is not None and isinstance(link, owlready2.ThingClass)
    links = {i.name for i in world.search(type=link)}
    assert {"l1", "l2", "l3"} <= links
    assert world.search_one(iri=AP + "connected") is not None
    assert onto is not None


def test_owlrl_derives_what_the_rules_derive_and_finds_no_inconsistency() -> None:
    owlrl = pytest.importorskip("owlrl")
    kb = _kb(2)
    graph = rdflib.Graph().parse(data=kb.export(RdfFormat.TURTLE), format="turtle")
    ap = rdflib.Namespace(AP)
    ruled = set(graph.subject_objects(ap.connected))
    for triple in list(graph.triples((None, ap.connected, None))):
        graph.remove(triple)  # leave connected to the reasoner alone
    owlrl.DeductiveClosure(owlrl.OWLRL_Semantics).expand(graph)
    assert set(graph.subject_objects(ap.connected)) == ruled
    # A violated disjointness or functional property is an error note of the reasoner's:
    # none on a scene the shapes accepted, one as soon as a link is also made a joint.
    errors = rdflib.URIRef("http://www.daml.org/2002/03/agents/agent-ont#error")
    assert not list(graph.objects(None, errors))
    graph.add((rdflib.URIRef(scene("l1").value), rdflib.RDF.type, ap.Joint))
    owlrl.DeductiveClosure(owlrl.OWLRL_Semantics).expand(graph)
    assert any("Disjoint" in str(e) for e in graph.objects(None, errors))


def test_kb_export_reason_writes_the_closure(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("owlrl")
    from artiplan.cli.main import main

    task = Instance("two", ArticulatedObject.uniform(2), GRID, Configuration((0, 1), GRID),
                    Configuration((1, 1), GRID), Model.BASIC)
    SceneKB.create(task, tmp_path / "scene.kb").close()
    out = tmp_path / "closed.ttl"
    assert main(["kb", "export", str(tmp_path / "scene.kb"), "--reason", "-o", str(out)]) == 0
    assert "0 inconsistencies" in capsys.readouterr().err
    closed = rdflib.Graph().parse(out, format="turtle")
    ap = rdflib.Namespace(AP)
    # l0 is stated a ReferenceLink only: the subclass axiom makes it a Link.
    assert (rdflib.URIRef(scene("l0").value), rdflib.RDF.type, ap.Link) in closed
