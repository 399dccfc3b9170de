"""``artiplan demo``: the built-in planner's validated plan, executed by the simulated
dual-arm robot with one injected slip, a replan, and the goal reached."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from artiplan.cli.main import main
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.validate import validate
from artiplan.validate.planfile import load_plan

pytestmark = pytest.mark.integration


def test_demo_replans_after_the_slip_and_reaches_the_goal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "artiplan-demo"
    assert main(["demo", "-o", str(out)]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "domain.pddl",
        "execution.gif",
        "final.png",
        "plan.ipc",
        "problem.pddl",
        "trace.json",
    ]
    trace = json.loads((out / "trace.json").read_text())
    assert trace["config"]["planner"] == "builtin"
    assert trace["config"]["joints"] == 7 and trace["config"]["step"] == 90
    events = trace["events"]
    plans = [e for e in events if e["event"] == "plan"]
    assert plans and all(p["valid"] is True for p in plans)
    assert sum(e["event"] == "replan" for e in events) >= 1
    assert any(e.get("outcome") == "slipped" for e in events)
    assert trace["summary"]["success"] is True
    assert trace["summary"]["replans"] >= 1
    with Image.open(out / "execution.gif") as gif:
        assert gif.n_frames > 20
    with Image.open(out / "final.png") as png:
        assert png.format == "PNG"
    # the written first task and plan validate on their own
    report = validate(
        load_domain(out / "domain.pddl"),
        load_problem(out / "problem.pddl"),
        load_plan(out / "plan.ipc"),
    )
    assert report.valid
    printed = capsys.readouterr().out
    assert "replan 1:" in printed and "success: yes" in printed
