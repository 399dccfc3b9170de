"""``artiplan bench exact`` runs end to end and reports same-run ratios."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main


def test_bench_exact_reports_the_peer_ratio(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "exact.md"
    argv = ["bench", "exact", "--sizes", "50x30", "--repeats", "1", "--no-files", "-o", str(out)]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert text == out.read_text()
    row = next(line for line in text.splitlines() if line.startswith("| 50 | 30°"))
    assert "×" in row
    assert "BFS ms" in text


def test_bench_exact_rejects_a_bad_size(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "exact", "--sizes", "10x7"]) == 2
    assert "does not divide 360" in capsys.readouterr().err
