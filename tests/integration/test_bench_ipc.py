"""``bench ipc`` on the language fixtures: both planners, every plan checked by VAL."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from artiplan.cli.main import main

pytestmark = [pytest.mark.integration, pytest.mark.slow]

FIXTURES = Path(__file__).parents[1] / "fixtures" / "pddl"
#: One fixture per part of the language: costs, either, derived, ADL, repeated variable.
DOMAINS = "courier-costs,stacker-either,circuit-derived,workshop-adl,relay-placeholders"


def test_language_fixtures_with_both_planners(tmp_path: Path) -> None:
    out = tmp_path / "ipc"
    assert main(["bench", "ipc", str(FIXTURES), "-o", str(out), "--domains", DOMAINS,
                 "--problems-per-domain", "1", "--timeout", "20"]) == 0
    with open(out / "results.csv", encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 5 * 2
    ours = {r["model"]: r for r in rows if r["planner"] == "builtin"}
    assert set(ours) == set(DOMAINS.split(","))
    # Every builtin plan solved and confirmed by VAL, its cost VAL's final value.
    assert all(r["status"] == "solved" and r["valid"] == "true" for r in ours.values())
    assert all(int(r["cost"]) >= 0 for r in ours.values())
    assert int(ours["courier-costs"]["cost"]) != int(ours["courier-costs"]["length"])
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "| **all** | 5 | 5 | 0 | 0 |" in report
    assert "Coverage builtin / fd-lama-first:" in report
    # Resuming finds every run journaled and runs nothing again.
    assert main(["bench", "ipc", str(FIXTURES), "-o", str(out), "--domains", DOMAINS,
                 "--problems-per-domain", "1", "--timeout", "20", "--resume"]) == 0
    with open(out / "results.csv", encoding="utf-8", newline="") as handle:
        assert len(list(csv.DictReader(handle))) == 10
