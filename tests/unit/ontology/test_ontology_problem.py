"""The problem by SPARQL is byte-identical to ``artiplan generate``'s, for random objects,
both models and both variants, with and without joint limits, from the task's
configuration and after perceptions."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant, formulation_of
from artiplan.formulations.frames import AngleFrame
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits
from artiplan.ontology import SceneKB, Source

STEPS = (30, 45, 60, 90, 120, 180)


def _within(draw: st.DrawFn, grid: Grid, joints: int, limits: BendLimits | None
            ) -> Configuration:
    """A configuration whose every bend is within ``limits`` (any, without limits)."""
    bends = [draw(st.integers(0, grid.size - 1))]
    for joint in range(2, joints + 1):
        allowed = [k for k in range(grid.size) if limits is None or limits.allows(joint, k)]
        bends.append(draw(st.sampled_from(allowed)))
    return AngleFrame.RELATIVE.configuration(bends, grid)


@st.composite
def instances(draw: st.DrawFn) -> Instance:
    joints = draw(st.integers(1, 7))
    grid = Grid(draw(st.sampled_from(STEPS)))
    lengths = tuple(draw(st.lists(st.sampled_from((0.1, 0.2, 0.35)), min_size=joints,
                                  max_size=joints)))
    limits = None
    if draw(st.booleans()):  # steps up to a half turn: some limits span the whole circle
        steps = (None, *(draw(st.one_of(st.none(), st.integers(0, grid.size // 2)))
                         for _ in range(joints - 1)))
        limits = BendLimits(steps, grid, draw(st.sampled_from(("custom", "wooden"))))
    seed = draw(st.one_of(st.none(), st.integers(0, 10**6)))
    model = draw(st.sampled_from(Model.planar()))
    variant = Variant.EXACT if limits else draw(st.sampled_from(tuple(Variant)))
    return Instance(f"task-{joints}", ArticulatedObject(lengths), grid,
                    _within(draw, grid, joints, limits), _within(draw, grid, joints, limits),
                    model, variant, seed, limits=limits)


@settings(max_examples=40, deadline=None)
@given(instances(), st.data())
def test_problem_by_query_matches_the_formulation(instance: Instance, data: st.DataObject
                                                  ) -> None:
    kb = SceneKB.create(instance)
    for model in Model.planar():
        for variant in Variant:
            if instance.limits is not None and variant is Variant.PAPER:
                with pytest.raises(InputError, match="exact variant"):
                    kb.problem_text(model, variant)
                continue
            same = dataclasses.replace(instance, model=model, variant=variant)
            assert kb.problem_text(model, variant) == formulation_of(same).problem_text(same)
    # After a perception the problem starts where the belief now is.
    moved = _within(data.draw, instance.grid, instance.obj.joints, instance.limits)
    assert kb.observe(moved, Source.TAGS).accepted
    later = dataclasses.replace(instance, initial=moved)
    assert kb.problem_text() == formulation_of(later).problem_text(later)


def test_joint_limits_are_in_the_abox() -> None:
    grid = Grid(90)
    limits = BendLimits((None, 1), grid, "wooden")
    task = Instance("limited", ArticulatedObject((0.2, 0.2)), grid,
                    Configuration((0, 0), grid), Configuration((1, 2), grid), Model.BASIC,
                    limits=limits)
    kb = SceneKB.create(task, joint_kind="loose")
    rows = kb.query("SELECT ?joint ?kind ?deg WHERE { ?j ap:pddlName ?joint ; "
                    "ap:jointKind/rdfs:label ?kind . OPTIONAL { ?j ap:limit/ap:maxBendDeg ?deg }"
                    " } ORDER BY ?joint").rows
    assert rows == (("j1", "loose", None), ("j2", "loose", 90))
    # A task file does not say how its joints behave: the ontology states no kind then.
    unknown = SceneKB.create(task).query("SELECT ?j WHERE { ?j ap:jointKind ?kind }").rows
    assert unknown == ()
    allowed = kb.query("SELECT ?a WHERE { scene:j2 ap:allowsBend/ap:pddlName ?a } "
                       "ORDER BY ?a").rows
    assert allowed == (("d0",), ("d270",), ("d90",))


def test_uncovered_encodings_are_refused() -> None:
    grid = Grid(90)
    straight = Configuration((0, 0), grid)
    limits = BendLimits((None, 1), grid, encoding="neighbour")
    task = Instance("limited", ArticulatedObject((0.2, 0.2)), grid, straight,
                    Configuration((1, 2), grid), Model.CONDITIONAL, limits=limits)
    with pytest.raises(InputError, match="'neighbour' is not covered"):
        SceneKB.create(task)


def test_kb_init_refuses_a_3d_task(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                   ) -> None:
    from artiplan.cli.main import main

    assert main(["generate", "basic3d", "--joints", "2", "--step", "90", "-o",
                 str(tmp_path / "task")]) == 0
    assert main(["kb", "init", str(tmp_path / "task"), "-o", str(tmp_path / "s.kb")]) == 2
    assert "(3D) is not covered" in capsys.readouterr().err
    assert not (tmp_path / "s.kb").exists()
