"""``artiplan bench paper``: the real --quick path end to end, and its files' structure."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import pytest

from artiplan.bench.journal import COLUMNS
from artiplan.cli.main import main

pytestmark = [pytest.mark.integration, pytest.mark.slow]

REPO = Path(__file__).resolve().parents[2]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, encoding="utf-8", newline="") as handle:
        reader = csv.DictReader(handle)
        assert tuple(reader.fieldnames or ()) == COLUMNS
        return list(reader)


def _key(row: dict[str, str]) -> tuple[str, ...]:
    return tuple(row[c] for c in COLUMNS[:7])


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The real ``--quick`` sweep, once, as a user runs it (a subprocess, two jobs)."""
    out = tmp_path_factory.mktemp("bench") / "quick"
    completed = subprocess.run(
        [sys.executable, "-m", "artiplan.cli.main", "bench", "paper", "--quick", "--jobs", "2",
         "-o", str(out)],
        cwd=REPO, capture_output=True, text=True, timeout=600, check=False,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert completed.returncode == 0, completed.stderr[-3000:]
    assert "ETA" in completed.stderr  # the progress bar
    return out


def test_quick_writes_every_output(quick_run: Path) -> None:
    for name in ("results.csv", "optima.csv", "report.md", "fig6.png", "fig7.png",
                 "quality.png"):
        assert (quick_run / name).is_file(), name
    for name in ("fig6.png", "fig7.png", "quality.png"):
        data = (quick_run / name).read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 10_000, name
    assert any((quick_run / "instances").glob("*/problem.pddl"))


def test_quick_results_are_complete_valid_and_sane(quick_run: Path) -> None:
    rows = _rows(quick_run / "results.csv")
    keys = [_key(r) for r in rows]
    assert len(keys) == len(set(keys))
    # --quick: E1 and E2 at j* 3..6, E3 at j* {3,5} x g* {90,60} for both models, 1 seed,
    # three planners.
    assert len(rows) == (4 + 4 + 2 * 2 * 2) * 3
    assert {r["planner"] for r in rows} == {"builtin", "exact", "fd-lama-first"}
    assert {r["experiment"] for r in rows} == {"E1", "E2", "E3"}
    for row in rows:
        assert row["status"] == "solved", row
        assert row["valid"] == "true", row
        length, optimum = int(row["length"]), int(row["optimum"])
        assert 0 < optimum <= length, row
        assert 0.0 <= float(row["cpu"]) <= 20.0 and float(row["wall"]) >= 0.0
        if row["planner"] == "exact":
            assert length == optimum


def test_quick_report_has_every_section_beside_the_paper(quick_run: Path) -> None:
    text = (quick_run / "report.md").read_text(encoding="utf-8")
    for heading in ("## E1", "## E2", "## E3", "## E4"):
        assert heading in text
    assert text.count("**Paper:**") >= 4
    assert "85%" in text and "Wilcoxon" in text and "two orders of magnitude" in text
    assert "| j* | optimum | builtin | exact | fd-lama-first |" in text
    assert "All returned plans are valid." in text


def test_bad_planner_is_one_line_error_and_writes_nothing(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]
                                                          ) -> None:
    out = tmp_path / "never"
    assert main(["bench", "paper", "--quick", "--planners", "no-such-planner", "-o",
                 str(out)]) == 2
    assert "unknown planner" in capsys.readouterr().err
    assert not out.exists()
