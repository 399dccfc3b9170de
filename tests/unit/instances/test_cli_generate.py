"""``artiplan generate``: what it writes, and bad input (one line, non-zero, no files)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main


def _files(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def test_generates_one_task(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "task"
    code = main(
        ["generate", "conditional", "--joints", "4", "--step", "45", "--seed", "3", "-o", str(out)]
    )
    assert code == 0
    assert _files(out) == ["domain.pddl", "instance.json", "problem.pddl"]
    document = json.loads((out / "instance.json").read_text())
    assert (document["model"], document["variant"], document["seed"]) == ("conditional", "exact", 3)
    assert "conditional-exact-j04-s045-seed3" in capsys.readouterr().out


def test_from_instance_with_another_variant(tmp_path: Path) -> None:
    assert (
        main(["generate", "basic", "--joints", "2", "--step", "90", "-o", str(tmp_path / "a")]) == 0
    )
    assert (
        main(
            [
                "generate",
                "--from",
                str(tmp_path / "a" / "instance.json"),
                "--variant",
                "paper",
                "-o",
                str(tmp_path / "b"),
            ]
        )
        == 0
    )
    document = json.loads((tmp_path / "b" / "instance.json").read_text())
    assert document["variant"] == "paper"
    assert document["name"] == "basic-paper-j02-s090-seed1"
    assert "model=basic variant=paper" in (tmp_path / "b" / "domain.pddl").read_text()


def test_suite_writes_named_subdirectories(tmp_path: Path) -> None:
    assert (
        main(["generate", "--suite", "paper", "--variant", "paper", "-o", str(tmp_path / "s")]) == 0
    )
    names = sorted(p.name for p in (tmp_path / "s").iterdir())
    assert len(names) == 156
    assert "conditional-paper-j05-s090-seed1" in names
    assert "basic-paper-j20-s030-seed3" in names


def _bad_input_cases(tmp_path: Path) -> list[list[str]]:
    (tmp_path / "afile").write_text("x")
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "artiplan-instance",\n "version": 1\n "name": "x"}')
    out = str(tmp_path / "out")
    return [
        ["generate", "basic", "--joints", "3", "--step", "7", "-o", out],
        ["generate", "basic", "--joints", "0", "--step", "90", "-o", out],
        ["generate", "tentacle", "--joints", "3", "--step", "90", "-o", out],
        [
            "generate",
            "basic",
            "--joints",
            "3",
            "--step",
            "90",
            "-o",
            str(tmp_path / "afile" / "out"),
        ],
        ["generate", "basic", "--joints", "3", "--step", "90", "-o", str(tmp_path / "afile")],
        ["generate", "--from", str(broken), "-o", out],
        ["generate", "basic", "--joints", "x", "--step", "90", "-o", out],
        ["generate", "--suite", "huge", "-o", out],
        ["generate", "basic", "--suite", "paper", "-o", out],
        ["generate", "--suite", "paper", "--seed", "4", "-o", out],
    ]


@pytest.mark.parametrize("case", range(10))
def test_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str], case: int) -> None:
    argv = _bad_input_cases(tmp_path)[case]
    before = _files(tmp_path)
    code = main(argv)
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("artiplan: error: ")
    assert "Traceback" not in captured.err
    assert _files(tmp_path) == before  # no files written, not even temporary ones


def test_malformed_instance_error_names_file_and_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = _bad_input_cases(tmp_path)[5]
    assert main(argv) == 2
    assert f"{tmp_path / 'broken.json'}:3: malformed JSON" in capsys.readouterr().err
