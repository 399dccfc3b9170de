"""The real planners on tasks with joint limits and on a rope: builtin, Fast Downward
(lama-first) and LAPKT's BFWS solve every limit encoding, the plans are valid (ours and
VAL) and physically right, and no step leaves the limits."""

from __future__ import annotations

from pathlib import Path

import pytest
from formulation_runs import lama_first, val_says_valid

from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.formulations import Model, formulation_of
from artiplan.instances import Instance, generate_instance, write_instance_files
from artiplan.instances.rope import Shape, generate_rope
from artiplan.model.limits import LimitPreset
from artiplan.plan import Plan
from artiplan.validate import validate_files

pytestmark = pytest.mark.integration

ENCODINGS = [(Model.BASIC, "within-limit"), (Model.CONDITIONAL, "bends"),
             (Model.CONDITIONAL, "neighbour"), (Model.CONDITIONAL, "derived"),
             (Model.CONDITIONAL, "derived-bends")]


def _physical_and_within(instance: Instance, plan: Plan) -> bool:
    made, config = formulation_of(instance), instance.initial
    assert instance.limits is not None
    for step in plan:
        config = made.successor(instance.obj, config, step)
        if instance.limits.violation(config) is not None:
            return False
    return config == instance.goal


#: Every planner on every encoding, but BFWS on derived predicates (it refuses them:
#: test_bfws_refuses_derived_predicates).
RUNS = [(model, encoding, planner) for model, encoding in ENCODINGS
        for planner in ("builtin", "fd-lama-first", "bfws")
        if not (planner == "bfws" and encoding.startswith("derived"))]


@pytest.mark.parametrize(("model", "encoding", "planner"), RUNS)
def test_planners_solve_limited_tasks(tmp_path: Path, model: Model, encoding: str,
                                      planner: str) -> None:
    instance = generate_instance(model, 5, 60, 2, limits=LimitPreset.WOODEN, encoding=encoding)
    folder = write_instance_files(instance, tmp_path / "task")
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    result = create(planner).solve(domain, problem, Limits(cpu_seconds=60, wall_seconds=180))
    assert result.status is Status.SOLVED, result.message
    assert result.plan is not None and validate_files(domain, problem, result.plan).valid
    assert _physical_and_within(instance, result.plan)


@pytest.mark.parametrize(("model", "encoding"), ENCODINGS)
def test_val_accepts_fast_downward_plans(tmp_path: Path, model: Model, encoding: str) -> None:
    instance = generate_instance(model, 4, 30, 3, limits=LimitPreset.STIFF_CABLE,
                                 encoding=encoding)
    folder = write_instance_files(instance, tmp_path / "task")
    steps = lama_first(folder)
    assert "Plan valid" in val_says_valid(folder)
    assert _physical_and_within(instance, Plan(tuple(steps)))


@pytest.mark.parametrize("planner", ["builtin", "fd-lama-first", "bfws"])
def test_planners_solve_a_rope(tmp_path: Path, planner: str) -> None:
    rope = generate_rope(20, 90, Shape.U, seed=2)
    folder = write_instance_files(rope, tmp_path / "rope")
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    result = create(planner).solve(domain, problem, Limits(cpu_seconds=60, wall_seconds=180))
    assert result.status is Status.SOLVED, result.message
    assert result.plan is not None and validate_files(domain, problem, result.plan).valid
    assert _physical_and_within(rope, result.plan)


def test_bfws_refuses_derived_predicates(tmp_path: Path) -> None:
    instance = generate_instance(Model.CONDITIONAL, 3, 90, 1, limits=LimitPreset.WOODEN,
                                 encoding="derived")
    folder = write_instance_files(instance, tmp_path / "task")
    result = create("bfws").solve(folder / "domain.pddl", folder / "problem.pddl",
                                  Limits(cpu_seconds=60))
    assert result.status is Status.UNSUPPORTED
    assert "derived predicates" in result.message
