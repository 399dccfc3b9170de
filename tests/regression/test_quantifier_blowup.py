"""Found while the fuzz suite ran (issue 11): a goal quantified over four variables of 63
objects (15.7 million bindings) made ``solve --timeout 5`` run for minutes (the deadline
was checked between facts, not inside one join) and ``validate`` run for minutes too. Now
the grounding's joins check the deadline (exit 4 on time), and the validator refuses a
quantifier that would try over a million unnarrowed bindings (one line, exit 2)."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.validate.compiled import MAX_BINDINGS

LIGHTS = Path(__file__).resolve().parents[1] / "fixtures" / "pddl" / "lights-adl"


@pytest.fixture
def huge_goal(tmp_path: Path) -> Path:
    text = (LIGHTS / "p01.pddl").read_text()
    extra = " ".join(f"x{i}" for i in range(60))
    text = text.replace("(:objects l1 l2 l3 - light", f"(:objects l1 l2 l3 {extra} - light")
    text = text.replace("(forall (?r - room) (dark ?r))",
                        "(forall (?a ?b ?c ?d - light) (or (on ?a) (on ?b) (on ?c) (on ?d)))")
    path = tmp_path / "huge.pddl"
    path.write_text(text)
    return path


def test_solve_keeps_its_time_limit(huge_goal: Path,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    started = time.monotonic()
    code = main(["solve", str(LIGHTS / "domain.pddl"), str(huge_goal), "--timeout", "2",
                 "--quiet"])
    assert code == 4
    assert time.monotonic() - started < 2 + 10
    assert "time limit reached while grounding" in capsys.readouterr().err


def test_validate_refuses_the_enumeration(huge_goal: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    started = time.monotonic()
    assert main(["validate", str(LIGHTS / "domain.pddl"), str(huge_goal),
                 str(LIGHTS / "p01.plan")]) == 2
    assert time.monotonic() - started < 10
    assert capsys.readouterr().err.strip() == (
        "artiplan: error: refused: the quantifier over ?a ?b ?c ?d (line 6) would try "
        f"15,752,961 bindings that the state does not narrow down; the limit is "
        f"{MAX_BINDINGS:,}")
