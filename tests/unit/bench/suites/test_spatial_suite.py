"""``artiplan bench spatial`` runs end to end: journal, report with the optimum, figure."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from artiplan.cli.main import main


def test_bench_spatial_writes_results_report_and_figure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "bench"
    argv = ["bench", "spatial", "--joints", "2", "--seeds", "1", "--planners",
            "builtin,fd-lama-first", "--jobs", "1", "-o", str(out)]
    assert main(argv) == 0
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert len(rows) == 4  # 2 models x 2 planners
    assert {r["optimum_method"] for r in rows} == {"per-joint", "bfs"}
    assert all(r["status"] == "solved" and r["valid"] == "true" for r in rows)
    report = (out / "report.md").read_text()
    for model in ("basic3d", "conditional3d"):
        assert f"## {model}" in report
    builtin = next(r for r in rows if r["planner"] == "builtin" and r["model"] == "basic3d")
    row = next(line for line in report.splitlines() if line.startswith("| 2 |"))
    assert row.split(" | ")[1] == f"{float(builtin['optimum']):.1f}"
    assert "×" in row and "Invalid plans: 0." in report
    assert (out / "spatial.png").stat().st_size > 10_000
    assert "report.md" in capsys.readouterr().err


def test_bench_spatial_rejects_an_unknown_model(capsys: pytest.CaptureFixture[str],
                                                tmp_path: Path) -> None:
    assert main(["bench", "spatial", "--models", "basic", "-o", str(tmp_path / "b")]) == 2
    assert "choose among basic3d, conditional3d" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()
