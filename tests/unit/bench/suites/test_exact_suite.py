"""``artiplan bench exact`` runs end to end and reports same-run ratios."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main


def test_bench_exact_reports_the_peer_ratio(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "exact.md"
    argv = ["bench", "exact", "--sizes", "50x30", "--repeats", "1", "--no-files",
            "--ground", "basic:3,conditional:2", "--cap", "2x90", "-o", str(out)]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert text == out.read_text()
    row = next(line for line in text.splitlines() if line.startswith("| 50 | 30°"))
    assert "×" in row
    assert "BFS ms" in text
    # The ground route agrees with the chain route (the suite checks) and is reported.
    assert next(line for line in text.splitlines() if line.startswith("| conditional | 2 |"))
    assert "| 5 | 12 | 248832 |" in text  # the group search on a ring of generators
    # A CAP-style chain: exact and admissible A* (own processes) agree on the optimum.
    cap = next(line for line in text.splitlines() if line.startswith("| 2 | 90° | 16 |"))
    assert cap.endswith("× |")


def test_bench_exact_rejects_a_bad_size(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "exact", "--sizes", "10x7"]) == 2
    assert "does not divide 360" in capsys.readouterr().err
    assert main(["bench", "exact", "--ground", "spiral:3"]) == 2
    assert "is not MODEL:JOINTS" in capsys.readouterr().err
    assert main(["bench", "exact", "--cap", "4x7"]) == 2
    assert "--cap: '4x7': must be whole degrees" in capsys.readouterr().err
