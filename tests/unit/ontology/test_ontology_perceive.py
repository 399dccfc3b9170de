"""Perceptions: checked by the shapes before they are accepted (a report naming link and
constraint, the belief intact), reasoned over by the rules, kept in the history."""

from __future__ import annotations

import datetime
import decimal

import pytest

from artiplan.errors import InputError
from artiplan.formulations import Model
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.ontology import (
    JointReading,
    LinkReading,
    PerceptionInput,
    SceneKB,
    Source,
    perception_from_json,
)
from artiplan.plan import PlanStep

GRID = Grid(90)


def _kb() -> SceneKB:
    task = Instance("three", ArticulatedObject.uniform(3), GRID,
                    Configuration((3, 2, 3), GRID), Configuration((1, 2, 1), GRID),
                    Model.CONDITIONAL, seed=1)
    return SceneKB.create(task)


def _links(*readings: tuple[str, float | None]) -> PerceptionInput:
    return PerceptionInput(Source.TAGS, tuple(LinkReading(n, d) for n, d in readings))


@pytest.mark.parametrize(
    ("readings", "link", "constraint"),
    [
        ((("l1", 400.0), ("l2", 0.0), ("l3", 0.0)), "l1", "RangeConstraint"),
        ((("l1", -1.0), ("l2", 0.0), ("l3", 0.0)), "l1", "RangeConstraint"),
        ((("l1", 10.0), ("l1", 20.0), ("l2", 0.0), ("l3", 0.0)), "l1",
         "OneOrientationConstraint"),
        ((("l1", 10.0), ("l3", 0.0)), "l2", "EverLinkConstraint"),
        ((("l1", 10.0), ("l2", 0.0), ("l3", 0.0), ("l7", 5.0)), "l7", "StructureConstraint"),
        ((("l0", 10.0), ("l1", 10.0), ("l2", 0.0), ("l3", 0.0)), "l0", "StructureConstraint"),
    ],
)
def test_a_bad_perception_is_refused_naming_link_and_constraint(
    readings: tuple[tuple[str, float | None], ...], link: str, constraint: str
) -> None:
    kb = _kb()
    before = kb.belief()
    result = kb.perceive(_links(*readings))
    assert not result.accepted
    assert (link, constraint) in {(v.link, v.constraint) for v in result.violations}
    assert link in result.report() and constraint in result.report()
    assert kb.belief() == before
    assert kb.problem_text() == _kb().problem_text()  # nothing of it reached the problem
    last = kb.history()[-1]
    assert not last.accepted and constraint in last.report


def test_confidence_out_of_range_is_refused() -> None:
    kb = _kb()
    bad = PerceptionInput(Source.DEPTH, (LinkReading("l1", 0.0, 1.5), LinkReading("l2", 0.0),
                                         LinkReading("l3", 0.0)))
    result = kb.perceive(bad)
    assert [(v.link, v.constraint) for v in result.violations] == [
        ("l1", "ConfidenceConstraint")]


def test_an_unseen_link_keeps_the_bin_it_was_last_seen_at() -> None:
    kb = _kb()
    assert kb.perceive(_links(("l1", 88.0), ("l2", None), ("l3", 2.0))).accepted
    assert kb.belief().degrees() == (90, 180, 0)  # l2 from the task, l1 and l3 binned
    assert kb.perceive(_links(("l1", None), ("l2", 271.0), ("l3", None))).accepted
    assert kb.belief().degrees() == (90, 270, 0)


def test_joint_angles_are_derived_both_ways() -> None:
    kb = _kb()
    # Given as joint angles, the orientations are their running sums (forward kinematics).
    angles = (JointReading("j1", 90.0), JointReading("j2", 90.0), JointReading("j3", 270.0))
    assert kb.perceive(PerceptionInput(Source.TRUTH, joints=angles)).accepted
    assert kb.belief().degrees() == (90, 180, 90)
    # Given as orientations, the joint angles are their differences.
    assert kb.perceive(_links(("l1", 180.0), ("l2", 90.0), ("l3", 95.0))).accepted
    rows = kb.query(
        "SELECT ?joint ?value ?bin WHERE { scene:perception-2 ap:jointAngle ?a . "
        "?a ap:ofJoint/ap:pddlName ?joint ; ap:valueDeg ?value ; ap:bin/ap:degrees ?bin } "
        "ORDER BY ?joint").rows
    assert rows == (("j1", decimal.Decimal(180), 180), ("j2", decimal.Decimal(270), 270),
                    ("j3", decimal.Decimal(5), 0))


def test_a_joint_perception_must_give_every_joint() -> None:
    result = _kb().perceive(PerceptionInput(Source.TRUTH, joints=(JointReading("j1", 0.0),)))
    assert {(v.link, v.constraint) for v in result.violations} >= {
        ("j2", "JointsConstraint"), ("j3", "JointsConstraint")}


def test_history_keeps_every_perception_in_order() -> None:
    kb = _kb()
    kb.perceive(_links(("l1", 0.0), ("l2", 0.0), ("l3", 0.0)))
    kb.perceive(_links(("l1", 0.0)))
    entries = kb.history()
    assert [(e.sequence, e.source, e.accepted, e.seen) for e in entries] == [
        (0, "task", True, 3), (1, "tags", True, 3), (2, "tags", False, 0)]


def test_query_rows_are_typed_and_a_bad_query_is_an_input_error() -> None:
    kb = _kb()
    result = kb.query("SELECT ?s ?t ?ok WHERE { ?p ap:sequence ?s ; ap:time ?t . "
                      "BIND (true AS ?ok) }")
    assert result.columns == ("s", "t", "ok")
    (sequence, time, ok), = result.rows
    assert sequence == 0 and isinstance(time, datetime.datetime) and ok is True
    assert kb.query("ASK { scene:l1 a ap:Link }").rows == ((True,),)
    with pytest.raises(InputError, match="SPARQL"):
        kb.query("SELECT ?x WHERE {")


def test_the_monitor_compares_belief_and_expectation_by_query() -> None:
    kb = _kb()
    expected = Configuration((0, 2, 3), GRID)
    node = kb.expect(PlanStep("increase-angle", ("l1", "l0", "j1", "d270", "d0")), expected)
    assert [d.link for d in kb.deviations(node)] == ["l1"]  # the belief is still l1 = 270
    kb.observe(expected, Source.TAGS)
    assert kb.deviations(node) == ()


def test_perception_json_errors_name_the_file() -> None:
    good = ('{"format": "artiplan-perception", "version": 1, "source": "tags", '
            '"links": [{"link": "l1", "orientation_deg": 10}]}')
    assert perception_from_json(good, "p.json").links == (LinkReading("l1", 10.0),)
    for text, why in (
        ('{"format": "artiplan-perception", "version": 1, "source": "eyes", "links": []}',
         "unknown source"),
        (good.replace("10", '"ten"'), "must be a number"),
        (good.replace("10", "NaN"), "finite"),
        (good.replace('"version": 1', '"version": 9'), "not a perception"),
        ("{", "p.json"),
    ):
        with pytest.raises(InputError, match=why) as error:
            perception_from_json(text, "p.json")
        assert "p.json" in str(error.value)
