"""Regression: an empty Probe plan (goal true initially, p00042) must not break the report."""

from __future__ import annotations

from artiplan.bench.records import RunRecord
from artiplan.bench.suites.teriyaki import render


def _row(problem: str, length: str, probe: str) -> RunRecord:
    return RunRecord.from_row({
        "experiment": "teriyaki", "model": "m_0", "variant": "authors", "joints": "3",
        "step": "15", "seed": problem[1:], "planner": "builtin", "status": "solved",
        "cpu": "0.1", "wall": "0.1", "memory": "1", "length": length, "optimum": "",
        "valid": "true", "message": "", "problem": problem, "probe_length": probe})


def test_empty_probe_plan_has_no_ratio_but_counts_as_solved() -> None:
    text = render([_row("p00042", "0", "0"), _row("p00001", "30", "20"),
                   _row("p00002", "10", "")], cutoff=60.0)
    assert "Probe (from the data set): 2/3 solved." in text
    assert "| builtin | 3/3 |" in text
    assert "| 1.50 | 1 |" in text  # ratio over the non-empty pair; one rescued problem
