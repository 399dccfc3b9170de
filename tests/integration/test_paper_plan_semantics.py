"""A plan Fast Downward finds on the PAPER variant reaches the goal under the paper's semantics.

The plan is applied step by step with the validator's simulator (contract 3: VAL
semantics) on the paper-variant domain, i.e. Fig. 5 taken literally.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from formulation_runs import lama_first

from artiplan.formulations import Model, Variant, decode_state
from artiplan.instances import generate_instance, write_instance_files
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.validate.semantics import Simulator

pytestmark = pytest.mark.integration


@pytest.mark.parametrize("model", list(Model.planar()))
@pytest.mark.parametrize(("joints", "step"), [(4, 90), (3, 60)])
def test_paper_plan_reaches_goal(tmp_path: Path, model: Model, joints: int, step: int) -> None:
    instance = generate_instance(model, joints, step, seed=2, variant=Variant.PAPER)
    directory = write_instance_files(instance, tmp_path / instance.name)
    plan = lama_first(directory)
    simulator = Simulator(
        load_domain(directory / "domain.pddl"), load_problem(directory / "problem.pddl")
    )
    state = simulator.initial_state()
    assert not simulator.goal_holds(state)
    for plan_step in plan:
        state = simulator.successor(state, plan_step)
    assert simulator.goal_holds(state)
    assert decode_state(instance, state) == instance.goal
