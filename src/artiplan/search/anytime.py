"""Anytime search: a first plan from the alternation search, then restarting weighted A*
with decreasing weights bounded by the incumbent's cost, then A* with the admissible max of
projections to prove optimality (in the task's operator costs), until the time limit.

Every plan found is shortened by action elimination. A limit reached after a first plan
returns that plan (SOLVED); the result is marked optimal only if the last bounded A* with
an admissible heuristic found no plan below the incumbent.
"""

from __future__ import annotations

from artiplan.grounding.task import Operator, Task
from artiplan.search import alternation, astar
from artiplan.search.common import Progress, SearchLimits, SearchResult, SearchStatus
from artiplan.search.costs import plan_cost
from artiplan.search.heuristics import Heuristic
from artiplan.search.heuristics.projection import ProjectionMax
from artiplan.search.postprocess import eliminate_actions

#: Weights of the restarting weighted A* phases.
WEIGHTS = (5.0, 3.0, 2.0, 1.5, 1.0)


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """Improve a plan until the limits stop it or optimality is proved."""
    first = alternation.search(task, heuristic, limits, progress)
    if first.status is not SearchStatus.SOLVED or first.plan is None:
        return first
    best = eliminate_actions(task, first.plan)
    expansions, evaluations = first.expansions, first.evaluations
    phases = 1
    progress("anytime", {"plan_cost": plan_cost(best), "phase": phases})
    for weight in WEIGHTS:
        if not best:
            break
        result = astar.weighted_search(
            task, heuristic, limits, progress, weight=weight, bound=plan_cost(best)
        )
        expansions += result.expansions
        evaluations += result.evaluations
        phases += 1
        if result.status in (SearchStatus.TIMEOUT, SearchStatus.MEMOUT):
            return _done(best, expansions, evaluations, phases, optimal=False)
        if result.status is SearchStatus.SOLVED and result.plan is not None:
            best = eliminate_actions(task, result.plan)
            progress("anytime", {"plan_cost": plan_cost(best), "phase": phases, "weight": weight})
    proof = astar.weighted_search(task, ProjectionMax(task), limits, progress,
                                  bound=plan_cost(best))
    expansions += proof.expansions
    evaluations += proof.evaluations
    optimal = proof.status is SearchStatus.NO_PLAN_BELOW_BOUND
    if proof.status is SearchStatus.SOLVED and proof.plan is not None:
        best, optimal = proof.plan, True
    return _done(best, expansions, evaluations, phases + 1, optimal=optimal or not best)


def _done(
    plan: tuple[Operator, ...], expansions: int, evaluations: int, phases: int, *, optimal: bool
) -> SearchResult:
    return SearchResult(
        SearchStatus.SOLVED, plan, expansions, evaluations, optimal=optimal,
        stats={"phases": phases},
    )
