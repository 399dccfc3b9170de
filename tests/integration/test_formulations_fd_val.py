"""Fast Downward (lama-first) solves generated tasks of every formulation; VAL accepts them."""

from __future__ import annotations

from pathlib import Path

import pytest
from formulation_runs import lama_first, val_says_valid

from artiplan.formulations import Model, Variant, successor_configuration
from artiplan.instances import generate_instance, write_instance_files

pytestmark = pytest.mark.integration


@pytest.mark.parametrize("model", list(Model.planar()))
@pytest.mark.parametrize("variant", list(Variant))
@pytest.mark.parametrize("joints", [3, 4, 5])
def test_lama_first_solves_and_val_accepts(
    tmp_path: Path, model: Model, variant: Variant, joints: int
) -> None:
    instance = generate_instance(model, joints, 90, seed=joints, variant=variant)
    directory = write_instance_files(instance, tmp_path / instance.name)
    steps = lama_first(directory)
    assert steps, "generated goals differ from the initial configuration"
    report = val_says_valid(directory)
    assert "Plan valid" in report, report[-2000:]
    if variant is Variant.EXACT:
        # In the exact variant the plan is also physically right: the robot's rotations
        # turn the initial configuration into the goal.
        config = instance.initial
        for step in steps:
            config = successor_configuration(instance, config, step)
        assert config == instance.goal
