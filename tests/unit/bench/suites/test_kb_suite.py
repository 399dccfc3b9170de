"""``artiplan bench kb`` runs end to end: every cell, the peer ratio, the target line."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main


def test_bench_kb_reports_every_cell_and_the_target(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "kb.txt"
    argv = ["bench", "kb", "--links", "3,8", "--histories", "0,2", "--repeats", "2",
            "-o", str(out)]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert text == out.read_text()
    rows = [line.split() for line in text.splitlines() if line[:5].strip().isdigit()]
    assert [(r[0], r[1]) for r in rows] == [("3", "0"), ("3", "2"), ("8", "0"), ("8", "2")]
    assert all(r[-1].endswith("x") for r in rows)
    assert "10 Hz target" not in text  # no 50-link cell with 1,000 stored was run
