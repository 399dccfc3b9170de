"""``artiplan bench``: its sub-commands and options are derived from the suites' registry."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from artiplan.bench.options import option_of
from artiplan.bench.suites import SUITES
from artiplan.cli.main import build_parser, main


def test_every_suite_is_a_subcommand_with_one_flag_per_option() -> None:
    parser = build_parser()
    for name, suite in SUITES.items():
        defaults = suite.options()
        positional = [str(getattr(defaults, f.name)) for f in dataclasses.fields(suite.options)
                      if option_of(f.metadata).positional]
        args = parser.parse_args(["bench", name, *positional])
        for field in dataclasses.fields(suite.options):
            assert getattr(args, field.name) == getattr(defaults, field.name), (name, field)
    args = parser.parse_args(["bench", "paper", "-o", "out", "--joints", "3,4", "--quick"])
    assert (args.output, args.joints, args.quick) == (Path("out"), (3, 4), True)


def test_a_bad_option_text_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stopped:
        main(["bench", "paper", "--joints", "3,x"])
    assert stopped.value.code == 2
    assert "argument --joints: expected comma-separated integers, got '3,x'" in (
        capsys.readouterr().err)


def test_choices_are_checked(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["bench", "planners", "--model", "spherical"])
    assert "invalid choice: 'spherical'" in capsys.readouterr().err


def test_a_positional_option_is_required(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stopped:
        main(["bench", "ipc"])
    assert stopped.value.code == 2
    assert "DIR" in capsys.readouterr().err
    args = build_parser().parse_args(["bench", "ipc", "corpus", "--problems-per-domain", "2"])
    assert (args.directory, args.problems_per_domain) == (Path("corpus"), 2)


def test_only_the_command_run_is_registered() -> None:
    parser = build_parser(only="solve")
    assert parser.parse_args(["solve", "d.pddl", "p.pddl"]).command == "solve"
    with pytest.raises(SystemExit):
        parser.parse_args(["bench", "ipc", "corpus"])


@pytest.mark.parametrize("option", ["--memory=0", "--timeout=-1", "--problems-per-domain=0",
                                    "--jobs=0"])
def test_bench_ipc_numbers_are_checked(option: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stopped:
        main(["bench", "ipc", "corpus", option])
    assert stopped.value.code == 2
    assert option.split("=", maxsplit=1)[0] in capsys.readouterr().err
