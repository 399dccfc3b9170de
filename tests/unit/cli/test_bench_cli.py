"""``artiplan bench``: its sub-commands and options are derived from the suites' registry."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from artiplan.bench.suites import SUITES
from artiplan.cli.main import build_parser, main


def test_every_suite_is_a_subcommand_with_one_flag_per_option() -> None:
    parser = build_parser()
    for name, suite in SUITES.items():
        args = parser.parse_args(["bench", name])
        defaults = suite.options()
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
