"""``bench cap`` on a corner of the grid; ``bench teriyaki`` on a few of the authors' problems."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from artiplan.cli.main import main

pytestmark = [pytest.mark.integration, pytest.mark.slow]


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, encoding="utf-8", newline="") as handle:
        return list(csv.DictReader(handle))


def test_cap_corner(tmp_path: Path) -> None:
    out = tmp_path / "cap"
    assert main(["bench", "cap", "-o", str(out), "--joints", "3", "--steps", "180,90",
                 "--seeds", "1", "--planners", "exact,builtin", "--timeout", "20",
                 "--jobs", "2"]) == 0
    rows = _rows(out / "results.csv")
    assert {(r["model"], r["step"]) for r in rows} == {
        (m, s) for m in ("basic", "conditional") for s in ("180", "90")}
    assert len(rows) == 2 * 2 * 2
    assert all(r["status"] == "solved" and int(r["optimum"]) <= int(r["length"]) for r in rows)
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "| j* | g=2 | g=4 |" in report


def test_teriyaki_with_probe_lengths(tmp_path: Path, teriyaki: Path) -> None:
    out = tmp_path / "teriyaki"
    assert main(["bench", "teriyaki", "-o", str(out), "--data", str(teriyaki), "--limit", "3",
                 "--planners", "builtin,fd-lama-first", "--timeout", "30", "--jobs", "2"]) == 0
    rows = _rows(out / "results.csv")
    assert {r["problem"] for r in rows} == {"p00001", "p00002", "p00003"}
    assert len(rows) == 6
    # The built-in planner handles the authors' gripper domain; FD may reject its syntax.
    assert all(r["status"] == "solved" for r in rows if r["planner"] == "builtin")
    for row in rows:
        probe = teriyaki / "plans" / "probe-nomacro" / f"{row['problem']}.plan"
        assert (row["probe_length"] != "") == probe.exists()
        if row["status"] == "solved":
            assert row["valid"] == "true" and int(row["length"]) > 0
    assert "Probe (from the data set)" in (out / "report.md").read_text(encoding="utf-8")
