"""Execute many tasks: locally, one child process per run, or on a Dask cluster.

Locally each run gets its own forked child (its own GIL, its own process group), at most
``jobs`` at a time; a child that crashes or outlives a hard wall deadline becomes an
``error``/``timeout`` record instead of stalling or breaking the sweep. Records are yielded
as runs finish so the caller can journal each one at once.
"""

from __future__ import annotations

import contextlib
import ctypes
import importlib
import multiprocessing
import os
import signal
import time
from collections import deque
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any

from artiplan.bench.records import RunRecord, failed_record
from artiplan.bench.spec import Task
from artiplan.bench.worker import run_task
from artiplan.engines.protocol import Status


def hard_deadline(task: Task) -> float:
    """Wall seconds after which the runner kills a run the planner failed to stop."""
    return task.cpu_seconds * 8.0 + 60.0


def _die_with_parent() -> None:
    """Ask Linux to SIGKILL this child when the runner dies (kill -9 of a sweep)."""
    with contextlib.suppress(OSError, AttributeError):
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def _child(connection: Connection, task: Task) -> None:
    os.setpgrp()  # so that a hard kill also reaches the planner's own subprocesses
    _die_with_parent()
    try:
        record = run_task(task)
    except BaseException as exc:  # report, never hang the parent
        record = failed_record(task, Status.ERROR, f"worker crashed: {type(exc).__name__}: {exc}")
    connection.send(record)
    connection.close()


@dataclass
class _Running:
    process: multiprocessing.process.BaseProcess
    task: Task
    started: float


def _kill_group(process: multiprocessing.process.BaseProcess) -> None:
    if process.pid is not None:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(process.pid, signal.SIGKILL)
    process.join()


def run_local(tasks: Sequence[Task], jobs: int) -> Iterator[RunRecord]:
    """Run ``tasks`` on this machine, ``jobs`` at a time; yield records as runs finish."""
    context = multiprocessing.get_context("fork")
    with contextlib.suppress(ImportError):  # import once here so each forked run starts warm
        importlib.import_module("artiplan.validate")
    pending = deque(tasks)
    running: dict[Connection, _Running] = {}
    try:
        while pending or running:
            while pending and len(running) < max(1, jobs):
                task = pending.popleft()
                receiver, sender = context.Pipe(duplex=False)
                process = context.Process(target=_child, args=(sender, task), daemon=True)
                process.start()
                sender.close()
                running[receiver] = _Running(process, task, time.monotonic())
            for ready in wait(list(running), timeout=1.0):
                assert isinstance(ready, Connection)
                entry = running.pop(ready)
                try:
                    record: RunRecord = ready.recv()
                except (EOFError, OSError):
                    entry.process.join()
                    record = failed_record(entry.task, Status.ERROR,
                                     f"worker died (exit code {entry.process.exitcode})")
                ready.close()
                _kill_group(entry.process)
                yield record
            now = time.monotonic()
            for connection, entry in list(running.items()):
                if now - entry.started > hard_deadline(entry.task):
                    del running[connection]
                    _kill_group(entry.process)
                    connection.close()
                    yield failed_record(entry.task, Status.TIMEOUT, "killed by the runner at the "
                                     "hard wall deadline", cpu=entry.task.cpu_seconds)
    finally:
        for entry in running.values():
            _kill_group(entry.process)


def run_dask(tasks: Sequence[Task], address: str) -> Iterator[RunRecord]:
    """Run ``tasks`` on the Dask cluster at ``address``; yield records as runs finish.

    Tasks carry their PDDL text, so workers need the package but no shared file system.
    Give workers one thread each for one planner run per core.
    """
    # Through Any: distributed's annotations are partial and mypy --strict rejects them.
    distributed: Any = importlib.import_module("distributed")

    with distributed.Client(address, set_as_default=False) as client, client.as_current():
        futures = {client.submit(run_task, task, pure=False): task for task in tasks}
        for future in distributed.as_completed(futures):
            task = futures[future]
            try:
                record: RunRecord = future.result()
            except Exception as exc:  # a lost worker is one failed run, not a failed sweep
                record = failed_record(task, Status.ERROR, f"dask: {type(exc).__name__}: {exc}")
            yield record


def check_dask(address: str, timeout: float = 10.0) -> None:
    """Fail early, before any output is written, if no Dask scheduler answers at ``address``."""
    from artiplan.errors import InputError

    try:
        distributed: Any = importlib.import_module("distributed")
    except ImportError:
        raise InputError("--dask needs the dask extra (pip install 'artiplan[dask]')") from None
    try:
        with distributed.Client(address, timeout=timeout, set_as_default=False):
            pass
    except (OSError, ValueError) as exc:
        raise InputError(f"no Dask scheduler at {address}: {exc}") from None


def execute(
    tasks: Sequence[Task], jobs: int, dask_address: str | None = None
) -> Iterator[RunRecord]:
    """Run ``tasks`` locally or, given an address, on Dask."""
    if not tasks:
        return iter(())
    if dask_address:
        return run_dask(tasks, dask_address)
    return run_local(tasks, jobs)
