"""Reports name the failing step, the false condition and what holds instead; CLI exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.validate import validate, validate_files
from artiplan.validate.planfile import parse_plan

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"
DEPOT = FIXTURES / "depot-typed"
LIGHTS = FIXTURES / "lights-adl"


def test_valid_plan_report() -> None:
    report = validate_files(DEPOT / "domain.pddl", DEPOT / "p01.pddl", DEPOT / "p01.plan")
    assert report.valid
    assert report.plan_length == report.steps_applied == 10
    assert "plan valid" in report.to_text()
    assert report.to_dict()["failure"] is None


def test_false_precondition_names_step_atom_and_what_holds_instead() -> None:
    report = validate_files(
        DEPOT / "domain.pddl", DEPOT / "p01.pddl", DEPOT / "invalid" / "p01-broken.plan"
    )
    assert not report.valid
    failure = report.failure
    assert failure is not None
    assert failure.number == 2  # (drive t1 central rome) once the service is dropped
    assert str(failure.step) == "(drive t1 central rome)"
    assert [f.condition for f in failure.false_conditions] == ["(not (broken t1))"]
    text = report.to_text()
    assert "step 2" in text
    assert "(not (broken t1))" in text


def test_holds_instead_lists_the_atom_that_differs_in_one_argument() -> None:
    domain = load_domain(DEPOT / "domain.pddl")
    problem = load_problem(DEPOT / "p01.pddl", domain)
    report = validate(domain, problem, parse_plan("(service t1 central)\n(drive t1 rome milan)"))
    assert report.failure is not None
    (cond,) = report.failure.false_conditions
    assert cond.condition == "(at t1 rome)"
    assert cond.holds_instead == ("(at t1 central)",)
    assert "true instead: (at t1 central)" in report.to_text()


def test_forall_failure_names_the_counterexample() -> None:
    report = validate_files(
        LIGHTS / "domain.pddl", LIGHTS / "p01.pddl", LIGHTS / "invalid" / "p01-forall.plan"
    )
    assert report.failure is not None
    assert report.failure.number == 4
    conds = report.failure.false_conditions
    assert [c.condition for c in conds] == ["(not (on l1))"]
    assert dict(conds[0].binding) == {"?l": "l1"}


def test_unmet_goals_are_listed() -> None:
    report = validate_files(
        DEPOT / "domain.pddl", DEPOT / "p01.pddl", DEPOT / "invalid" / "p01-goal.plan"
    )
    assert not report.valid
    assert report.failure is None
    assert [g.condition for g in report.unmet_goals] == ["(at pkg2 central)"]
    assert report.to_dict()["unmet_goals"][0]["condition"] == "(at pkg2 central)"  # type: ignore[index]


def test_type_mismatch_is_reported() -> None:
    report = validate_files(
        DEPOT / "domain.pddl", DEPOT / "p01.pddl", DEPOT / "invalid" / "p01-type.plan"
    )
    assert report.failure is not None
    assert report.failure.kind == "type-mismatch"
    assert "needs a plane" in report.failure.message


def test_cli_exit_codes(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    domain, problem = str(DEPOT / "domain.pddl"), str(DEPOT / "p01.pddl")
    assert main(["validate", domain, problem, str(DEPOT / "p01.plan")]) == 0
    assert main(["validate", domain, problem, str(DEPOT / "invalid" / "p01-broken.plan")]) == 1
    out = capsys.readouterr().out
    assert "step 2" in out
    assert "(not (broken t1))" in out
    assert main(["validate", domain, problem, str(tmp_path / "none.plan"), "--json"]) == 2
    err = capsys.readouterr().err
    assert "none.plan: no such file" in err
    assert "Traceback" not in err
    bad = tmp_path / "bad.plan"
    bad.write_text("(service t1 central)\nservice t1\n")
    assert main(["validate", domain, problem, str(bad)]) == 2
    assert f"{bad}:2: " in capsys.readouterr().err
    broken = tmp_path / "domain.pddl"
    broken.write_text((DEPOT / "domain.pddl").read_text().replace("(:action fly", "(:action fly ("))
    assert main(["validate", str(broken), problem, str(DEPOT / "p01.plan")]) == 2
    err = capsys.readouterr().err
    assert f"{broken}:" in err
    assert err.count("\n") == 1


def test_cli_json(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["validate", str(LIGHTS / "domain.pddl"), str(LIGHTS / "p01.pddl"),
                 str(LIGHTS / "invalid" / "p01-swapped.plan"), "--json"])
    assert code == 1
    data = json.loads(capsys.readouterr().out)
    assert data["valid"] is False
    assert data["failure"]["number"] == 1
    assert data["failure"]["false_conditions"][0]["condition"] == "(here kitchen)"


def test_domain_name_mismatch_is_a_warning_not_an_error() -> None:
    domain = load_domain(DEPOT / "domain.pddl")
    text = (DEPOT / "p01.pddl").read_text().replace("(:domain depot-typed)", "(:domain other)")
    from artiplan.pddl.parser import parse_problem

    problem = parse_problem(text, "p01.pddl", domain)
    report = validate(domain, problem, parse_plan((DEPOT / "p01.plan").read_text()))
    assert report.valid
    assert report.warnings == ("problem names domain 'other' but the domain is 'depot-typed'",)
    assert report.to_text().startswith("warning: ")
