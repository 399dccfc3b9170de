"""The robot loop's knowledge base, backed by the ontology: the belief the loop sets is a
perception of the scene, the problem comes from SPARQL, exclusions still forbid steps."""

from __future__ import annotations

import pytest

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant, formulation
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.plan import PlanStep
from artiplan.robot.knowledge import KnowledgeBase

GRID = Grid(90)
OBJ = ArticulatedObject.uniform(3)


@pytest.mark.parametrize("model", Model.planar())
def test_problems_come_from_the_ontology_and_match_the_formulation(model: Model) -> None:
    kb = KnowledgeBase(OBJ, GRID, model, Configuration((1, 1, 1), GRID),
                       Configuration((0, 0, 0), GRID))
    kb.belief = Configuration((0, 3, 2), GRID)
    assert [e.source for e in kb.scene.history()] == ["loop", "loop"]
    instance = kb.instance()
    domain, problem = kb.texts(instance)
    made = formulation(model, Variant.EXACT)
    assert (domain, problem) == (made.domain_text(), made.problem_text(instance))
    other = Instance("other", OBJ, GRID, Configuration((2, 2, 2), GRID), kb.goal, model)
    with pytest.raises(InputError):
        kb.texts(other)


def test_the_loop_states_its_preset_s_joint_kind() -> None:
    kb = KnowledgeBase(OBJ, GRID, Model.BASIC, Configuration((1, 1, 1), GRID),
                       Configuration((0, 0, 0), GRID), joint_kind="loose")
    rows = kb.scene.query("SELECT ?j ?kind WHERE { ?x ap:pddlName ?j ; "
                          "ap:jointKind/rdfs:label ?kind } ORDER BY ?j").rows
    assert rows == (("j1", "loose"), ("j2", "loose"), ("j3", "loose"))


def test_excluded_steps_are_forbidden_in_the_problem() -> None:
    kb = KnowledgeBase(OBJ, GRID, Model.CONDITIONAL, Configuration((1, 1, 1), GRID),
                       Configuration((0, 0, 0), GRID))
    step = PlanStep("increase-angle", ("l1", "l0", "j1", "d0", "d90"))
    assert kb.exclude([step]) == (step,)
    domain, problem = kb.texts(kb.instance())
    assert "1 ground actions excluded" in problem and "1 ground actions excluded" in domain
    assert kb.forget_elsewhere() is False
    kb.belief = Configuration((1, 0, 0), GRID)
    assert kb.forget_elsewhere() is True and not kb.excluded


def test_expected_effects_are_recorded_and_compared_by_query() -> None:
    kb = KnowledgeBase(OBJ, GRID, Model.CONDITIONAL, Configuration((1, 1, 1), GRID),
                       Configuration((0, 0, 0), GRID))
    assert kb.deviations() == ()
    step = PlanStep("increase-angle", ("l1", "l0", "j1", "d0", "d90"))
    expected = kb.expected(step)
    assert expected.degrees() == (90, 90, 90)
    assert [d.link for d in kb.deviations()] == ["l1", "l2", "l3"]
    kb.belief = Configuration((1, 1, 0), GRID)  # l3 did not follow
    assert [(d.link, d.believed, d.expected) for d in kb.deviations()] == [
        ("l3", "d0", "d90")]


def test_one_sweep_of_several_steps_expects_their_effects_in_turn() -> None:
    kb = KnowledgeBase(OBJ, GRID, Model.CONDITIONAL, Configuration((2, 2, 2), GRID),
                       Configuration((0, 0, 0), GRID))
    first = PlanStep("increase-angle", ("l1", "l0", "j1", "d0", "d90"))
    second = PlanStep("increase-angle", ("l1", "l0", "j1", "d90", "d180"))
    assert kb.expected(first, second).degrees() == (180, 180, 180)
    kb.belief = Configuration((2, 2, 1), GRID)  # l3 did not follow the second step
    assert [d.link for d in kb.deviations()] == ["l3"]


def test_the_knowledge_node_api_perceive_query_history_problem() -> None:
    from artiplan.ontology import LinkReading, PerceptionInput, Source

    kb = KnowledgeBase(OBJ, GRID, Model.BASIC, Configuration((1, 1, 1), GRID),
                       Configuration((0, 0, 0), GRID))
    refused = kb.perceive(PerceptionInput(Source.DEPTH, (LinkReading("l1", 90.0),)))
    assert not refused.accepted and "l2" in refused.report()
    assert kb.belief == Configuration((0, 0, 0), GRID)
    seen = PerceptionInput(Source.DEPTH, tuple(LinkReading(f"l{i}", 91.0) for i in (1, 2, 3)))
    assert kb.perceive(seen).accepted and kb.belief == Configuration((1, 1, 1), GRID)
    assert kb.at_goal
    assert [e.accepted for e in kb.history()] == [True, False, True]
    assert kb.query("SELECT (COUNT(?p) AS ?n) WHERE { ?p a ap:Perception }").rows == ((3,),)
    assert "(angle-joint d90 j1)" in kb.problem_text()  # basic: the relative angles
    assert "(angle-joint d90 j3)" in kb.problem_text(Model.CONDITIONAL)


def test_a_plan_found_is_recorded_with_its_manipulations() -> None:
    from artiplan.engines.protocol import Limits
    from artiplan.engines.registry import create

    kb = KnowledgeBase(OBJ, GRID, Model.CONDITIONAL, Configuration((1, 1, 0), GRID),
                       Configuration((0, 0, 0), GRID))
    instance, result = kb.plan(create("builtin", search="astar"), Limits(cpu_seconds=30.0))
    assert result.plan is not None
    rows = kb.query(
        "SELECT ?action ?joint ?turned WHERE { ?p a ap:Plan ; ap:pddlName ?n ; ap:hasStep ?s . "
        f"FILTER (?n = '{instance.name}') ?s ap:stepIndex ?k ; ap:performs ?m . "
        "?m ap:pddlAction ?action ; ap:aboutJoint/ap:pddlName ?joint ; "
        "ap:turnedLink/ap:pddlName ?turned } ORDER BY ?k").rows
    assert [r[0] for r in rows] == [str(s) for s in result.plan.steps]
    assert [r[1:] for r in rows] == [(s.args[2], s.args[0]) for s in result.plan.steps]
