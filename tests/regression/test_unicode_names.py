"""Issue 11, defect 8: a task with Unicode names (``λ1``) solved with ``builtin`` but Fast
Downward failed with exit 70, and the plan ``builtin`` printed did not read back
(``'λ1' is not a PDDL name``). Now external planners get ASCII aliases and their plans come
back with the original names, and every name the PDDL reader takes reads back in a plan."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.engines.availability import planner_availability
from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, write_instance_files
from artiplan.pddl.names import ascii_renaming
from artiplan.pddl.parser import parse_domain, parse_problem


@pytest.fixture
def unicode_task(tmp_path: Path) -> tuple[Path, Path]:
    directory = write_instance_files(
        generate_instance(Model.CONDITIONAL, 3, 90, 2, Variant.EXACT), tmp_path / "task")
    domain, problem = directory / "domain.pddl", directory / "problem.pddl"
    text = problem.read_text()
    problem.write_text(text.replace(" l1 ", " λ1 ").replace(" l1)", " λ1)"))
    assert "λ1" in problem.read_text()
    return domain, problem


def test_the_renaming_is_ascii_and_comes_back(unicode_task: tuple[Path, Path]) -> None:
    domain_text, problem_text = (path.read_text() for path in unicode_task)
    renaming = ascii_renaming(domain_text, problem_text)
    assert renaming is not None and renaming.aliases == {"λ1": "x3bbx1"}
    renamed = renaming.rename(problem_text)
    assert renamed.isascii()
    domain = parse_domain(renaming.rename(domain_text))
    assert "x3bbx1" in {o.name for o in parse_problem(renamed, domain=domain).objects}
    assert renaming.restore("0: (turn X3BBX1 l2)\n") == "0: (turn λ1 l2)\n"
    assert ascii_renaming(domain_text) is None


def test_an_alias_never_takes_an_existing_name() -> None:
    renaming = ascii_renaming("(define (problem p) (:objects λ x3bbx))")
    assert renaming is not None and renaming.aliases == {"λ": "x3bbx-1"}


def test_builtin_plans_with_unicode_or_odd_names_validate(
    unicode_task: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain, problem = unicode_task
    plan = tmp_path / "plan.ipc"
    assert main(["solve", str(domain), str(problem), "--quiet", "-o", str(plan)]) == 0
    assert "λ1" in plan.read_text()
    assert main(["validate", str(domain), str(problem), str(plan)]) == 0
    odd = tmp_path / "odd.pddl"
    odd.write_text(problem.read_text().replace("λ1", "1x"))
    assert main(["solve", str(domain), str(odd), "--quiet", "-o", str(plan)]) == 0
    assert main(["validate", str(domain), str(odd), str(plan)]) == 0
    assert "plan valid" in capsys.readouterr().out


@pytest.mark.integration
@pytest.mark.parametrize("planner", ["fd-lama-first", "bfws"])
def test_external_planners_solve_unicode_names(
    planner: str, unicode_task: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    if not planner_availability(planner).usable:
        pytest.skip(f"{planner} is not installed here")
    domain, problem = unicode_task
    assert main(["solve", "--planner", planner, str(domain), str(problem), "--quiet"]) == 0
    assert "λ1" in capsys.readouterr().out
