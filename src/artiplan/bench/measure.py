"""How the benchmarks measure: a planner run as a whole process, a function as medians.

Every planner run is timed one way, as a whole process under the engines' sandbox
(docs/reference/planners.md, "How a run is done"): an external planner is its own process already,
and a planner that is Python code in this interpreter (``builtin``, ``exact``) runs as the
``artiplan solve`` a user runs (:mod:`artiplan.bench.solve_process`). So a comparison with
an external planner charges both sides start-up, imports and parsing. Functions (the DP,
the validator, the parser) are timed in this process by :func:`median_times`; the reports
say "in-process" for those.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from artiplan.engines.external import ExternalPlanner
from artiplan.engines.protocol import Limits, Planner, PlanResult
from artiplan.usage import cpu_seconds


def runs_in_this_interpreter(planner: Planner) -> bool:
    """True for a planner that is Python code here (``builtin``, ``exact``): every other one
    is an :class:`~artiplan.engines.external.ExternalPlanner`, which runs its own process."""
    return not isinstance(planner, ExternalPlanner)


def solve_whole_process(
    name: str, domain: Path, problem: Path, limits: Limits, options: Mapping[str, str]
) -> PlanResult:
    """Run registry planner ``name`` as its own process; its figures are the whole process's."""
    from artiplan.bench.solve_process import solve_in_own_process
    from artiplan.engines.registry import create

    planner = create(name, **options)
    if runs_in_this_interpreter(planner):
        return solve_in_own_process(name, domain, problem, limits, options)
    return planner.solve(domain, problem, limits)


@dataclass(frozen=True, slots=True)
class Medians:
    """Median wall and CPU seconds of repeated calls."""

    wall: float
    cpu: float


def median_times(function: Callable[[], object], repeats: int, *, children: bool = False
                 ) -> Medians:
    """Medians of ``repeats`` timed calls, in this process (CPU is fairer on a busy machine).

    With ``children``, CPU includes the child processes the call waited for (e.g. VAL).
    """
    walls, cpus = [], []
    for _ in range(max(1, repeats)):
        wall, cpu = time.perf_counter(), cpu_seconds(children=children)
        function()
        cpus.append(cpu_seconds(children=children) - cpu)
        walls.append(time.perf_counter() - wall)
    return Medians(statistics.median(walls), statistics.median(cpus))
