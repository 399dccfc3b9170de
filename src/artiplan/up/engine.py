"""artiplan's planners as a unified-planning one-shot planner engine named ``artiplan``.

``ArtiplanEngine`` runs the built-in planner (or any registered one, ``planner=``) on the
PDDL that UP's ``PDDLWriter`` produces, and maps the validated plan back to UP actions.
The supported kind is what artiplan's PDDL fragment really covers: classical, typed,
equality, negative / disjunctive / existential / universal conditions, conditional and
forall effects, non-negative integer action costs (constants or static fluents); no other
numbers, no time and no other metrics.
"""

from __future__ import annotations

from typing import Any

import unified_planning.engines as up_engines
from unified_planning.engines import PlanGenerationResultStatus as UPStatus
from unified_planning.engines.mixins import OneshotPlannerMixin
from unified_planning.model import ProblemKind

from artiplan.engines.protocol import Limits, Status

#: artiplan status -> UP result status.
STATUS = {
    Status.SOLVED: UPStatus.SOLVED_SATISFICING,
    Status.UNSOLVABLE: UPStatus.UNSOLVABLE_PROVEN,
    Status.TIMEOUT: UPStatus.TIMEOUT,
    Status.MEMOUT: UPStatus.MEMOUT,
    Status.UNSUPPORTED: UPStatus.UNSUPPORTED_PROBLEM,
    Status.ERROR: UPStatus.INTERNAL_ERROR,
    Status.INCOMPLETE: UPStatus.UNSOLVABLE_INCOMPLETELY,
}


def artiplan_kind() -> Any:
    """The UP ``ProblemKind`` artiplan's parser, grounder and validator handle."""
    kind = ProblemKind(version=2)
    kind.set_problem_class("ACTION_BASED")
    kind.set_typing("FLAT_TYPING")
    kind.set_typing("HIERARCHICAL_TYPING")
    for condition in (
        "NEGATIVE_CONDITIONS",
        "DISJUNCTIVE_CONDITIONS",
        "EXISTENTIAL_CONDITIONS",
        "UNIVERSAL_CONDITIONS",
        "EQUALITIES",
    ):
        kind.set_conditions_kind(condition)
    kind.set_effects_kind("CONDITIONAL_EFFECTS")
    kind.set_effects_kind("FORALL_EFFECTS")
    # Non-negative integer action costs, constant or from static fluents: PDDLWriter writes
    # them as total-cost increases under (:metric minimize (total-cost)).
    kind.set_quality_metrics("ACTIONS_COST")
    kind.set_actions_cost_kind("INT_NUMBERS_IN_ACTIONS_COST")
    kind.set_actions_cost_kind("STATIC_FLUENTS_IN_ACTIONS_COST")
    return kind


class ArtiplanEngine(up_engines.Engine, OneshotPlannerMixin):  # type: ignore[misc]
    """UP engine ``artiplan``: options ``planner`` (default ``builtin``) and its own options."""

    def __init__(self, planner: str = "builtin", **options: Any) -> None:
        up_engines.Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        self._planner = planner
        self._options = options

    @property
    def name(self) -> str:
        """``artiplan`` (with the planner used, if not the built-in one)."""
        return "artiplan" if self._planner == "builtin" else f"artiplan[{self._planner}]"

    @staticmethod
    def supported_kind() -> Any:
        """Classical planning in artiplan's PDDL fragment."""
        return artiplan_kind()

    @staticmethod
    def supports(problem_kind: Any) -> bool:
        """Whether ``problem_kind`` lies inside :func:`artiplan_kind`."""
        return bool(problem_kind <= artiplan_kind())

    @staticmethod
    def satisfies(optimality_guarantee: Any) -> bool:
        """The built-in planner is satisficing: no optimality guarantee."""
        return False

    @staticmethod
    def get_credits(**kwargs: Any) -> Any:
        """No credits banner: artiplan is this project."""
        return None

    def _solve(
        self,
        problem: Any,
        heuristic: Any = None,
        timeout: float | None = None,
        output_stream: Any = None,
    ) -> Any:
        from artiplan.up.bridge import solve_up_problem_mapped

        if heuristic is not None:
            raise up_engines.exceptions.UPUsageError("the artiplan engine takes no heuristic")
        limits = Limits(cpu_seconds=timeout, wall_seconds=timeout) if timeout else Limits()
        solution = solve_up_problem_mapped(problem, self._planner, limits, **self._options)
        result = solution.result
        metrics = {
            "cpu_seconds": f"{result.cpu_seconds:.3f}",
            "wall_seconds": f"{result.wall_seconds:.3f}",
            "peak_memory_mb": f"{result.peak_memory_mb:.1f}",
        }
        status = STATUS[result.status]
        if result.status is Status.SOLVED and result.optimal:
            status = UPStatus.SOLVED_OPTIMALLY
        logs = []
        if result.message:
            level = up_engines.results.LogLevel.INFO
            if result.status is not Status.SOLVED:
                level = up_engines.results.LogLevel.ERROR
            logs.append(up_engines.results.LogMessage(level, result.message))
        return up_engines.PlanGenerationResult(
            status, solution.up_plan, self.name, metrics=metrics, log_messages=logs
        )
