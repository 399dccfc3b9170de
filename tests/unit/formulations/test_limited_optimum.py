"""The optimal reference for limited tasks (README, "Joint limits"): ``--search astar`` with
an admissible heuristic gives plans as short as a breadth-first search over the physical
configurations within the limits; ``exact`` refuses limited tasks, saying why."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import pytest

from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.errors import NotArticulatedError
from artiplan.exact import solve_instance
from artiplan.formulations import Model
from artiplan.instances import Instance, generate_instance, write_instance_files
from artiplan.model import Configuration, Side
from artiplan.model.limits import LimitPreset


def bfs_length(instance: Instance) -> int:
    """Fewest physical rotations from initial to goal that never leave the limits."""
    assert instance.limits is not None
    sides = [Side.DOWNSTREAM] if instance.model is Model.BASIC else list(Side)
    moves = [(joint, side, direction) for joint in range(1, instance.obj.joints + 1)
             for side in sides for direction in (1, -1)
             if not (side is Side.UPSTREAM and joint == 1)]
    distance: dict[Configuration, int] = {instance.initial: 0}
    frontier = deque([instance.initial])
    while frontier:
        config = frontier.popleft()
        if config == instance.goal:
            return distance[config]
        for joint, side, direction in moves:
            after = config.rotated(instance.obj, joint, side, direction)
            if after not in distance and instance.limits.violation(after) is None:
                distance[after] = distance[config] + 1
                frontier.append(after)
    raise AssertionError("the goal is unreachable within the limits")


#: (model, joints, step, preset); the case's position is its seed.
CASES = [
    (Model.CONDITIONAL, 4, 90, LimitPreset.WOODEN),
    (Model.CONDITIONAL, 4, 60, LimitPreset.WOODEN),
    (Model.CONDITIONAL, 4, 30, LimitPreset.STIFF_CABLE),
    (Model.CONDITIONAL, 3, 45, LimitPreset.ROPE),
    (Model.BASIC, 4, 60, LimitPreset.WOODEN),
    (Model.BASIC, 3, 30, LimitPreset.STIFF_CABLE),
]


@pytest.mark.parametrize("seed", range(1, len(CASES) + 1))
def test_astar_is_optimal_on_limited_tasks(tmp_path: Path, seed: int) -> None:
    model, joints, step, preset = CASES[seed - 1]
    instance = generate_instance(model, joints, step, seed, limits=preset)
    folder = write_instance_files(instance, tmp_path / "task")
    result = create("builtin", search="astar").solve(
        folder / "domain.pddl", folder / "problem.pddl", Limits(cpu_seconds=60)
    )
    assert result.status is Status.SOLVED and result.plan is not None  # validated inside
    assert result.optimal
    assert len(result.plan) == bfs_length(instance)


@pytest.mark.parametrize("encoding", ["bends", "neighbour", "derived"])
def test_exact_refuses_limited_tasks_with_the_reason(tmp_path: Path, encoding: str) -> None:
    instance = generate_instance(Model.CONDITIONAL, 4, 90, 1, limits=LimitPreset.WOODEN,
                                 encoding=encoding)
    folder = write_instance_files(instance, tmp_path / "task")
    for problem in ("problem.pddl", "instance.json"):
        result = create("exact").solve(folder / "domain.pddl", folder / problem, Limits())
        assert result.status is Status.UNSUPPORTED
        assert "joint limits" in result.message and "--search astar" in result.message
    with pytest.raises(NotArticulatedError, match="joint limits"):
        solve_instance(instance)


#: (joints, step, preset) of the conditional model; the case's position is its seed.
DERIVED_CASES = [(4, 90, LimitPreset.WOODEN), (3, 45, LimitPreset.ROPE),
                 (4, 60, LimitPreset.ROPE)]


@pytest.mark.parametrize("seed", range(1, len(DERIVED_CASES) + 1))
def test_derived_orientations_have_the_affected_encoding_s_optimum(
    tmp_path: Path, seed: int
) -> None:
    # The same task in the affected cascade (bends) and with derived orientations: A*
    # finds the same optimum in both, and it is the physical BFS length.
    joints, step, preset = DERIVED_CASES[seed - 1]
    lengths = []
    for encoding in ("bends", "derived", "derived-bends"):
        instance = generate_instance(Model.CONDITIONAL, joints, step, seed, limits=preset,
                                     encoding=encoding)
        folder = write_instance_files(instance, tmp_path / encoding)
        result = create("builtin", search="astar").solve(
            folder / "domain.pddl", folder / "problem.pddl", Limits(cpu_seconds=60)
        )
        assert result.status is Status.SOLVED and result.plan is not None
        assert result.optimal
        lengths.append(len(result.plan))
    assert lengths == [bfs_length(instance)] * 3
    assert lengths[0] > 0
