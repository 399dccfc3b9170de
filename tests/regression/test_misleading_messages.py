"""Issue 11, defect 6: messages that misled. A forgotten problem file said "malformed JSON";
a problem naming another domain was silent in ``solve``; ``solve --planner exact DOMAIN
instance.json`` failed; Fast Downward's timeout message showed a Python repr."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.engines.availability import planner_availability
from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, save_instance, write_instance_files


@pytest.fixture
def task(tmp_path: Path) -> Path:
    instance = generate_instance(Model.CONDITIONAL, 4, 90, 2, Variant.EXACT)
    directory = write_instance_files(instance, tmp_path / "task")
    return directory


def test_a_forgotten_problem_says_what_is_expected(
    task: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain = task / "domain.pddl"
    assert main(["solve", str(domain)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"artiplan: error: {domain}: a PDDL file alone is not a task: a problem "
                   "file or instance.json is expected after the domain")
    assert "JSON" not in err.split("instance.json")[0]


def _other_domain(task: Path) -> Path:
    text = (task / "problem.pddl").read_text()
    start = text.index("(:domain ")
    end = text.index(")", start)
    wrong = task / "wrong.pddl"
    wrong.write_text(text[:start] + "(:domain gripper-strips" + text[end:])
    return wrong


def test_solve_says_the_domain_names_differ_first(
    task: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    wrong = _other_domain(task)
    assert main(["solve", str(task / "domain.pddl"), str(wrong), "--quiet"]) == 0
    first = capsys.readouterr().err.splitlines()[0]
    assert first == (f"artiplan: warning: {wrong}: problem names domain 'gripper-strips' but "
                     "the domain is 'articulated-conditional-exact'")


def test_validate_says_it_first_too(task: Path, capsys: pytest.CaptureFixture[str]) -> None:
    wrong = _other_domain(task)
    plan = task / "plan.ipc"
    assert main(["solve", str(task / "domain.pddl"), str(task / "problem.pddl"), "--quiet",
                 "-o", str(plan)]) == 0
    capsys.readouterr()
    assert main(["validate", str(task / "domain.pddl"), str(wrong), str(plan)]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first == ("warning: problem names domain 'gripper-strips' but the domain is "
                     "'articulated-conditional-exact'")


@pytest.mark.parametrize("planner", ["exact", "builtin"])
def test_an_instance_file_stands_in_for_the_problem(
    task: Path, tmp_path: Path, planner: str, capsys: pytest.CaptureFixture[str]
) -> None:
    instance = tmp_path / "instance.json"
    save_instance(generate_instance(Model.CONDITIONAL, 4, 90, 2, Variant.EXACT), instance)
    argv = ["solve", "--planner", planner, str(task / "domain.pddl"), str(instance), "--quiet"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.rstrip().splitlines()[-1].startswith("; cost = ")


def test_limits_read_as_words() -> None:
    assert Limits(2.0, 2.0, 500).describe() == "CPU 2 s, wall 2 s, memory 500 MB"
    assert Limits(None).describe() == "none"


@pytest.mark.integration
def test_fast_downwards_timeout_message_has_no_repr(tmp_path: Path) -> None:
    if not planner_availability("fd-lama-first").usable:
        pytest.skip("Fast Downward (up-fast-downward) is not installed")
    # FD's translator alone needs seconds for 20 joints at 20° (README, Planners).
    directory = write_instance_files(
        generate_instance(Model.CONDITIONAL, 20, 20, 1, Variant.EXACT), tmp_path / "big")
    result = create("fd-lama-first").solve(
        directory / "domain.pddl", directory / "problem.pddl", Limits(0.5, 0.5))
    assert result.status is Status.TIMEOUT
    assert result.message == "timeout (limits: CPU 0.5 s, wall 0.5 s)"
