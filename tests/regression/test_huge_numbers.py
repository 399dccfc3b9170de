"""Found while the fuzz suite ran (issue 11): a cost of 5000 digits, or a superscript digit
(``²``, which ``str.isdigit`` accepts and ``int`` does not), was an internal error (exit
70), and so was an instance file with a 5000-digit number (Python reads at most 4300
digits). Each is now one line, exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.formulations import Model
from artiplan.instances import generate_instance

COURIER = Path(__file__).resolve().parents[1] / "fixtures" / "pddl" / "courier-costs"


@pytest.mark.parametrize(("value", "cause"), [
    ("1" * 5000, "a value has 5000 characters; numbers have at most 18 digits"),
    ("²", "expected a number as a value but found '²'"),
])
def test_odd_cost_numbers_are_one_line(value: str, cause: str, tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    problem = tmp_path / "p01.pddl"
    problem.write_text((COURIER / "p01.pddl").read_text().replace(
        "(= (distance depot mill) 2)", f"(= (distance depot mill) {value})"))
    assert main(["solve", str(COURIER / "domain.pddl"), str(problem), "--quiet"]) == 2
    assert capsys.readouterr().err.strip() == f"artiplan: error: {problem}:12: {cause}"


def test_eighteen_digits_still_read(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    problem = tmp_path / "p01.pddl"
    problem.write_text((COURIER / "p01.pddl").read_text().replace(
        "(= (distance depot mill) 2)", f"(= (distance depot mill) {'9' * 18})"))
    assert main(["solve", str(COURIER / "domain.pddl"), str(problem), "--quiet"]) == 0
    assert "; cost = " in capsys.readouterr().out


def test_a_huge_number_in_an_instance_file_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    document = json.loads(generate_instance(Model.BASIC, 3, 90, 1).to_json())
    path = tmp_path / "instance.json"
    path.write_text(json.dumps(document).replace('"seed": 1', '"seed": ' + "1" * 5000))
    assert main(["solve", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"artiplan: error: {path}: malformed JSON: Exceeds the limit")
    assert len(err.splitlines()) == 1
