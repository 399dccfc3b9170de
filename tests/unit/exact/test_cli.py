"""``artiplan solve --planner exact``: an IPC plan with ``; cost = N (optimal)`` on stdout."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.exact import solve_instance
from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, write_instance_files
from artiplan.validate import validate_files


@pytest.mark.parametrize("model", list(Model.planar()))
def test_solve_prints_a_valid_optimal_plan(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], model: Model
) -> None:
    instance = generate_instance(model, 4, 45, seed=2, variant=Variant.EXACT)
    folder = write_instance_files(instance, tmp_path / "task")
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    assert main(["solve", "--planner", "exact", str(domain), str(problem)]) == 0
    out = capsys.readouterr().out
    optimum = len(solve_instance(instance))
    assert out.rstrip().splitlines()[-1] == f"; cost = {optimum} (optimal)"
    (tmp_path / "plan").write_text(out)
    assert validate_files(domain, problem, tmp_path / "plan").valid
    assert main(["solve", "--planner", "exact", str(folder / "instance.json")]) == 0
    assert capsys.readouterr().out == out


def test_a_gripper_task_exits_2_with_the_reason(
    teriyaki: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain = teriyaki / "domains" / "domain_m_0.pddl"
    problem = teriyaki / "problems" / "p00001.pddl"
    assert main(["solve", "--planner", "exact", str(domain), str(problem)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "not an articulated-object problem: operator (move-link-to-central" in captured.err
    assert "(free gleft)" in captured.err and "no value of a multi-valued variable" in captured.err
