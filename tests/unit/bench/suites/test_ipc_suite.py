"""``bench ipc``: finding problems and their domain files in the IPC layouts, the report."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.bench.records import RunRecord
from artiplan.bench.suites.ipc import cost_ratio, discover, domain_file_for, render
from artiplan.errors import InputError


def _touch(folder: Path, *names: str) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    for name in names:
        (folder / name).write_text("(define)\n", encoding="utf-8")


def test_shared_and_per_problem_domain_files(tmp_path: Path) -> None:
    _touch(tmp_path / "gripper", "domain.pddl", "p10.pddl", "p2.pddl", "p1.pddl")
    _touch(tmp_path / "airport", "p01-domain.pddl", "p01-airport1-p1.pddl",
           "p02-domain.pddl", "p02-airport1-p2.pddl")
    _touch(tmp_path / "psr", "domain_p01.pddl", "p01.pddl", "p02.pddl")  # p02 has no domain
    found = discover(tmp_path, per_domain=2)
    assert [(i.domain, i.problem.name, i.domain_file.name) for i in found] == [
        ("airport", "p01-airport1-p1.pddl", "p01-domain.pddl"),
        ("airport", "p02-airport1-p2.pddl", "p02-domain.pddl"),
        ("gripper", "p1.pddl", "domain.pddl"),
        ("gripper", "p2.pddl", "domain.pddl"),  # natural order: p2 before p10
        ("psr", "p01.pddl", "domain_p01.pddl"),
    ]
    assert domain_file_for(tmp_path / "psr" / "p02.pddl") is None


def test_domain_filter_and_bad_directories(tmp_path: Path) -> None:
    _touch(tmp_path / "a", "domain.pddl", "p01.pddl")
    _touch(tmp_path / "b", "domain.pddl", "p01.pddl")
    assert [i.domain for i in discover(tmp_path, None, ["b"])] == ["b"]
    with pytest.raises(InputError, match="no domain folder c"):
        discover(tmp_path, None, ["c"])
    with pytest.raises(InputError, match="not a directory"):
        discover(tmp_path / "missing", None)
    _touch(tmp_path / "empty" / "x")
    with pytest.raises(InputError, match="no domain folder with PDDL problems"):
        discover(tmp_path / "empty", None)


def test_cost_ratio_against_zero_cost_plans() -> None:
    assert cost_ratio(6, 4) == 1.5
    assert cost_ratio(0, 0) == 1.0
    assert cost_ratio(2, 0) == 3.0


def _run(cell: str, planner: str, status: str, wall: str, cost: str, *,
         valid: str = "true") -> RunRecord:
    domain, problem = cell.split("/")
    return RunRecord.from_row({
        "experiment": "ipc", "model": domain, "variant": problem, "joints": "0", "step": "0",
        "seed": "1", "planner": planner, "status": status, "cpu": wall, "wall": wall,
        "memory": "20", "length": cost if status == "solved" else "", "optimum": "",
        "valid": valid if status == "solved" else "", "message": "", "domain_file":
        "domain.pddl", "cost": cost})


def test_report_counts_coverage_invalid_plans_crashes_and_ratios() -> None:
    runs = [
        _run("d1/p01", "builtin", "solved", "1.0", "10"),
        _run("d1/p01", "fd-lama-first", "solved", "0.5", "8"),
        _run("d1/p02", "builtin", "solved", "3.0", "12", valid="false"),
        _run("d1/p02", "fd-lama-first", "solved", "1.0", "12"),
        _run("d2/p01", "builtin", "error", "0.1", ""),
        _run("d2/p01", "fd-lama-first", "timeout", "30", ""),
    ]
    text = render(runs, ["builtin", "fd-lama-first"], 30.0, 4000)
    # d1: builtin solved 1 (the rejected plan does not count), 1 invalid; ratios from p01.
    assert "| d1 | 2 | 1 | 1 | 0 | 2 | 0 | 0 | 2.00 | 2.00 | 1.25 |" in text
    assert "| d2 | 1 | 0 | 0 | 1 | 0 | 0 | 0 | – | – | – |" in text
    assert "| **all** | 3 | 1 | 1 | 1 | 2 | 0 | 0 | 2.00 | 2.00 | 1.25 |" in text
    assert "Coverage builtin / fd-lama-first: 1 / 2 = 50.0 %." in text
    assert "- d1/p02 builtin: solved (plan rejected by VAL)" in text
