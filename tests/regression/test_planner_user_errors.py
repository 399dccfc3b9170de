"""Issue 11, defect 5: ``solve --planner fd`` without ``--fd-search`` and ``--planner command``
with a relative executable were internal errors (exit 70). The first is now the user's
error (exit 2, one line); the second runs the program from the caller's directory."""

from __future__ import annotations

import stat
from pathlib import Path

import pytest

from artiplan.cli.main import main

LIGHTS = Path(__file__).resolve().parents[1] / "fixtures" / "pddl" / "lights-adl"


def test_fd_without_a_search_string_is_a_user_error(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["solve", str(LIGHTS / "domain.pddl"), str(LIGHTS / "p01.pddl"), "--planner", "fd"]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.strip() == (
        "artiplan: error: planner fd needs a --search string (--fd-search)")


def test_a_relative_program_runs_from_the_callers_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "myplanner.sh"
    script.write_text(f"#!/bin/sh\ncp '{LIGHTS / 'p01.plan'}' \"$1\"\n")
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    monkeypatch.chdir(tmp_path)
    argv = ["solve", str(LIGHTS / "domain.pddl"), str(LIGHTS / "p01.pddl"), "--quiet",
            "--planner", "command", "--planner-cmd", "./myplanner.sh {plan}"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == "(walk hall kitchen)"
    assert "; cost = 5 (unit cost)" in out
