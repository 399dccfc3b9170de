"""Run a list of tasks through the runner into a journal, skipping what is already done."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from artiplan.bench.experiments import instance_name, optimum_key, tasks_for
from artiplan.bench.journal import COLUMNS, Journal, done_keys
from artiplan.bench.progress import Progress
from artiplan.bench.runner import execute
from artiplan.bench.spec import RunKey, Task
from artiplan.bench.stats import is_solved

Row = dict[str, str]


def sweep(
    tasks: Sequence[Task],
    path: Path,
    *,
    resume: bool,
    jobs: int,
    dask_address: str | None,
    stream: TextIO,
    label: str,
    columns: Sequence[str] = COLUMNS,
    retry_errors: bool = False,
) -> list[Row]:
    """Run every task whose key is not yet in ``path``; return all rows of the journal.

    Each finished run is appended and fsynced at once. Keys already journaled are skipped,
    so a resumed sweep never duplicates a run; ``retry_errors`` also re-runs those that
    ended in ``error`` (a crash, a broken binary), replacing their rows.
    """
    with Journal(path, columns) as journal:
        rows = journal.open(resume=resume,
                            drop=(lambda row: row["status"] == "error") if retry_errors else None)
        done = done_keys(rows)
        todo = [task for task in tasks if task.key not in done]
        progress = Progress(len(todo), stream, label)
        for row in execute(todo, jobs, dask_address):
            journal.append(row)
            rows.append(row)
            progress.advance(is_solved(row))
    return rows


def sweep_with_optima(
    keys: Sequence[RunKey],
    texts: dict[str, tuple[str, str]],
    output: Path,
    timeout: float,
    **common: Any,
) -> list[Row]:
    """Phase 1: one exact run per instance into ``optima.csv``; phase 2: every run of ``keys``
    into ``results.csv``, with the optimum column filled in from phase 1."""
    from artiplan.engines.registry import planner_names

    optimum_keys = list(dict.fromkeys(optimum_key(k) for k in keys))
    if "exact" not in planner_names():  # no exact solver here: the optimum column stays empty
        optimum_keys = []
    optimum_rows = sweep(tasks_for(optimum_keys, texts, timeout), output / "optima.csv",
                         label="optima", **common)
    optima = {instance_name(RunKey.from_row(row)): int(row["length"])
              for row in optimum_rows if row["status"] == "solved" and row["length"]}
    return sweep(tasks_for(keys, texts, timeout, optima), output / "results.csv",
                 label="runs", **common)
