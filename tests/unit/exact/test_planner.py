"""The ``exact`` planner through the registry: files in, validated optimal plan out."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.engines.protocol import Limits, Planner, Status
from artiplan.engines.registry import create
from artiplan.exact import solve_instance
from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, write_instance_files
from artiplan.validate import validate_files


@pytest.mark.parametrize("model", list(Model.planar()))
@pytest.mark.parametrize("variant", list(Variant))
def test_files_give_a_validated_optimal_plan(
    tmp_path: Path, model: Model, variant: Variant
) -> None:
    instance = generate_instance(model, 5, 30, seed=4, variant=variant)
    folder = write_instance_files(instance, tmp_path / "task")
    planner = create("exact")
    assert isinstance(planner, Planner)
    result = planner.solve(folder / "domain.pddl", folder / "problem.pddl", Limits())
    assert result.status is Status.SOLVED and result.optimal
    assert result.plan is not None
    assert result.plan == solve_instance(instance)
    assert result.stats["comment"] == f"; cost = {len(result.plan)} (optimal)"
    text = result.plan.to_ipc(comment=str(result.stats["comment"]))
    (tmp_path / "plan").write_text(text)
    assert validate_files(folder / "domain.pddl", folder / "problem.pddl", tmp_path / "plan").valid
    from_json = planner.solve(folder / "domain.pddl", folder / "instance.json", Limits())
    assert from_json.status is Status.SOLVED and from_json.plan == result.plan


def test_a_gripper_domain_is_unsupported_with_the_reason(teriyaki: Path) -> None:
    result = create("exact").solve(
        teriyaki / "domains" / "domain_m_0.pddl", teriyaki / "problems" / "p00001.pddl", Limits()
    )
    assert result.status is Status.UNSUPPORTED and result.plan is None
    # The ground test names the operator and the fact that makes it state-dependent.
    assert result.message.startswith("not an articulated-object problem: operator (")
    assert "reads (free gleft)" in result.message


def test_a_missing_file_is_an_error_not_an_exception(tmp_path: Path) -> None:
    result = create("exact").solve(tmp_path / "nope.pddl", tmp_path / "nope2.pddl", Limits())
    assert result.status is Status.ERROR
    assert "nope.pddl" in result.message


def test_contradictory_goal_is_unsolvable_and_bad_pddl_an_error(tmp_path: Path) -> None:
    instance = generate_instance(Model.BASIC, 2, 90, seed=1)
    folder = write_instance_files(instance, tmp_path / "task")
    problem = folder / "problem.pddl"
    text = problem.read_text()
    problem.write_text(
        text.replace("(:goal (and", "(:goal (and (angle-joint d0 j1) (angle-joint d90 j1)")
    )
    result = create("exact").solve(folder / "domain.pddl", problem, Limits())
    assert result.status is Status.UNSOLVABLE and "two different angles" in result.message
    problem.write_text(text.replace("(:init", "(:init (", 1))
    broken = create("exact").solve(folder / "domain.pddl", problem, Limits())
    assert broken.status is Status.ERROR and "problem.pddl:" in broken.message
