"""Issue 23, item 5: long runs kept honest.

- A ``bench paper`` sweep whose driver is killed with ``kill -9`` and then resumed gives the
  same rows (status, length, validity per run key) as a sweep that was never interrupted.
- SIGTERM (``kill PID``) or Ctrl-C (SIGINT to the whole foreground process group) of a
  command that starts children — ``solve`` with Fast Downward running, ``bench`` with its
  workers and their planners, ``run --trials`` planning with Fast Downward — leaves no
  process behind, and the command exits 143 or 130.
- Every ``--timeout`` option says whether it counts CPU or wall-clock seconds.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from artiplan.bench.journal import COLUMNS
from artiplan.cli.main import build_parser
from artiplan.engines.registry import create

pytestmark = pytest.mark.slow

ARTIPLAN = [sys.executable, "-m", "artiplan.cli.main"]
SWEEP = ["bench", "paper", "--experiments", "E1", "--joints", "3,4", "--seeds", "2",
         "--planners", "builtin,exact", "--timeout", "20", "--jobs", "2"]


def _rows(results: Path) -> dict[tuple[str, ...], tuple[str, str, str]]:
    with open(results, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    table = {tuple(r[c] for c in COLUMNS[:7]): (r["status"], r["length"], r["valid"])
             for r in rows}
    assert len(table) == len(rows), "a run key was journaled twice"
    return table


def _data_lines(path: Path) -> int:
    return max(0, path.read_text(encoding="utf-8").count("\n") - 1) if path.exists() else 0


def test_a_resumed_sweep_has_the_rows_of_an_uninterrupted_one(tmp_path: Path) -> None:
    whole = subprocess.run([*ARTIPLAN, *SWEEP, "-o", str(tmp_path / "whole")], cwd=tmp_path,
                           capture_output=True, text=True, timeout=600, check=False)
    assert whole.returncode == 0, whole.stderr[-2000:]
    out = tmp_path / "killed"
    results = out / "results.csv"
    driver = subprocess.Popen([*ARTIPLAN, *SWEEP, "-o", str(out)], cwd=tmp_path,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while _data_lines(results) < 3 and time.monotonic() < deadline:
            assert driver.poll() is None, "the sweep ended before it could be killed"
            time.sleep(0.02)
    finally:
        driver.send_signal(signal.SIGKILL)
        driver.wait()
        with contextlib.suppress(ProcessLookupError):  # its workers, orphaned by kill -9
            os.killpg(driver.pid, signal.SIGKILL)
    expected = _rows(tmp_path / "whole" / "results.csv")
    assert 3 <= _data_lines(results) < len(expected), "the kill did not land midway"
    resumed = subprocess.run([*ARTIPLAN, *SWEEP, "-o", str(out), "--resume"], cwd=tmp_path,
                             capture_output=True, text=True, timeout=600, check=False)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert _rows(results) == expected
    assert all(status == "solved" for status, _, _ in expected.values())


def _fast_downward() -> None:
    available = create("fd-lama-first").availability()
    if not available.usable:
        pytest.skip(f"Fast Downward is not usable here: {available.reason}")


def _as_in_a_terminal() -> None:
    """SIGINT as a terminal's foreground job has it: a run started in the background of a
    non-interactive shell (as CI may be) inherits SIGINT ignored, and rightly keeps it so."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(argv: list[str], cwd: Path, depth: int) -> tuple[subprocess.Popen[str], set[int]]:
    """Start ``artiplan argv`` in a session of its own; return once it has descendants
    ``depth`` levels down (its children's children for 2), and every descendant seen."""
    process = subprocess.Popen([*ARTIPLAN, *argv], cwd=cwd, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True, start_new_session=True,
                               preexec_fn=_as_in_a_terminal)  # noqa: PLW1509 - one sigaction
    seen: set[int] = set()
    deadline = time.monotonic() + 240
    main = psutil.Process(process.pid)
    while time.monotonic() < deadline:
        assert process.poll() is None, f"{argv[0]} ended before it was signalled"
        with contextlib.suppress(psutil.NoSuchProcess):
            children = main.children()
            seen |= {c.pid for c in main.children(recursive=True)}
            grandchildren = [g for c in children for g in c.children(recursive=True)]
            if children and (depth < 2 or grandchildren):
                time.sleep(0.3)  # let the planner get going, so that the signal lands mid-run
                seen |= {c.pid for c in main.children(recursive=True)}
                return process, seen
        time.sleep(0.02)
    process.kill()
    pytest.fail(f"{argv[0]} started no child within 240 s")


