"""The real planners on 3D tasks: builtin, Fast Downward (lama-first) and LAPKT's BFWS solve
both 3D models, VAL accepts the plans, and the plans are physically right."""

from __future__ import annotations

from pathlib import Path

import pytest
from formulation_runs import lama_first, val_says_valid

from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.formulations import Model, spatial_formulation
from artiplan.instances import SpatialInstance, generate_spatial_instance, write_instance_files
from artiplan.plan import Plan
from artiplan.validate import validate_files

pytestmark = pytest.mark.integration


def _reaches_the_goal(instance: SpatialInstance, plan: Plan) -> bool:
    made = spatial_formulation(instance.model)
    config = instance.initial
    for step in plan:
        config = made.successor(instance.obj, config, step)
    return config == instance.goal


@pytest.mark.parametrize("model", list(Model.spatial_models()))
@pytest.mark.parametrize("planner", ["builtin", "fd-lama-first", "bfws"])
def test_planners_solve_3d_tasks(tmp_path: Path, model: Model, planner: str) -> None:
    instance = generate_spatial_instance(model, 3, seed=5)
    folder = write_instance_files(instance, tmp_path / "task")
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    result = create(planner).solve(domain, problem, Limits(cpu_seconds=60, wall_seconds=180))
    assert result.status is Status.SOLVED, result.message
    assert result.plan is not None and len(result.plan) > 0
    assert validate_files(domain, problem, result.plan).valid
    assert _reaches_the_goal(instance, result.plan)


@pytest.mark.parametrize("model", list(Model.spatial_models()))
def test_val_accepts_fast_downward_plans(tmp_path: Path, model: Model) -> None:
    instance = generate_spatial_instance(model, 3, seed=2)
    folder = write_instance_files(instance, tmp_path / "task")
    steps = lama_first(folder)
    report = val_says_valid(folder)
    assert "Plan valid" in report, report[-2000:]
    assert _reaches_the_goal(instance, Plan(tuple(steps)))
