"""``artiplan generate`` with ``--limits`` and ``rope``, and ``artiplan draw``: what they
write, and bad input (one line naming the cause, exit 2, no files)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from artiplan.cli.main import main


def test_generate_rope(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "rope"
    assert main(["generate", "rope", "--links", "24", "--step", "30", "--shape", "circle",
                 "--seed", "2", "-o", str(out)]) == 0
    assert "rope-circle-n024-s030-seed2" in capsys.readouterr().out
    document = json.loads((out / "instance.json").read_text())
    assert document["limits"]["preset"] == "rope" and document["version"] == 2
    assert "articulated-conditional-exact-limited-bends" in (out / "domain.pddl").read_text()
    assert "(bend-step l2 j2 b0 bp1)" in (out / "problem.pddl").read_text()


def test_generate_rope_with_derived_orientations(tmp_path: Path) -> None:
    out = tmp_path / "rope"
    assert main(["generate", "rope", "--links", "20", "--step", "90", "--shape", "u",
                 "--encoding", "derived", "-o", str(out)]) == 0
    assert json.loads((out / "instance.json").read_text())["limits"]["encoding"] == "derived"
    domain, problem = (out / "domain.pddl").read_text(), (out / "problem.pddl").read_text()
    assert "articulated-conditional-exact-limited-derived" in domain
    assert "(:derived (angle-joint ?a - angle ?j - joint)" in domain
    assert "affected" not in problem and "(forall (?js" not in domain
    # Orientations are derived, so only the goal names them.
    init, goal = problem.split("(:goal")
    assert "(angle-joint" not in init and "(angle-joint" in goal and "(placement d" in init
    assert main(["solve", str(out / "instance.json"), "--quiet", "-o",
                 str(tmp_path / "plan")]) == 0
    assert main(["validate", str(out / "domain.pddl"), str(out / "problem.pddl"),
                 str(tmp_path / "plan")]) == 0


def test_generate_with_limits(tmp_path: Path) -> None:
    out = tmp_path / "task"
    assert main(["generate", "basic", "--joints", "4", "--step", "30", "--limits", "wooden",
                 "-o", str(out)]) == 0
    assert json.loads((out / "instance.json").read_text())["name"] == (
        "basic-exact-wooden-j04-s030-seed1")
    assert "(within-limit j2 d90)" in (out / "problem.pddl").read_text()
    assert "(within-limit j2 d120)" not in (out / "problem.pddl").read_text()


@pytest.mark.parametrize(("argv", "message"), [
    (["rope", "--links", "20", "--step", "10", "--shape", "circle"], "needs 36 bends"),
    (["rope", "--links", "30", "--step", "40", "--shape", "s"], "not a whole number of 40°"),
    (["rope", "--links", "30", "--step", "30"], "--shape is required"),
    (["rope", "--links", "30", "--step", "30", "--shape", "knot"], "unknown rope shape"),
    (["rope", "--links", "30", "--step", "30", "--shape", "u", "--limits", "wooden"],
     "--limits does not apply to a rope"),
    (["basic", "--joints", "3", "--step", "90", "--shape", "u"], "--links and --shape are for"),
    (["basic", "--joints", "3", "--step", "90", "--limits", "stiff-cable"], "allows no bend"),
    (["basic", "--joints", "3", "--step", "90", "--limits", "bendy"], "unknown joint-limit"),
    (["conditional", "--joints", "3", "--step", "90", "--variant", "paper", "--limits",
      "wooden"], "exact variant only"),
])
def test_bad_input_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                               argv: list[str], message: str) -> None:
    out = tmp_path / "out"
    assert main(["generate", *argv, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_a_limit_that_excludes_the_goal(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    # Seed 1 at 90 degrees has a goal that bends j2 by 180 degrees: outside wooden's ±90°.
    assert main(["generate", "conditional", "--joints", "5", "--step", "90", "-o",
                 str(tmp_path / "free")]) == 0
    source = tmp_path / "free" / "instance.json"
    assert main(["generate", "--from", str(source), "--limits", "wooden", "-o",
                 str(tmp_path / "limited")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"artiplan: error: {source}: the ") and "outside its ±90° limit" in err
    assert not (tmp_path / "limited").exists()


def test_draw_shapes_and_plan(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    task = tmp_path / "task"
    assert main(["generate", "conditional", "--joints", "4", "--step", "60", "--limits",
                 "wooden", "-o", str(task)]) == 0
    plan = tmp_path / "plan.ipc"
    assert main(["solve", str(task / "instance.json"), "--quiet", "-o", str(plan)]) == 0
    steps = [line for line in plan.read_text().splitlines() if line.startswith("(")]
    assert main(["draw", str(task / "instance.json"), "--plan", str(plan), "-o",
                 str(tmp_path / "pictures")]) == 0
    with Image.open(tmp_path / "pictures" / "shapes.png") as png:
        assert png.size[0] > 600
    with Image.open(tmp_path / "pictures" / "plan.gif") as gif:
        assert gif.n_frames == len(steps) + 1
    plan.write_text("(increase-angle l1 l0 j1 d0 d60 j0 d0)\n" * 7)
    capsys.readouterr()
    assert main(["draw", str(task / "instance.json"), "--plan", str(plan), "-o",
                 str(tmp_path / "bad")]) == 2
    assert "the plan does not solve the task" in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()
