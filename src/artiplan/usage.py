"""Resource usage of this process: peak memory and CPU seconds, with or without its children.

One place for ``getrusage``, below every layer that reports what a run cost (search, the
planners, the benchmarks). ``children`` counts only children that were waited for.
"""

from __future__ import annotations

import os
import resource
import time


def peak_memory_mb(*, children: bool = False) -> float:
    """Peak resident set size of this process (or of it and its children, the larger), in MB."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    if children:
        peak = max(peak, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
    return peak / 1024.0  # KB on Linux


def cpu_seconds(*, children: bool = False) -> float:
    """CPU seconds (user + system) used so far by this process, plus its children if asked."""
    total = time.process_time()
    if children:
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        total += usage.ru_utime + usage.ru_stime
    return total


def current_memory_mb() -> float:
    """Current resident set size of this process, in MB (from /proc; else the peak)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as handle:
            pages = int(handle.read().split()[1])
    except (OSError, ValueError, IndexError):
        return peak_memory_mb()
    return pages * resource.getpagesize() / (1024.0 * 1024.0)


def physical_memory_mb() -> float | None:
    """The machine's physical memory in MB, or None where the system does not say."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") / (1024.0 * 1024.0)
    except (ValueError, OSError, AttributeError):
        return None
