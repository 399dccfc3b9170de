"""``artiplan run --backend physics``: an object out of both arms' reach ends blocked."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import artiplan.physics  # noqa: F401  (selects EGL before mujoco is first imported)

pytest.importorskip("mujoco", reason="the physics extra is not installed")

from artiplan.cli.main import main

#: One 20 cm link laid at the table's far end, beyond where either UR10 reaches (at 1.1 m
#: some of its turns are in reach).
OUT_OF_REACH = ["--preset", "seven-stiff", "--joints", "1", "--lay-at", "1.15,0"]
QUIET = ["--backend", "physics", "--noise", "0", "--slip", "0", "--planner", "exact"]


def test_an_unreachable_object_ends_blocked_with_the_reason(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    assert main(["run", *QUIET, *OUT_OF_REACH, "-o", str(out)]) == 1
    printed = capsys.readouterr()
    assert "blocked" in printed.out and "no free arm pair reaches" in printed.out
    assert printed.err == ""
    assert sorted(p.name for p in out.iterdir()) == ["execution.mp4", "final.png", "trace.json"]
    trace = json.loads((out / "trace.json").read_text(encoding="utf-8"))
    assert trace["summary"]["actions"] == 0
    assert trace["summary"]["reason"].startswith("blocked")
    # Both turns were refused, excluded and planned around until no plan was left.
    excluded = [s for e in trace["events"] if e["event"] == "blocked" for s in e["excluded"]]
    assert len(excluded) == 2 and "no plan avoids the 2 steps refused" in printed.out


def test_laying_the_object_off_the_table_is_one_line_and_no_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    args = ["run", *QUIET, "--preset", "three-loose", "--lay-at", "1.1,0", "-o", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "would hang off the table" in err
    assert not out.exists()
