"""``artiplan run --preset rope``: bad rope options are one line, exit 2, no output."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.cli.main import main


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--preset", "rope", "--goal-shape", "zigzag"], "unknown goal shape 'zigzag'"),
        (["--preset", "seven-stiff", "--goal-shape", "s"], "are for the rope preset"),
        (["--preset", "rope", "--backend", "kinematic"], "runs in the physics backend"),
        (["--preset", "rope", "--goal-shape", "s", "--goal-file", "g.json"], "not both"),
    ],
)
def test_bad_rope_options_are_one_line_and_no_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    out = tmp_path / "run"
    backend = [] if "--backend" in args else ["--backend", "physics"]
    assert main(["run", *backend, *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not out.exists()


def test_a_bad_goal_file_names_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    goal = tmp_path / "goal.json"
    goal.write_text('{"format": "artiplan-rope-goal", "version": 1, "points": [[0, 0]]}')
    out = tmp_path / "run"
    args = ["run", "--backend", "physics", "--preset", "rope", "--goal-file", str(goal)]
    assert main([*args, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(goal) in err and "at least two" in err and err.count("\n") == 1
    assert not out.exists()
