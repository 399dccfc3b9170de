"""artiplan.usage: this process's peak memory and CPU seconds, children optional."""

from __future__ import annotations

import subprocess
import sys

from artiplan.usage import cpu_seconds, peak_memory_mb


def test_children_add_their_cpu_and_memory_once_waited_for() -> None:
    before = cpu_seconds(children=True) - cpu_seconds()
    subprocess.run([sys.executable, "-c", "sum(range(3_000_000))"], check=True)
    after = cpu_seconds(children=True) - cpu_seconds()
    assert after > before
    assert peak_memory_mb(children=True) >= peak_memory_mb() > 1.0
