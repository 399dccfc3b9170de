"""``artiplan planners`` and the availability it reports."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.engines.availability import planner_availability
from artiplan.engines.protocol import Limits
from artiplan.engines.registry import PLANNERS, create
from artiplan.errors import InputError


def test_planners_lists_every_registered_planner(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["planners", "--json"]) == 0
    table = json.loads(capsys.readouterr().out)
    assert list(table) == list(PLANNERS)
    # make test's setup installs these, so here they must be usable.
    for name in ("fd-lama-first", "fd-lama", "lpg", "bfws", "siw"):
        assert table[name]["usable"], (name, table[name]["reason"])
    assert not table["command"]["usable"]
    assert "--planner-cmd" in table["command"]["reason"]


def test_planners_text_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["planners"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:2] == ["planner", "usable"]
    assert {line.split()[0] for line in lines[1:]} == set(PLANNERS)


def test_command_with_missing_program_says_why() -> None:
    planner = create("command", cmd="no-such-planner-xyz {domain} {problem}")
    availability = planner.availability()  # type: ignore[attr-defined]
    assert not availability.usable
    assert "no-such-planner-xyz" in availability.reason
    assert planner_availability("fd").usable


EXTERNAL = ["fd-lama-first", "fd-lama", "fd", "lpg", "bfws", "siw", "command"]


@pytest.mark.parametrize("name", EXTERNAL)
def test_factories_take_the_solve_cli_options(name: str) -> None:
    # `artiplan solve` forwards cmd=, plan_glob=, search= to every planner; unset is None.
    planner = create(name, cmd=None, plan_glob=None, search=None)
    assert planner.name == name


def test_factories_reject_foreign_options() -> None:
    with pytest.raises(InputError):
        create("fd-lama-first", search="astar(blind())")
    with pytest.raises(InputError):
        create("lpg", cmd="probe {domain}")


def test_fd_without_search_string_is_the_users_error_not_a_crash() -> None:
    fixtures = Path(__file__).resolve().parents[2] / "fixtures" / "pddl" / "arm-basic"
    with pytest.raises(InputError, match="--search"):
        create("fd").solve(fixtures / "domain.pddl", fixtures / "p01.pddl", Limits())


def test_factories_take_the_cli_option_names_too() -> None:
    # `artiplan solve` forwards --planner-cmd / --fd-search as planner_cmd= / fd_search=.
    assert create("fd", fd_search="astar(blind())").search == "astar(blind())"  # type: ignore[attr-defined]
    command = create("command", planner_cmd="probe -o {plan}", plan_glob="{plan}.*")
    assert command.words == ("probe", "-o", "{plan}")  # type: ignore[attr-defined]


def test_solve_cli_runs_a_command_planner(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fixtures = Path(__file__).resolve().parents[2] / "fixtures" / "pddl" / "arm-basic"
    plan = tmp_path / "known.plan"
    plan.write_text("(increase-angle l1 l0 j1 d0 d90)\n(decrease-angle l2 l1 j2 d0 d270)\n")
    argv = ["solve", "--planner", "command", "--planner-cmd", f"cp {plan} {{plan}}", "--quiet"]
    assert main([*argv, str(fixtures / "domain.pddl"), str(fixtures / "p01.pddl")]) == 0
    assert "(increase-angle l1 l0 j1 d0 d90)" in capsys.readouterr().out
