"""Crash safety: a sweep killed with SIGKILL midway resumes without losing or repeating runs."""

from __future__ import annotations

import contextlib
import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from artiplan.bench.journal import COLUMNS

pytestmark = [pytest.mark.integration, pytest.mark.slow]

REPO = Path(__file__).resolve().parents[2]
SELECTION = ["--experiments", "E1", "--joints", "3,4,5,6", "--seeds", "2",
             "--planners", "fd-lama-first,exact", "--timeout", "20", "--jobs", "2"]


def _command(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "artiplan.cli.main", "bench", "paper", "-o", str(out),
            *SELECTION, *extra]


def _data_lines(path: Path) -> int:
    return max(0, path.read_text(encoding="utf-8").count("\n") - 1) if path.exists() else 0


def test_kill_midway_then_resume_gives_the_complete_set_once(tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    results = out / "results.csv"
    process = subprocess.Popen(_command(out), cwd=REPO, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while _data_lines(results) < 3 and time.monotonic() < deadline:
            assert process.poll() is None, "the sweep ended before it could be killed"
            time.sleep(0.05)
        assert _data_lines(results) >= 3
    finally:
        process.send_signal(signal.SIGKILL)  # kill -9 of the sweep itself, as a user would
        process.wait()
    killed_at = _data_lines(results)
    time.sleep(0.5)
    assert _data_lines(results) == killed_at, "runs of a killed sweep were still journaled"
    with contextlib.suppress(ProcessLookupError):  # stragglers of the session, if any
        os.killpg(process.pid, signal.SIGKILL)
    assert killed_at < 16, "the sweep finished before the kill: make it longer"
    completed = subprocess.run(_command(out, "--resume"), cwd=REPO, capture_output=True,
                               text=True, timeout=300, check=False)
    assert completed.returncode == 0, completed.stderr[-2000:]
    with open(results, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    keys = [tuple(r[c] for c in COLUMNS[:7]) for r in rows]
    assert len(keys) == len(set(keys)), "a resumed run was repeated"
    expected = {("E1", "basic", "exact", str(j), "90", str(s), p)
                for j in (3, 4, 5, 6) for s in (1, 2) for p in ("fd-lama-first", "exact")}
    assert set(keys) == expected
    assert all(r["status"] == "solved" and r["valid"] == "true" for r in rows)
    # The resumed sweep ran only what was missing.
    assert completed.stderr.count("\n") > 0 and f"/{16 - killed_at} " in completed.stderr
