"""The knowledge node's logic on the ontology knowledge base (no graph): every object
state perceived, accepted or refused, kept; problems and typed query answers."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("artiplan_interfaces", reason="the ROS 2 interfaces are not built "
                                                  "(make setup)")

from artiplan_interfaces.msg import ObjectState, QueryCell

from artiplan.formulations import Model
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.ontology import Source
from artiplan.robot.knowledge import KnowledgeBase
from artiplan.robot.scene import Pose
from artiplan.ros import convert
from artiplan.ros.knowledge import SceneKnowledge, cell

GRID = Grid(90)
OBJ = ArticulatedObject.uniform(3, 0.2)


def scene() -> SceneKnowledge:
    start = Configuration.from_degrees([0, 0, 0], GRID)
    goal = Configuration.from_degrees([0, 90, 90], GRID)
    return SceneKnowledge(KnowledgeBase(OBJ, GRID, Model.CONDITIONAL, goal, start,
                                        source=Source.TASK))


def state(orientations: tuple[float, ...]) -> ObjectState:
    return convert.state_of_pose(ObjectState, OBJ, Pose((0.0, 0.0), orientations),
                                 source=ObjectState.SOURCE_TAGS)


def test_a_perception_becomes_the_belief_and_the_problem_starts_there() -> None:
    knowledge = scene()
    record = knowledge.update(state((2.0, 91.0, 88.0)))
    assert record.accepted, record.report
    assert record.report == ("belief [0, 90, 0] (joint angles)",)
    domain, problem, belief = knowledge.problem("", "")
    assert belief.degrees() == (0, 90, 90)
    assert "(define (domain" in domain and "(:init" in problem


def test_a_malformed_state_is_kept_refused_and_the_belief_unchanged() -> None:
    knowledge = scene()
    bad = state((0.0, 90.0, 90.0))
    bad.links.pop()
    record = knowledge.update(bad)
    assert not record.accepted
    assert record.report == ("rejected: expected 3 links, got 2",)
    nan = state((0.0, 90.0, 90.0))
    nan.links[2].orientation_deg = math.nan
    assert not knowledge.update(nan).accepted
    assert [r.accepted for r in knowledge.history] == [False, False]
    assert knowledge.problem("", "")[2].degrees() == (0, 0, 0)


def test_a_sparql_query_answers_in_typed_cells() -> None:
    knowledge = scene()
    knowledge.update(state((0.0, 90.0, 180.0)))
    answer = knowledge.query("SELECT (COUNT(*) AS ?n) (1.5 AS ?x) ('a' AS ?s) (true AS ?b) "
                             "WHERE { ?s0 ?p ?o }")
    assert answer.columns == ("n", "x", "s", "b")
    n, x, s, b = (cell(QueryCell, v) for v in answer.rows[0])
    assert n.kind == QueryCell.KIND_INT and n.int_value > 0
    assert (x.kind, x.float_value) == (QueryCell.KIND_FLOAT, 1.5)
    assert (s.kind, s.string_value) == (QueryCell.KIND_STRING, "a")
    assert (b.kind, b.bool_value) == (QueryCell.KIND_BOOL, True)
    assert cell(QueryCell, None).kind == QueryCell.KIND_NONE
