"""``artiplan run``: one run writes trace, GIF and PNG; --trials writes the robustness plot;
bad arguments give one line, a non-zero exit and no files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main


def test_run_writes_trace_gif_png_and_prints_a_summary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    code = main(["run", "--preset", "three-loose", "--seed", "2", "--slip", "0", "-o", str(out)])
    printed = capsys.readouterr().out
    assert sorted(p.name for p in out.iterdir()) == ["execution.gif", "final.png", "trace.json"]
    trace = json.loads((out / "trace.json").read_text())
    assert trace["config"]["planner"] == "builtin"
    assert trace["config"]["preset"] == "three-loose"
    summary = trace["summary"]
    assert code == (0 if summary["success"] else 1)
    assert f"actions: {summary['actions']}; replans: {summary['replans']}" in printed
    assert "final error:" in printed


def test_trials_plot_both_models(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "trials"
    assert main(["run", "--trials", "2", "--noise", "0,4", "-o", str(out)]) == 0
    assert (out / "robustness.png").stat().st_size > 10000
    rows = (out / "robustness.csv").read_text().splitlines()
    assert rows[0].startswith("model,noise_deg,trials,successes,success_rate")
    assert sorted(r.split(",")[0] for r in rows[1:]) == ["basic"] * 2 + ["conditional"] * 2
    assert "planner exact" in capsys.readouterr().out


def test_trials_of_the_model_named(tmp_path: Path) -> None:
    out = tmp_path / "trials"
    assert main(["run", "--trials", "2", "--noise", "0", "--model", "basic", "-o", str(out)]) == 0
    rows = (out / "robustness.csv").read_text().splitlines()
    assert [r.split(",")[0] for r in rows[1:]] == ["basic"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--noise", "-1"], "--noise must be ≥ 0"),
        (["--step", "7"], "does not divide 360"),
        (["--preset", "nine-wobbly"], "unknown preset 'nine-wobbly'"),
        (["--slip", "2"], "--slip must be a probability"),
        (["--trials", "3", "--noise", "1,-2"], "--noise must be ≥ 0"),
        (["--model", "relative"], "unknown model"),
        (["--planner", "nope"], "unknown planner 'nope'"),
        (["--backend", "mujoco"], "unknown robot backend 'mujoco' (known: kinematic, physics)"),
        (["--image-noise", "4"], "image noise needs a camera"),
        (["--image-noise", "4,1,2"], "--image-noise takes PIXEL or PIXEL,BLUR"),
        (["--image-noise", "-3"], "--image-noise must be ≥ 0"),
        (["--perception", "sonar"], "--perception must be tags or depth, got 'sonar'"),
        (["--perception", "depth"], "depth perception needs a camera"),
        (["--depth-noise", "-1"], "--depth-noise must be ≥ 0"),
        (["--depth-noise", "1,2"], "--depth-noise take one value unless --trials"),
    ],
)
def test_bad_arguments_one_line_no_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    out = tmp_path / "out"
    assert main(["run", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []
