"""Plan files in the formats planners write, and located errors for everything else."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.errors import InputError, PlanFileError
from artiplan.plan import PlanStep
from artiplan.validate.planfile import load_plan, parse_plan

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"


@pytest.mark.parametrize(
    "text",
    [
        "(move a b)\n(stop c)\n",  # IPC / FD
        "; header\n\n(MOVE A B)\n  (Stop C)  ; done\n; cost = 2 (unit cost)\n",  # Probe, case
        "0.001: (move a b)\n0.003: (stop c)\n",  # timestamps
        "0.00100: (move a b) [1]\n0.00300:(stop c)[1.000]\n",  # LLM / temporal
        "; Version LPG-td-1.4\n; NrActions 2\n\n0:   (MOVE A B) [1]\n0:   (STOP C) [1]\n",  # LPG
        "0 : ( move  a\tb )\n1 : (stop c)\n",  # spacing
    ],
    ids=["ipc", "probe", "timestamps", "durations", "lpg", "spacing"],
)
def test_formats(text: str) -> None:
    plan = parse_plan(text)
    assert [(s.action, s.args) for s in plan] == [("move", ("a", "b")), ("stop", ("c",))]


def test_steps_keep_file_lines() -> None:
    plan = parse_plan("; c\n\n(a)\n(b x)\n")
    assert plan.steps == (PlanStep("a", (), 3), PlanStep("b", ("x",), 4))
    assert [s.line for s in plan] == [3, 4]


@pytest.mark.parametrize(
    ("text", "line", "cause"),
    [
        ("(a)\nmove a b\n", 2, "expected '(action args ...)'"),
        ("(a)\n(b (c))\n", 2, "nested"),
        ("(a)\n\n(b c\n", 3, "unbalanced"),
        ("(a) extra\n", 1, "after ')'"),
        ("step 1: (a)\n", 1, "before '('"),
        ("()\n", 1, "empty step"),
    ],
)
def test_errors_have_lines(text: str, line: int, cause: str) -> None:
    with pytest.raises(PlanFileError) as info:
        parse_plan(text, "bad.plan")
    assert info.value.line == line
    assert cause in info.value.message
    assert str(info.value).startswith(f"bad.plan:{line}: ")


def test_load_plan_files(tmp_path: Path) -> None:
    plan = load_plan(FIXTURES / "depot-typed" / "p01-lpg.plan")
    assert len(plan) == 10
    assert plan.steps[0] == PlanStep("service", ("t1", "central"))
    with pytest.raises(InputError, match="no such file"):
        load_plan(tmp_path / "missing.plan")


def test_teriyaki_plans_parse(teriyaki: Path) -> None:
    llm = load_plan(teriyaki / "plans" / "llm-macro" / "p00002.plan")
    first = PlanStep("release-links", ("link4", "link3", "joint3", "gleft", "gright"))
    assert llm.steps[0] == first
    probe = load_plan(teriyaki / "plans" / "probe-nomacro" / "p00001.plan")
    assert probe.steps[0].action == "release-links"
    with pytest.raises(PlanFileError) as info:  # the model's output stops mid-line
        load_plan(teriyaki / "plans" / "llm-macro" / "p00042.plan")
    assert info.value.line == 43
