"""A backstop for the CPU limit of a planner that runs in this process (``builtin``).

The planner checks its own clock in every phase that loops (grounding, landmarks, search),
but a heuristic's set-up on a huge task is one long computation. Under this guard the
process gets ``SIGXCPU`` one second past the planner's budget (or at the soft
``RLIMIT_CPU`` a sandbox set, if that comes first), which raises :class:`CpuLimitReached`
where the planner happens to be; the command reports a timeout as the planner would. Only
the command layer changes process state, and it restores the limit and the handler after.
"""

from __future__ import annotations

import math
import resource
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType


class CpuLimitReached(Exception):
    """The process used up its CPU seconds (``SIGXCPU``)."""


def _raise(_signum: int, _frame: FrameType | None) -> None:
    raise CpuLimitReached


@contextmanager
def cpu_guard(seconds: float | None, grace: float = 1.0) -> Iterator[None]:
    """Within the block, ``SIGXCPU`` after ``seconds`` + ``grace`` more CPU seconds raises
    :class:`CpuLimitReached`; without ``seconds``, or off the main thread, nothing changes."""
    if seconds is None or threading.current_thread() is not threading.main_thread():
        yield
        return
    soft, hard = resource.getrlimit(resource.RLIMIT_CPU)
    wanted = math.ceil(time.process_time() + seconds + grace)
    if hard != resource.RLIM_INFINITY:
        wanted = min(wanted, hard)
    limit = wanted if soft == resource.RLIM_INFINITY else min(soft, wanted)
    previous = signal.signal(signal.SIGXCPU, _raise)
    fired = False
    try:
        resource.setrlimit(resource.RLIMIT_CPU, (limit, hard))
        yield
    except CpuLimitReached:
        fired = True
        raise
    finally:
        resource.setrlimit(resource.RLIMIT_CPU, (soft, hard))
        # Past a sandbox's soft limit the kernel repeats SIGXCPU every CPU second, and
        # freeing a huge task alone can take that long: ignore it while the command
        # reports (the hard limit still ends the process).
        signal.signal(signal.SIGXCPU, signal.SIG_IGN if fired else previous)


#: CPU seconds an in-process planner stops before a sandbox's soft ``RLIMIT_CPU``: ending on
#: its own clock, it reports its counters; the kernel's ``SIGXCPU`` at the same second (the
#: bench sets both to the cutoff) would win most races and leave only the backstop's report.
SANDBOX_MARGIN = 0.5


def planner_budget(seconds: float) -> float:
    """``seconds`` of CPU, cut to end ``SANDBOX_MARGIN`` before a soft ``RLIMIT_CPU`` that
    comes sooner (the limit counts this process's CPU from its start)."""
    soft, _hard = resource.getrlimit(resource.RLIMIT_CPU)
    if soft == resource.RLIM_INFINITY:
        return seconds
    before_sandbox = soft - time.process_time() - SANDBOX_MARGIN
    return max(min(seconds, before_sandbox), 0.001)
