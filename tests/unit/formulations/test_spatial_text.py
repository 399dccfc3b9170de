"""The 3D formulations' registry and PDDL text: one formulation per model, the static facts
the README promises, and text that the parser reads back to the same trees."""

from __future__ import annotations

import pytest

from artiplan.formulations import SPATIAL_FORMULATIONS, Model, spatial_formulation
from artiplan.instances import generate_spatial_instance
from artiplan.pddl.parser import parse_domain, parse_problem


def test_every_3d_model_has_exactly_one_formulation() -> None:
    assert set(SPATIAL_FORMULATIONS) == set(Model.spatial_models())
    for model in Model.spatial_models():
        assert spatial_formulation(model).model is model


@pytest.mark.parametrize("model", list(Model.spatial_models()))
def test_static_facts_and_round_trip(model: Model) -> None:
    made = spatial_formulation(model)
    instance = generate_spatial_instance(model, 5, 2)
    text = made.problem_text(instance)
    assert text == made.problem_text(instance)
    domain = parse_domain(made.domain_text())
    assert domain == made.domain()
    problem = parse_problem(text, "p", domain)
    assert problem == made.problem(instance)
    counts: dict[str, int] = {}
    for atom in problem.init:
        counts[atom.predicate] = counts.get(atom.predicate, 0) + 1
    assert counts["compose"] == 24 * 6
    assert counts[made.state_predicate] == 5
    if model is Model.CONDITIONAL3D:
        assert counts["affected"] == 5 * 5  # n(n+1)/2 downstream + n(n-1)/2 upstream
        assert ":conditional-effects" in domain.requirements
    else:
        assert set(counts) == {"compose", "joint-rotation"}
        assert domain.requirements == {":strips", ":typing"}
    assert f"model={model.value}" in made.domain_text().splitlines()[0]
