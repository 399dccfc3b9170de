"""One enum for every model, and a formulation that says what moves ``angle-joint``."""

from __future__ import annotations

import pytest

from artiplan.errors import InputError
from artiplan.formulations import (
    FORMULATIONS,
    SPATIAL_FORMULATIONS,
    Model,
    Variant,
    formulation,
)
from artiplan.formulations.formulation import DERIVED_ANGLES
from artiplan.instances import generate_instance, generate_spatial_instance
from artiplan.instances.instance import Instance
from artiplan.instances.spatial import SpatialInstance


def test_planar_and_spatial_models_split_the_one_enum() -> None:
    assert set(Model.planar()) | set(Model.spatial_models()) == set(Model)
    assert not set(Model.planar()) & set(Model.spatial_models())
    assert set(FORMULATIONS) == set(Model.planar())
    assert set(SPATIAL_FORMULATIONS) == set(Model.spatial_models())
    assert [m.spatial for m in Model.planar()] == [False, False]


def test_parse_keeps_planar_and_spatial_apart() -> None:
    assert Model.parse(" Conditional ") is Model.CONDITIONAL
    assert Model.parse("basic3d", spatial=True) is Model.BASIC3D
    with pytest.raises(InputError, match=r"unknown model 'basic3d' \(known: basic, conditional\)"):
        Model.parse("basic3d")
    with pytest.raises(InputError, match="unknown 3D model 'basic'"):
        Model.parse("basic", spatial=True)


def test_an_instance_refuses_a_model_of_the_other_kind() -> None:
    planar = generate_instance(Model.BASIC, 3, 90, 1)
    spatial = generate_spatial_instance(Model.BASIC3D, 2, 1)
    with pytest.raises(InputError, match="3D model 'conditional3d'"):
        Instance(planar.name, planar.obj, planar.grid, planar.initial, planar.goal,
                 Model.CONDITIONAL3D)
    with pytest.raises(InputError, match="3D Model value"):
        SpatialInstance(spatial.name, spatial.obj, spatial.initial, spatial.goal, Model.BASIC)


def test_the_derived_encoding_replaces_the_models_own_dynamics() -> None:
    fluent = formulation(Model.CONDITIONAL, Variant.EXACT, limited=True, encoding="bends")
    derived = formulation(Model.CONDITIONAL, Variant.EXACT, limited=True, encoding="derived")
    assert fluent.dynamics is fluent
    assert derived.dynamics is DERIVED_ANGLES
    instance = generate_instance(Model.CONDITIONAL, 3, 90, 1)
    assert fluent.dynamics.extra_static_atoms(instance)  # the affected cascade
    assert derived.dynamics.extra_static_atoms(instance) == []
    assert derived.dynamics.extra_static_count(3) == 0
    domain = "\n".join(line for line in derived.domain_text().splitlines()
                        if not line.lstrip().startswith(";"))
    assert "(affected" not in domain and ":derived" in domain
    problem = derived.problem_text(instance)
    assert "(angle-joint" not in problem.split("(:goal", 1)[0]
    assert "(angle-joint" in fluent.problem_text(instance).split("(:goal", 1)[0]
