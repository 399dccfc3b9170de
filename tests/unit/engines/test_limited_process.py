"""The limited runner: real processes, real limits, real kills."""

from __future__ import annotations

import os
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from artiplan.engines.process import limit_status, run_limited
from artiplan.engines.protocol import Limits, Status

BUSY = "import time\nend = time.process_time() + {seconds}\nwhile time.process_time() < end: pass\n"


def _alive(pids: list[int]) -> list[int]:
    """The pids that still name a running (non-zombie) process."""
    alive = []
    for pid in pids:
        try:
            if psutil.Process(pid).status() != psutil.STATUS_ZOMBIE:
                alive.append(pid)
        except psutil.NoSuchProcess:
            continue
    return alive


def _read_pids(path: Path) -> list[int]:
    return [int(word) for word in path.read_text().split()]


def test_cpu_bound_run_measures_cpu_from_rusage(tmp_path: Path) -> None:
    log = tmp_path / "run.log"
    outcome = run_limited(
        [sys.executable, "-c", BUSY.format(seconds=0.4)],
        cwd=tmp_path,
        log_path=log,
        limits=Limits(cpu_seconds=30),
    )
    assert outcome.returncode == 0
    assert 0.35 <= outcome.cpu_seconds <= outcome.wall_seconds * (os.cpu_count() or 1) + 0.05
    assert outcome.peak_memory_mb > 1.0
    first_line = log.read_text().splitlines()[0]
    assert first_line.startswith("$ ") and sys.executable in first_line
    assert limit_status(outcome, Limits()) is None


def test_grandchild_cpu_rolls_up_when_waited_for(tmp_path: Path) -> None:
    # The shell waits for its python child, so the child's CPU is in the shell's rusage.
    script = f"{sys.executable} -c '{BUSY.format(seconds=0.3)}'"
    outcome = run_limited(
        ["sh", "-c", script], cwd=tmp_path, log_path=tmp_path / "l.log", limits=Limits()
    )
    assert outcome.returncode == 0
    assert outcome.cpu_seconds >= 0.25


def test_parallel_runs_each_get_their_own_cpu(tmp_path: Path) -> None:
    results: dict[str, float] = {}

    def run(name: str, code: str) -> None:
        outcome = run_limited(
            [sys.executable, "-c", code],
            cwd=tmp_path,
            log_path=tmp_path / f"{name}.log",
            limits=Limits(),
        )
        results[name] = outcome.cpu_seconds

    threads = [
        threading.Thread(target=run, args=("busy", BUSY.format(seconds=0.5))),
        threading.Thread(target=run, args=("idle", "import time; time.sleep(0.5)")),
    ]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert results["busy"] >= 0.45
    assert results["idle"] < 0.25


def test_wall_timeout_kills_the_whole_group(tmp_path: Path) -> None:
    pid_file = tmp_path / "pids"
    # A sleeping grandchild, a busy child, and one that escapes the group with setsid.
    script = (
        f"sleep 60 & echo $! >> {pid_file}; "
        f"setsid sleep 60 & echo $! >> {pid_file}; "
        f"{sys.executable} -c 'while True: pass' & echo $! >> {pid_file}; wait"
    )
    outcome = run_limited(
        ["bash", "-c", script],
        cwd=tmp_path,
        log_path=tmp_path / "t.log",
        limits=Limits(cpu_seconds=60, wall_seconds=1.0),
    )
    assert outcome.wall_timeout
    assert limit_status(outcome, Limits(cpu_seconds=60, wall_seconds=1.0)) is Status.TIMEOUT
    assert 1.0 <= outcome.wall_seconds < 5.0
    pids = _read_pids(pid_file)
    assert len(pids) == 3
    deadline = time.monotonic() + 2.0
    while _alive(pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _alive(pids) == []


def test_leftovers_of_a_finished_command_are_killed(tmp_path: Path) -> None:
    pid_file = tmp_path / "pids"
    outcome = run_limited(
        ["bash", "-c", f"(sleep 60 & echo $! > {pid_file}); sleep 0.3"],
        cwd=tmp_path,
        log_path=tmp_path / "o.log",
        limits=Limits(),
    )
    assert outcome.returncode == 0
    pids = _read_pids(pid_file)
    deadline = time.monotonic() + 2.0
    while _alive(pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _alive(pids) == []


def test_cpu_limit_is_a_timeout(tmp_path: Path) -> None:
    limits = Limits(cpu_seconds=1)
    outcome = run_limited(
        [sys.executable, "-c", "while True: pass"],
        cwd=tmp_path,
        log_path=tmp_path / "c.log",
        limits=limits,
    )
    assert limit_status(outcome, limits) is Status.TIMEOUT
    # The kernel enforces RLIMIT_CPU at its tick, and rusage under load has read 0.88 s:
    # the run must have spent most of its second, not have been stopped at once.
    assert outcome.cpu_seconds >= 0.6


def test_memory_limit_is_a_memout(tmp_path: Path) -> None:
    limits = Limits(cpu_seconds=10, memory_mb=200)
    outcome = run_limited(
        [sys.executable, "-c", "x = bytearray(400 * 1024 * 1024)"],
        cwd=tmp_path,
        log_path=tmp_path / "m.log",
        limits=limits,
    )
    assert outcome.returncode != 0
    assert limit_status(outcome, limits) is Status.MEMOUT


def test_missing_program_raises_oserror(tmp_path: Path) -> None:
    with pytest.raises(OSError):
        run_limited(
            [str(tmp_path / "no-such-planner")],
            cwd=tmp_path,
            log_path=tmp_path / "x.log",
            limits=Limits(),
        )
