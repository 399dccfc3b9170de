"""Issue 11, defect 3: ``generate conditional --joints 100000`` used 23 GB until the kernel
killed it (leaving a ``.stage.*`` directory), ``run --joints 100000`` hung silently, a
``MemoryError`` was exit 70 and SIGTERM left stage directories. Now the size is estimated
before anything is made and refused beyond the limit unless ``--force``, ``MemoryError`` is
exit 5 with one line, and SIGTERM cleans up as SIGINT does. Nothing here runs uncapped."""

from __future__ import annotations

import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.formulations import Model, Variant, formulation
from artiplan.instances import generate_instance
from artiplan.instances.size import MAX_PROBLEM_SIZE, task_size
from artiplan.robot.size import MAX_RUN_LINKS

ARTIPLAN = [sys.executable, "-m", "artiplan.cli.main"]


def _one_line(capsys: pytest.CaptureFixture[str]) -> str:
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


def test_a_huge_conditional_task_is_refused_with_its_estimate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "big"
    argv = ["generate", "conditional", "--joints", "100000", "--step", "90", "-o", str(out)]
    assert main(argv) == 2
    line = _one_line(capsys)
    assert "refused: the conditional problem for 100000 joints at 90° would hold about " \
           "10,000,600,010 atoms (300 GB of PDDL" in line
    assert f"the limit is {MAX_PROBLEM_SIZE:,} (--force to go ahead)" in line
    assert list(tmp_path.iterdir()) == []


def test_the_estimate_bounds_the_real_size() -> None:
    for model in Model.planar():
        for variant in Variant:
            for joints, step in ((1, 180), (5, 90), (12, 30)):
                instance = generate_instance(model, joints, step, 1, variant)
                made = formulation(model, variant).problem(instance)
                real = len(made.init) + len(made.objects) + joints
                assert real <= task_size(model, variant, joints, step) <= 2 * real + 8


def test_instance_files_are_guarded_too(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    from artiplan.instances import save_instance

    small = generate_instance(Model.BASIC, 3, 90, 1)
    path = tmp_path / "instance.json"
    save_instance(small, path)
    text = path.read_text().replace('"model": "basic"', '"model": "conditional"')
    path.write_text(text)
    assert main(["solve", str(path), "--quiet"]) == 0  # small: no refusal
    capsys.readouterr()
    huge = generate_instance(Model.CONDITIONAL, 1500, 90, 1)
    save_instance(huge, path)
    assert main(["solve", str(path), "--quiet"]) == 2
    assert "refused: the conditional problem for 1500 joints" in _one_line(capsys)
    assert main(["generate", "--from", str(path), "-o", str(tmp_path / "t")]) == 2
    assert "(--force to go ahead)" in _one_line(capsys)


def test_a_huge_robot_run_is_refused_at_once(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    started = time.monotonic()
    assert main(["run", "--joints", "100000", "-o", str(tmp_path / "run")]) == 2
    assert time.monotonic() - started < 10
    line = _one_line(capsys)
    assert "refused: a robot run with 100000 links checks about 4,999,950,000 link pairs" in line
    assert f"the limit is {MAX_RUN_LINKS} links (--force to go ahead)" in line
    assert list(tmp_path.iterdir()) == []


def test_the_ros_nodes_take_only_the_presets(capsys: pytest.CaptureFixture[str]) -> None:
    # The nodes' object is a preset (the paper's two objects, or the rope): no size to
    # guard, and anything else is a one-line usage error before a process starts.
    assert main(["ros", "up", "--preset", "hundred-links"]) == 2
    known = "(known: three-loose, seven-stiff, rope)"
    assert f"unknown preset 'hundred-links' {known}" in _one_line(capsys)


def _capped(megabytes: int) -> None:
    size = megabytes * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (size, size))


def test_memory_error_is_exit_5_with_one_line_and_no_files(tmp_path: Path) -> None:
    out = tmp_path / "task"
    completed = subprocess.run(
        [*ARTIPLAN, "generate", "conditional", "--joints", "1200", "--step", "90", "-o",
         str(out)],
        capture_output=True, text=True, timeout=300, check=False,
        preexec_fn=lambda: _capped(400),
    )
    assert completed.returncode == 5, completed.stderr
    assert completed.stderr.strip() == (
        "artiplan: error: out of memory (--memory or the machine's limit)")
    assert list(tmp_path.iterdir()) == []


def test_sigterm_during_a_suite_leaves_no_stage(tmp_path: Path) -> None:
    out = tmp_path / "suite"
    process = subprocess.Popen([*ARTIPLAN, "generate", "--suite", "cap", "-o", str(out)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(".suite.stage.*")) and time.monotonic() < deadline:
        assert process.poll() is None, "the suite was written before SIGTERM could be sent"
        time.sleep(0.01)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 143, err
    assert err.strip() == "artiplan: terminated"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv", [["bench", "planners", "--joints", "5000"],
                                  ["bench", "validator", "--joints", "5000"],
                                  ["bench", "paper", "--joints", "5000"]])
def test_benchmarks_refuse_before_writing(argv: list[str], tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    out = ["-o", str(tmp_path / "out")]
    assert main([*argv, *out]) == 2
    assert "(benchmarks stay below it)" in _one_line(capsys)
    assert list(tmp_path.iterdir()) == []
