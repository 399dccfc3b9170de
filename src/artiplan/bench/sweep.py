"""Run a list of tasks through the runner into a journal, skipping what is already done."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

from artiplan.bench.journal import COLUMNS, Journal, done_keys
from artiplan.bench.progress import Progress
from artiplan.bench.runner import execute
from artiplan.bench.spec import Task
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
) -> list[Row]:
    """Run every task whose key is not yet in ``path``; return all rows of the journal.

    Each finished run is appended and fsynced at once. Keys already journaled are skipped,
    so a resumed sweep never duplicates a run.
    """
    with Journal(path, columns) as journal:
        rows = journal.open(resume=resume)
        done = done_keys(rows)
        todo = [task for task in tasks if task.key not in done]
        progress = Progress(len(todo), stream, label)
        for row in execute(todo, jobs, dask_address):
            journal.append(row)
            rows.append(row)
            progress.advance(is_solved(row))
    return rows
