"""Found while hardening (issue 11): an input that never ends (``/dev/zero``) was read into
memory until the machine ran out, and a problem given through a pipe (``<(…)``) was read
twice by ``solve`` (checked, then planned) and so seemed empty. Now inputs are read up to
``MAX_INPUT_BYTES`` (one line, exit 2, beyond it), and a pipe is read once."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import pytest

from artiplan import fileio
from artiplan.cli.main import main
from artiplan.formulations import Model
from artiplan.instances import generate_instance, write_instance_files


def _fifo_with(path: Path, data: bytes) -> threading.Thread:
    os.mkfifo(path)

    def feed() -> None:
        with path.open("wb") as handle:
            handle.write(data)

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    return writer


@pytest.fixture
def task(tmp_path: Path) -> Path:
    return write_instance_files(generate_instance(Model.CONDITIONAL, 3, 90, 1), tmp_path / "t")


def test_an_input_beyond_the_limit_is_refused(task: Path, monkeypatch: pytest.MonkeyPatch,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(fileio, "MAX_INPUT_BYTES", 1000)
    big = task / "big.pddl"
    big.write_text(";" * 2000)
    assert main(["validate", str(big), str(task / "problem.pddl"), str(big)]) == 2
    assert capsys.readouterr().err.strip() == (
        f"artiplan: error: {big}: refused: holds 2,000 bytes; an input file may hold at most "
        "1,000 bytes")


def test_an_endless_pipe_is_read_up_to_the_limit(task: Path, monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(fileio, "MAX_INPUT_BYTES", 1000)
    pipe = task / "endless"
    writer = _fifo_with(pipe, b"\0" * 5000)
    assert main(["solve", str(pipe), str(task / "problem.pddl"), "--quiet"]) == 2
    assert "refused: holds more; an input file may hold at most 1,000 bytes" in (
        capsys.readouterr().err)
    writer.join(timeout=1)  # the writer may block on the unread rest: it is a daemon


def test_a_problem_through_a_pipe_is_read_once(task: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    pipe = task / "problem-pipe"
    writer = _fifo_with(pipe, (task / "problem.pddl").read_bytes())
    assert main(["solve", str(task / "domain.pddl"), str(pipe), "--quiet"]) == 0
    writer.join(timeout=10)
    assert "; cost = " in capsys.readouterr().out
