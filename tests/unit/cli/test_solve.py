"""``artiplan solve``: plan on stdout, stats on stderr, the exit-code table, atomic -o."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, save_instance, write_instance_files
from artiplan.validate import validate_files

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"


def _files(tmp_path: Path, joints: int = 4, step: int = 90) -> tuple[str, str]:
    instance = generate_instance(Model.CONDITIONAL, joints, step, 3, Variant.EXACT)
    directory = write_instance_files(instance, tmp_path / "task")
    return str(directory / "domain.pddl"), str(directory / "problem.pddl")


def test_solve_prints_a_valid_plan_and_stats(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain, problem = _files(tmp_path)
    out = tmp_path / "plan.txt"
    assert main(["solve", domain, problem, "-o", str(out), "--quiet"]) == 0
    captured = capsys.readouterr()
    assert out.read_text() == captured.out
    assert captured.out.rstrip().splitlines()[-1].startswith("; cost = ")
    for label in ("grounded facts", "grounded operators", "expansions", "peak memory"):
        assert f"; {label}: " in captured.err
    assert validate_files(domain, problem, out).valid


def test_optimal_search_says_so(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    domain, problem = _files(tmp_path, 3, 60)
    assert main(["solve", domain, problem, "--search", "astar", "--quiet"]) == 0
    assert "(optimal)" in capsys.readouterr().out


def test_instance_json_and_json_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    instance = generate_instance(Model.BASIC, 5, 60, 2, Variant.EXACT)
    path = tmp_path / "instance.json"
    save_instance(instance, path)
    assert main(["solve", str(path), "--json", "--quiet"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["status"] == "solved"
    assert payload["cost"] == len(payload["plan"]) > 0
    assert payload["stats"]["operators"] > 0


def test_unsolvable_exit_code(capsys: pytest.CaptureFixture[str]) -> None:
    domain = FIXTURES / "arm-basic" / "domain.pddl"
    problem = FIXTURES / "arm-basic" / "unsolvable.pddl"
    assert main(["solve", str(domain), str(problem), "--quiet"]) == 3
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "unsolvable" in captured.err and "unreachable" in captured.err


def test_timeout_exit_code(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    domain, problem = _files(tmp_path, 12, 30)
    out = tmp_path / "plan.txt"
    code = main(["solve", domain, problem, "--search", "astar", "--timeout", "0.3",
                 "-o", str(out), "--quiet"])
    assert code == 4
    assert "timeout" in capsys.readouterr().err
    assert not out.exists()


def test_memory_limit_exit_code(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    domain, problem = _files(tmp_path, 12, 30)
    assert main(["solve", domain, problem, "--search", "astar", "--memory", "1", "--quiet"]) == 5
    assert "memout" in capsys.readouterr().err


def test_unsupported_requirement_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain = tmp_path / "durative.pddl"
    domain.write_text(
        "(define (domain d)\n  (:requirements :strips\n     :durative-actions)\n"
        "  (:predicates (p)))\n"
    )
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem q) (:domain d) (:init) (:goal (p)))\n")
    assert main(["solve", str(domain), str(problem)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert ":durative-actions" in err[0] and f"{domain}:3" in err[0]


def test_timeout_while_grounding(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    instance = generate_instance(Model.BASIC, 400, 30, 1, Variant.EXACT)
    directory = write_instance_files(instance, tmp_path / "big")
    argv = ["solve", str(directory / "domain.pddl"), str(directory / "problem.pddl")]
    assert main([*argv, "--timeout", "0.01", "--quiet"]) == 4
    assert "while grounding" in capsys.readouterr().err


def test_the_timeout_counts_the_commands_cpu_not_its_callers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A Python program that has used more CPU than the limit before it calls the command
    # (a test worker, a notebook) still gives the command its whole budget.
    import time

    busy_until = time.process_time() + 1.2
    while time.process_time() < busy_until:
        pass
    domain, problem = _files(tmp_path)
    assert main(["solve", domain, problem, "--timeout", "1", "--quiet"]) == 0, \
        capsys.readouterr().err
