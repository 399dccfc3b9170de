"""Issue 11, defect 4: nonsense numbers were accepted (``--timeout nan``, ``--memory -5``, …),
``bench planners --planners foo`` exited 0, ``generate --step 360`` made a task whose goal
is its start. Each is now exit 2 with one line that gives the allowed range."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main


def _exit_and_message(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as stopped:  # argparse's usage error
        code = int(stopped.code or 0)
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, lines
    return code, lines[0]


@pytest.mark.parametrize("value", ["-1", "nan", "inf", "0", "1e300", "soon"])
def test_solve_timeout(value: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, line = _exit_and_message(["solve", "d.pddl", "p.pddl", "--timeout", value], capsys)
    assert code == 2
    assert f"--timeout: must be a number of seconds in (0, 1000000], got '{value}'" in line


@pytest.mark.parametrize("value", ["-5", "0", "1.5", "lots"])
def test_solve_memory(value: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, line = _exit_and_message(["solve", "d.pddl", "p.pddl", "--memory", value], capsys)
    assert code == 2
    assert f"--memory: must be a whole number in 1..10000000, got '{value}'" in line


def test_bench_planners_cpu_limit(capsys: pytest.CaptureFixture[str]) -> None:
    code, line = _exit_and_message(["bench", "planners", "--cpu-limit", "-1"], capsys)
    assert code == 2
    assert "--cpu-limit: must be a number of seconds in (0, 1000000], got '-1'" in line


def test_bench_planners_unknown_planner(capsys: pytest.CaptureFixture[str]) -> None:
    code, line = _exit_and_message(["bench", "planners", "--planners", "foo"], capsys)
    assert code == 2
    assert "--planners: unknown planner(s) foo (known: builtin, exact" in line


def test_bench_planners_unknown_reference(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["bench", "planners", "--planners", "builtin", "--reference", "nope"]
    code, line = _exit_and_message(argv, capsys)
    assert (code, "--reference: unknown planner(s) nope" in line) == (2, True)


@pytest.mark.parametrize("argv", [["bench", "paper", "--timeout", "nan"],
                                  ["bench", "cap", "--seeds", "0"],
                                  ["bench", "paper", "--steps", "90,360"],
                                  ["bench", "paper", "--jobs", "-2"],
                                  ["bench", "paper", "--jobs", "1000"],
                                  ["fuzz", "--jobs", "1000"]])
def test_bench_sweeps(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    code, line = _exit_and_message(argv, capsys)
    assert code == 2 and "must be" in line


@pytest.mark.parametrize(("step", "why"), [("360", ", got '360'"), ("0", ", got '0'"),
                                          ("7", " (7 does not divide 360)"),
                                          ("-90", ", got '-90'")])
def test_generate_step(step: str, why: str, tmp_path: Path,
                       capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "task"
    argv = ["generate", "basic", "--joints", "3", "--step", step, "-o", str(out)]
    code, line = _exit_and_message(argv, capsys)
    assert code == 2
    assert f"--step must be whole degrees in 1..180 that divide 360{why}" in line
    assert not out.exists()


@pytest.mark.parametrize("option", ["--noise", "--slip", "--actuation"])
def test_run_refuses_infinite_settings(option: str, tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    code, line = _exit_and_message(["run", option, "inf", "-o", str(tmp_path / "r")], capsys)
    assert code == 2 and option in line
