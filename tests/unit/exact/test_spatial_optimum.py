"""Optimal 3D plans: breadth-first search, per-joint distances, the real PDDL state space,
and the built-in planner's A* (README, "Multi-dimensional joints (3D)")."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import pytest

from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.errors import InputError
from artiplan.exact.spatial import bfs_optimum, per_joint_optimum, spatial_optimum
from artiplan.formulations import Model, spatial_formulation
from artiplan.instances import SpatialInstance, generate_spatial_instance, write_instance_files
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.validate import validate
from artiplan.validate.semantics import Simulator


def _pddl_bfs_length(instance: SpatialInstance) -> int:
    """Breadth-first search through the validator's simulator over the real PDDL states."""
    made = spatial_formulation(instance.model)
    domain = parse_domain(made.domain_text())
    simulator = Simulator(domain, parse_problem(made.problem_text(instance), "p", domain))
    start = simulator.initial_state()
    depth = {start: 0}
    queue = deque([start])
    while queue:
        state = queue.popleft()
        if simulator.goal_holds(state):
            return depth[state]
        for step in simulator.applicable(state):
            successor = simulator.successor(state, step)
            if successor not in depth:
                depth[successor] = depth[state] + 1
                queue.append(successor)
    raise AssertionError("goal unreachable")


@pytest.mark.parametrize("model", list(Model.spatial_models()))
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_bfs_agrees_with_the_pddl_state_space(model: Model, seed: int) -> None:
    for joints in (1, 2):
        instance = generate_spatial_instance(model, joints, seed)
        assert bfs_optimum(instance).length == _pddl_bfs_length(instance)


@pytest.mark.parametrize("joints", [1, 2, 3, 4])
def test_per_joint_distances_are_the_basic3d_optimum(joints: int) -> None:
    for seed in range(1, 6):
        instance = generate_spatial_instance(Model.BASIC3D, joints, seed)
        assert per_joint_optimum(instance).length == bfs_optimum(instance).length


@pytest.mark.parametrize("model", list(Model.spatial_models()))
def test_optimal_plans_validate_and_conditional3d_is_never_longer(model: Model) -> None:
    for seed in range(1, 6):
        instance = generate_spatial_instance(model, 4, seed)
        optimum = spatial_optimum(instance)
        assert optimum is not None
        made = spatial_formulation(model)
        domain = parse_domain(made.domain_text())
        problem = parse_problem(made.problem_text(instance), "p", domain)
        assert validate(domain, problem, optimum.plan).valid
        basic = generate_spatial_instance(Model.BASIC3D, 4, seed)
        # Same task; conditional3d has every basic3d motion plus the upstream turns.
        assert optimum.length <= per_joint_optimum(basic).length


@pytest.mark.parametrize("model", list(Model.spatial_models()))
def test_builtin_astar_finds_the_bfs_optimum(tmp_path: Path, model: Model) -> None:
    planner = create("builtin", search="astar")
    for seed in (1, 2):
        instance = generate_spatial_instance(model, 3, seed)
        folder = write_instance_files(instance, tmp_path / f"seed{seed}")
        result = planner.solve(folder / "domain.pddl", folder / "problem.pddl",
                               Limits(cpu_seconds=60))
        assert result.status is Status.SOLVED and result.plan is not None
        assert len(result.plan) == bfs_optimum(instance).length


def test_limits_of_the_exact_methods(tmp_path: Path) -> None:
    big = generate_spatial_instance(Model.CONDITIONAL3D, 5, 1)
    with pytest.raises(InputError, match="at most 4 joints"):
        bfs_optimum(big)
    assert spatial_optimum(big) is None
    with pytest.raises(InputError, match="basic3d only"):
        per_joint_optimum(big)
    assert spatial_optimum(generate_spatial_instance(Model.BASIC3D, 30, 1)) is not None
    # The exact planner's dynamic programme needs commuting moves: it refuses, saying why.
    folder = write_instance_files(big, tmp_path / "task")
    result = create("exact").solve(folder / "domain.pddl", folder / "problem.pddl", Limits())
    assert result.status is Status.UNSUPPORTED
    assert result.message.startswith("not an articulated-object problem")
