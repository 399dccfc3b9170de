"""``artiplan bench planner``: the grounding and basic-model parts, on their quick sizes."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main


@pytest.mark.slow
def test_quick_grounding_and_basic_parts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "report.md"
    assert main(["bench", "planner", "--quick", "--grid", "none", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert out.read_text() == printed
    assert "20 joints × 36 orientations" in printed
    assert "2808 operators" in printed  # exact variant: 20 joints, 36 angles, l0 never turns
    assert "(optimal)" in printed  # basic model: the builtin plan has the optimal length
