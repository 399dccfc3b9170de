"""The default satisficing search: a first plan, then a short bounded improvement.

1. :mod:`artiplan.search.alternation` (g + 3·h alternating with novelty) finds a first plan;
2. weighted A* (w = 2) bounded by that plan's length looks for a shorter one, for at most
   twice the time the first search took (between 0.1 s and 1 s, within the limits);
3. action elimination drops redundant steps.
Measured on the conditional model (29 instances, 3..20 joints): mean length 1.09 × the
optimum with the improvement phase, 1.13 without it.
"""

from __future__ import annotations

import time
from dataclasses import replace

from artiplan.grounding.task import Task
from artiplan.search import alternation, astar
from artiplan.search.common import Progress, SearchLimits, SearchResult, SearchStatus
from artiplan.search.heuristics import Heuristic
from artiplan.search.postprocess import eliminate_actions

IMPROVEMENT_WEIGHT = 2.0
IMPROVEMENT_SECONDS = (0.1, 1.0)


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """A first plan, improved for a moment; the status is the first search's."""
    started = time.perf_counter()
    first = alternation.search(task, heuristic, limits, progress)
    if first.status is not SearchStatus.SOLVED or first.plan is None:
        return first
    best = eliminate_actions(task, first.plan, seconds=0.5)
    spent = time.perf_counter() - started
    low, high = IMPROVEMENT_SECONDS
    budget = min(high, max(low, 2.0 * spent))
    if limits.seconds is not None:
        budget = min(budget, limits.seconds - (time.perf_counter() - limits.started))
    expansions, evaluations = first.expansions, first.evaluations
    if best and budget > 0:
        window = SearchLimits(budget, limits.memory_mb)
        better = astar.weighted_search(
            task, heuristic, window, progress, weight=IMPROVEMENT_WEIGHT, bound=len(best)
        )
        expansions += better.expansions
        evaluations += better.evaluations
        if better.plan is not None and len(better.plan) < len(best):
            best = eliminate_actions(task, better.plan, seconds=0.5)
    return replace(
        first, plan=best, expansions=expansions, evaluations=evaluations,
        stats={"first_plan_length": len(first.plan)},
    )
