"""The interim ``artiplan demo``: both formulations of the 7-link object, solved by FD."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main

pytestmark = pytest.mark.integration


def test_demo_writes_and_solves_both_formulations(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "artiplan-demo"
    assert main(["demo", "-o", str(out)]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == ["basic-exact-j07-s090-seed1", "conditional-exact-j07-s090-seed1"]
    for name in names:
        files = sorted(p.name for p in (out / name).iterdir())
        assert files == ["domain.pddl", "instance.json", "plan.ipc", "problem.pddl"]
    printed = capsys.readouterr().out
    assert printed.count("the robot's rotations reach the goal") == 2