def _left_behind(session: int, seen: set[int]) -> list[str]:
    """Processes still alive (not zombies) of the command's session, or that it started."""
    alive = []
    for proc in psutil.process_iter(["pid", "status", "cmdline"]):
        with contextlib.suppress(psutil.Error, ProcessLookupError):
            if proc.info["status"] == psutil.STATUS_ZOMBIE:
                continue
            if proc.pid in seen or os.getsid(proc.pid) == session:
                alive.append(f"{proc.pid}: {' '.join(proc.info['cmdline'] or [])[:120]}")
    return alive


def _commands(tmp_path: Path) -> dict[str, tuple[list[str], int]]:
    """Command lines that start children for a while, and how deep their children go."""
    task = tmp_path / "task"
    subprocess.run([*ARTIPLAN, "generate", "conditional", "--joints", "20", "--step", "20",
                    "--seed", "1", "-o", str(task)], check=True, capture_output=True)
    return {
        "solve": (["solve", "--planner", "fd-lama-first", "--timeout", "120",
                   str(task / "domain.pddl"), str(task / "problem.pddl")], 1),
        "bench": (["bench", "paper", "--experiments", "E1", "--joints", "12,14,16",
                   "--seeds", "3", "--planners", "fd-lama-first", "--timeout", "60",
                   "--jobs", "2", "-o", str(tmp_path / "sweep")], 2),
        "run --trials": (["run", "--trials", "50", "--planner", "fd-lama-first", "--noise",
                          "0", "-o", str(tmp_path / "trials")], 1),
    }


@pytest.mark.integration
@pytest.mark.parametrize("how", ["SIGTERM", "Ctrl-C"])
@pytest.mark.parametrize("name", ["solve", "bench", "run --trials"])
def test_no_process_outlives_a_signalled_command(name: str, how: str, tmp_path: Path) -> None:
    _fast_downward()
    argv, depth = _commands(tmp_path)[name]
    process, seen = _start(argv, tmp_path, depth)
    try:
        if how == "SIGTERM":
            process.send_signal(signal.SIGTERM)  # `kill PID`: the main process alone
        else:
            os.killpg(process.pid, signal.SIGINT)  # a terminal's Ctrl-C: the whole group
        _, err = process.communicate(timeout=60)
        assert process.returncode == (143 if how == "SIGTERM" else 130), err[-2000:]
        assert "Traceback" not in err, err[-2000:]
        deadline = time.monotonic() + 10
        while _left_behind(process.pid, seen) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not _left_behind(process.pid, seen), f"{name} left processes behind"
        assert not list(tmp_path.glob("**/.*stage*")), "a staged output was left"
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        for pid in seen:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)


def _timeouts(parser: argparse.ArgumentParser, title: str) -> list[tuple[str, str, str]]:
    found = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                found.extend(_timeouts(sub, f"{title} {name}"))
        for flag in action.option_strings:
            if "timeout" in flag:
                found.append((title, flag, action.help or ""))
    return found


def test_every_timeout_says_cpu_or_wall_time() -> None:
    found = _timeouts(build_parser(), "artiplan")
    assert {title for title, _, _ in found} >= {"artiplan solve", "artiplan bench paper",
                                               "artiplan fuzz"}
    vague = [f"{title} {flag}: {text!r}" for title, flag, text in found
             if "CPU" not in text and "wall" not in text]
    assert not vague, "a --timeout that does not say CPU or wall:\n" + "\n".join(vague)
