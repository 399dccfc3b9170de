"""Issue 11, defect 9: the paper's own planners (Probe, Madagascar) could not join a sweep:
the benches took only registry names. Now ``--planner-cmd NAME='TEMPLATE'`` (repeatable)
and ``--plan-glob NAME=GLOB`` define planners by name, in ``solve`` and every bench.

The stand-in programs are real planners behind a command template: they run artiplan's
exact solver and write its plan in Madagascar's ``0 : (action …)`` or Probe's format."""

from __future__ import annotations

import csv
import shlex
import sys
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.engines.command import command_options
from artiplan.engines.registry import planner_names
from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, write_instance_files

#: Writes the exact solver's plan for DOMAIN PROBLEM to PLAN in Madagascar's format.
MADAGASCAR = """\
import subprocess, sys
domain, problem, plan = sys.argv[1:4]
out = subprocess.run([sys.executable, "-m", "artiplan.cli.main", "solve", "--planner", "exact",
                      domain, problem, "--quiet"], capture_output=True, text=True).stdout
steps = [line for line in out.splitlines() if line.startswith("(")]
with open(plan, "w") as handle:
    handle.write("".join(f"{i} : {step}\\n" for i, step in enumerate(steps)))
"""
#: The same in Probe's format: numbered plan files, the last one the best.
PROBE = MADAGASCAR.replace('f"{i} : {step}\\n"', 'f"{step}\\n"').replace(
    'open(plan, "w")', 'open(plan + ".1", "w")')


def _program(tmp_path: Path, name: str, body: str) -> str:
    path = tmp_path / f"{name}.py"
    path.write_text(body)
    return f"{shlex.quote(sys.executable)} {shlex.quote(str(path))}"


@pytest.fixture
def task(tmp_path: Path) -> tuple[str, str]:
    directory = write_instance_files(
        generate_instance(Model.CONDITIONAL, 3, 90, 1, Variant.EXACT), tmp_path / "task")
    return str(directory / "domain.pddl"), str(directory / "problem.pddl")


def test_solve_reads_madagascars_plan_format(
    task: tuple[str, str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    mp = _program(tmp_path, "mp", MADAGASCAR)
    argv = ["solve", *task, "--quiet", "--planner", "mp",
            "--planner-cmd", f"mp={mp} {{domain}} {{problem}} {{plan}}",
            "--plan-glob", "mp={plan}"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.startswith("(") and "; cost = " in out


def test_a_plan_file_in_madagascars_exact_format_validates(
    task: tuple[str, str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "plan.mp"
    assert main(["solve", *task, "--quiet", "--planner", "exact", "-o", str(plan)]) == 0
    steps = [line for line in plan.read_text().splitlines() if line.startswith("(")]
    plan.write_text("".join(f"{i} : {step}\n" for i, step in enumerate(steps)))
    assert plan.read_text().startswith("0 : (")
    assert main(["validate", *task, str(plan)]) == 0
    assert "plan valid" in capsys.readouterr().out


def test_bench_planners_runs_named_planners(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    mp, probe = _program(tmp_path, "mp", MADAGASCAR), _program(tmp_path, "probe", PROBE)
    argv = ["bench", "planners", "--joints", "2", "--seeds", "1", "--reference", "mp",
            "--planners", "mp,probe",
            "--planner-cmd", f"mp={mp} {{domain}} {{problem}} {{plan}}",
            "--planner-cmd", f"probe={probe} {{domain}} {{problem}} {{plan}}",
            "--plan-glob", "probe={plan}.*"]
    assert main(argv) == 0
    report = capsys.readouterr().out
    assert "| mp | 1/1 | solved |" in report and "| probe | 1/1 | solved |" in report


def test_bench_paper_sweeps_named_planners(tmp_path: Path) -> None:
    mp = _program(tmp_path, "mp", MADAGASCAR)
    out = tmp_path / "results"
    argv = ["bench", "paper", "-o", str(out), "--experiments", "E2", "--joints", "3",
            "--seeds", "1", "--timeout", "30", "--jobs", "1", "--planners", "exact,mp",
            "--planner-cmd", f"mp={mp} {{domain}} {{problem}} {{plan}}",
            "--plan-glob", "mp={plan}"]
    assert main(argv) == 0
    with open(out / "results.csv", encoding="utf-8", newline="") as handle:
        rows = {row["planner"]: row for row in csv.DictReader(handle)}
    assert rows["mp"]["status"] == "solved" and rows["mp"]["valid"] == "true"
    assert rows["mp"]["length"] == rows["mp"]["optimum"]


@pytest.mark.parametrize(("commands", "globs", "message"), [
    (["fd=probe {plan}"], [], "fd is a registered planner"),
    (["p=probe {plan}", "p=other {plan}"], [], "p is given twice"),
    ([], ["p={plan}*"], "p has no --planner-cmd p="),
])
def test_bad_named_commands(commands: list[str], globs: list[str], message: str) -> None:
    with pytest.raises(InputError, match=message):
        command_options(commands, globs, planner_names())


def test_a_bench_needs_names(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "planners", "--planner-cmd", "probe {plan}"]) == 2
    assert "take NAME=… in a benchmark" in capsys.readouterr().err
