"""A* (optionally weighted) with reopening; optimal with an admissible heuristic and w = 1.

``bound`` keeps only plans shorter than an incumbent (the anytime and default engines'
improvement phases); exhausting such a search is ``NO_PLAN_BELOW_BOUND``. Ties on f are
broken by lower h, then first in first out.
"""

from __future__ import annotations

from dataclasses import replace

from artiplan.grounding.task import Task
from artiplan.search.best_first import Entry, Expansion, HeapOpenList, MakeEntry, best_first
from artiplan.search.common import Progress, SearchLimits, SearchResult, SearchStatus
from artiplan.search.heuristics import Heuristic


def f_entry(weight: float) -> MakeEntry:
    """Entries ordered by f = g + weight·h, then lower h."""

    def make(state: int, g: int, h: int, order: int) -> Entry:
        return (g + weight * h, h, order, state, g, h)

    return make


def weighted_search(
    task: Task,
    heuristic: Heuristic,
    limits: SearchLimits,
    progress: Progress,
    *,
    weight: float = 1.0,
    bound: int | None = None,
) -> SearchResult:
    """A* on f = g + weight·h; with ``bound``, only plans shorter than ``bound``."""
    result = best_first(
        task, heuristic, limits, progress, HeapOpenList(f_entry(weight)),
        engine=f"wastar(w={weight:g})" if weight != 1 else "astar",
        expansion=Expansion(reopen=True, bound=bound),
    )
    if result.status is SearchStatus.SOLVED:
        return replace(result, optimal=weight == 1.0 and heuristic.admissible)
    return result


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """Optimal A* (plans are optimal when the heuristic is admissible)."""
    return weighted_search(task, heuristic, limits, progress)
