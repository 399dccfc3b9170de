"""Resource usage of this process: peak memory and CPU seconds, with or without its children.

One place for ``getrusage``, below every layer that reports what a run cost (search, the
planners, the benchmarks). ``children`` counts only children that were waited for.
"""

from __future__ import annotations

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
