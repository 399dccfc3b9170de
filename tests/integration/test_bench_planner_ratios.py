"""``artiplan bench planners``: a real (tiny) run of the comparison table."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main

pytestmark = pytest.mark.integration


def test_bench_planners_table(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "planners.md"
    argv = ["bench", "planners", "--joints", "2", "--seeds", "1", "-o", str(out)]
    assert main([*argv, "--planners", "fd-lama-first,lpg,exact"]) == 0
    printed = capsys.readouterr().out
    assert out.read_text() == printed
    table = [line for line in printed.splitlines() if line.startswith("| ")]
    rows = {line.split("|")[1].strip(): line for line in table}
    assert "| 1.00x |" in rows["fd-lama-first"]  # the reference against itself
    assert "| 1/1 | solved |" in rows["exact"]
    assert "unsupported" in rows["lpg"]  # conditional model: LPG refuses, no figures
