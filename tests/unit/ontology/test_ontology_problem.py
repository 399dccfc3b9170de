"""The problem by SPARQL is byte-identical to ``artiplan generate``'s, for random objects,
both models and both variants, from the task's configuration and after perceptions."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from artiplan.formulations import Model, Variant, formulation
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.ontology import SceneKB, Source

STEPS = (30, 45, 60, 90, 120, 180)


@st.composite
def instances(draw: st.DrawFn) -> Instance:
    joints = draw(st.integers(1, 7))
    grid = Grid(draw(st.sampled_from(STEPS)))
    lengths = tuple(draw(st.lists(st.sampled_from((0.1, 0.2, 0.35)), min_size=joints,
                                  max_size=joints)))
    config = st.lists(st.integers(0, grid.size - 1), min_size=joints, max_size=joints)
    initial = Configuration(tuple(draw(config)), grid)
    goal = Configuration(tuple(draw(config)), grid)
    seed = draw(st.one_of(st.none(), st.integers(0, 10**6)))
    model = draw(st.sampled_from(Model.planar()))
    variant = draw(st.sampled_from(tuple(Variant)))
    return Instance(f"task-{joints}", ArticulatedObject(lengths), grid, initial, goal, model,
                    variant, seed)


@settings(max_examples=40, deadline=None)
@given(instances(), st.data())
def test_problem_by_query_matches_the_formulation(instance: Instance, data: st.DataObject
                                                  ) -> None:
    kb = SceneKB.create(instance)
    for model in Model.planar():
        for variant in Variant:
            same = dataclasses.replace(instance, model=model, variant=variant)
            assert kb.problem_text(model, variant) == formulation(model, variant
                                                                  ).problem_text(same)
    # After a perception the problem starts where the belief now is.
    size = instance.grid.size
    moved = Configuration(tuple(data.draw(st.lists(st.integers(0, size - 1),
                                                   min_size=instance.obj.joints,
                                                   max_size=instance.obj.joints))),
                          instance.grid)
    assert kb.observe(moved, Source.TAGS).accepted
    later = dataclasses.replace(instance, initial=moved)
    assert kb.problem_text() == formulation(instance.model, instance.variant
                                            ).problem_text(later)


def test_joint_limit_tasks_are_refused() -> None:
    from artiplan.errors import InputError
    from artiplan.model.limits import BendLimits

    grid = Grid(90)
    straight = Configuration((0, 0), grid)
    limits = BendLimits((None, 1), grid)
    task = Instance("limited", ArticulatedObject((0.2, 0.2)), grid, straight,
                    Configuration((1, 2), grid), Model.BASIC, limits=limits)
    with pytest.raises(InputError, match="joint limits"):
        SceneKB.create(task)
