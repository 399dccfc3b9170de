"""The built-in planner: parse → normalize → ground → search → validate, in pure Python.

``BuiltinPlanner(search=NAME)`` picks an engine from
:data:`artiplan.search.registry.SEARCHES` (each with its default heuristic, overridable with
``heuristic=`` from :data:`artiplan.search.heuristics.HEURISTICS`). Every plan is checked by
the validator before it is returned; a plan the validator rejects is a bug and raises
InternalError.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import (
    ArtiplanError,
    InputError,
    InternalError,
    UnsolvableError,
    UnsupportedError,
)
from artiplan.plan import Plan, PlanStep
from artiplan.search.common import (
    Clock,
    Progress,
    SearchLimits,
    SearchStatus,
    no_progress,
    peak_memory_mb,
)
from artiplan.search.heuristics import HEURISTICS
from artiplan.search.registry import SEARCHES
from artiplan.usage import physical_memory_mb

if TYPE_CHECKING:
    from artiplan.pddl.syntax import Domain, Problem

#: Without a memory limit of its own a run stops at this share of the physical memory, so
#: that a huge task ends as a memout instead of swapping the machine.
DEFAULT_MEMORY_SHARE = 0.5
#: What a registered engine's outcome means for the planner. NO_PLAN_BELOW_BOUND is missing
#: on purpose: only the bounded phases inside an engine return it.
_STATUS = {
    SearchStatus.SOLVED: Status.SOLVED,
    SearchStatus.UNSOLVABLE: Status.UNSOLVABLE,
    SearchStatus.TIMEOUT: Status.TIMEOUT,
    SearchStatus.MEMOUT: Status.MEMOUT,
}


class BuiltinPlanner:
    """Pure-Python planner implementing the :class:`~artiplan.engines.protocol.Planner` protocol."""

    def __init__(
        self,
        search: str = "default",
        heuristic: str | None = None,
        progress: Progress | None = None,
    ) -> None:
        if search not in SEARCHES:
            known = ", ".join(SEARCHES)
            raise InputError(f"unknown search {search!r} for the builtin planner (known: {known})")
        self.search = search
        self.heuristic = heuristic or SEARCHES[search].heuristic
        if self.heuristic not in HEURISTICS:
            known = ", ".join(HEURISTICS)
            raise InputError(f"unknown heuristic {self.heuristic!r} (known: {known})")
        self.progress = progress or no_progress

    @property
    def name(self) -> str:
        """``builtin`` or ``builtin-<search>``."""
        return "builtin" if self.search == "default" else f"builtin-{self.search}"

    def availability(self) -> Availability:
        """Always usable: pure Python."""
        return Availability(True, "pure Python, always available")

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Plan within ``limits``; failures become a status, an invalid plan raises."""
        from artiplan.pddl.parser import load_domain, load_problem

        started = time.perf_counter()
        cpu_started = time.process_time()
        try:
            parsed_domain = load_domain(domain)
            parsed_problem = load_problem(problem, parsed_domain)
        except ArtiplanError as exc:
            status = Status.UNSUPPORTED if isinstance(exc, UnsupportedError) else Status.ERROR
            return self._result(status, started, cpu_started, message=str(exc))
        return self._plan(parsed_domain, parsed_problem, limits, started, cpu_started)

    def _plan(
        self, domain: Domain, problem: Problem, limits: Limits, started: float, cpu_started: float
    ) -> PlanResult:
        """Ground, search and validate a parsed task (the contract of :meth:`solve`)."""
        from artiplan.grounding.ground import ground
        from artiplan.grounding.reachability import GroundingTimeout
        from artiplan.search.costs import adapt_costs

        search_limits = search_limits_for(limits, started, cpu_started)
        stats: dict[str, float | int | str] = {"search": self.search, "heuristic": self.heuristic}
        try:
            deadline = None if search_limits.seconds is None else (
                search_limits.start + search_limits.seconds)
            task = ground(domain, problem, deadline, search_limits.clock.now,
                          search_limits.memory_mb)
            stats.update(task.stats)
            left = search_limits.remaining()
            if left is not None and left <= 0:
                raise GroundingTimeout  # done, but too late to build heuristics
            spec = SEARCHES[self.search]
            heuristic = HEURISTICS[self.heuristic](adapt_costs(task, spec.costs))
            result = spec.engine(task, heuristic, search_limits, self.progress)
        except UnsolvableError as exc:
            return self._result(
                Status.UNSOLVABLE, started, cpu_started, message=str(exc), stats=stats
            )
        except GroundingTimeout:
            return self._result(
                Status.TIMEOUT, started, cpu_started, message="time limit reached while grounding",
                stats=stats,
            )
        except MemoryError:
            return self._result(
                Status.MEMOUT, started, cpu_started, message="out of memory", stats=stats
            )
        stats.update(
            expansions=result.expansions,
            evaluations=result.evaluations,
            generated=result.generated,
            **result.stats,
        )
        status = _STATUS.get(result.status)
        if status is None:
            raise InternalError(f"search {self.search} ended with {result.status.value!r}")
        if status is not Status.SOLVED or result.plan is None:
            message = {
                Status.UNSOLVABLE: "search space exhausted: the task has no plan",
                Status.TIMEOUT: "time limit reached",
                Status.MEMOUT: "memory limit reached",
            }.get(status, "")
            return self._result(status, started, cpu_started, message=message, stats=stats)
        plan = Plan(tuple(PlanStep(op.name, op.args) for op in result.plan if op.visible))
        _check(domain, problem, plan)
        stats["plan_length"] = len(plan)
        return self._result(
            Status.SOLVED, started, cpu_started, stats=stats, plan=plan, optimal=result.optimal
        )

    def _result(
        self,
        status: Status,
        started: float,
        cpu_started: float,
        *,
        message: str = "",
        stats: Mapping[str, float | int | str] | None = None,
        plan: Plan | None = None,
        optimal: bool = False,
    ) -> PlanResult:
        return PlanResult(
            status=status,
            planner=self.name,
            plan=plan,
            cpu_seconds=time.process_time() - cpu_started,
            wall_seconds=time.perf_counter() - started,
            peak_memory_mb=peak_memory_mb(),
            message=message,
            stats=dict(stats or {}),
            optimal=optimal,
        )


def search_limits_for(limits: Limits, started: float, cpu_started: float) -> SearchLimits:
    """The search's limits for a run's: CPU seconds when a CPU limit is given (the default,
    as Fast Downward counts), with the wall limit, if any, on top; else wall seconds."""
    memory = limits.memory_mb if limits.memory_mb is not None else default_memory_mb()
    if limits.cpu_seconds is not None:
        return SearchLimits(limits.cpu_seconds, memory, cpu_started, Clock.CPU,
                            limits.wall_seconds, started)
    return SearchLimits(limits.wall_seconds, memory, started, Clock.WALL)


def default_memory_mb() -> float | None:
    """The memory limit of a run that names none: :data:`DEFAULT_MEMORY_SHARE` of the
    machine's physical memory (None where the system does not say)."""
    physical = physical_memory_mb()
    return None if physical is None else DEFAULT_MEMORY_SHARE * physical


def _check(domain: Domain, problem: Problem, plan: Plan) -> None:
    """Validate ``plan`` with the project's validator; a rejected plan is a bug."""
    from artiplan.validate import validate

    report = validate(domain, problem, plan)
    if not report.valid:
        raise InternalError(
            "the builtin planner produced a plan the validator rejects:\n" + report.to_text()
        )
