"""``artiplan bench extensions --quick``: every grid runs end to end and reports (builtin only,
so that it takes seconds)."""

from __future__ import annotations

import csv
import shlex
import sys
from pathlib import Path

import pytest
from PIL import Image

from artiplan.bench.grids import GRIDS
from artiplan.cli.main import main


def test_quick_writes_results_report_and_figures(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ext"
    assert main(["bench", "extensions", "--quick", "--planners", "builtin", "--jobs", "2",
                 "-o", str(out)]) == 0
    with (out / "results.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert rows and all(row["status"] == "solved" and row["valid"] == "true" for row in rows)
    assert {row["experiment"].split("-")[0] for row in rows} == {"limits", "rope", "3d"}
    # The 3D grid computes its optima itself (BFS, per-joint distances): every 3D run has one.
    spatial = [row for row in rows if row["experiment"].startswith("3d-")]
    assert spatial and all(int(row["length"]) >= int(row["optimum"]) for row in spatial)
    with (out / "optima.csv").open() as handle:
        optima = {(r["experiment"], r["variant"], r["joints"], r["step"]): r["length"]
                  for r in csv.DictReader(handle)}
    # A* is optimal and builtin's default search may not be: never shorter than the optimum.
    for row in rows:
        optimum = optima.get((row["experiment"], row["variant"], row["joints"], row["step"]))
        if optimum:
            assert int(row["length"]) >= int(optimum) == int(row["optimum"])
    report = (out / "report.md").read_text()
    for name, grid in GRIDS.items():
        assert f"## {grid.title} (`{name}`)" in report
        with Image.open(out / f"{name}.png") as png:
            assert png.size[0] > 300
    assert "Invalid plans: 0." in report
    assert main(["bench", "extensions", "--quick", "--grids", "knots", "-o",
                 str(tmp_path / "bad")]) == 2
    assert "--grids: choose among" in capsys.readouterr().err


def test_bench_spatial_is_the_3d_grid_and_takes_named_planners(tmp_path: Path) -> None:
    out = tmp_path / "spatial"
    # A named command planner: the builtin planner again, as any external program would run.
    mine = (f"mine={shlex.quote(sys.executable)} -m artiplan.cli.main solve {{domain}} "
            "{problem} --quiet -o {plan}")
    assert main(["bench", "spatial", "--quick", "--planners", "builtin,mine", "--planner-cmd",
                 mine, "--plan-glob", "mine={plan}", "--jobs", "2", "-o", str(out)]) == 0
    with (out / "results.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert {row["model"] for row in rows} == {"basic3d", "conditional3d"}
    assert {row["planner"] for row in rows} == {"builtin", "mine"}
    assert all(row["status"] == "solved" and row["valid"] == "true" for row in rows)
    report = (out / "report.md").read_text()
    assert "## Multi-dimensional joints (3D) (`spatial`)" in report
    assert "Optimal reference: computed per instance." in report
    assert "(`limits`)" not in report and (out / "spatial.png").exists()
