"""The built-in search engines by name, each with its default heuristic.

An engine is any function ``search(task, heuristic, limits, progress) -> SearchResult``;
``artiplan solve --search`` takes its choices from :data:`SEARCHES`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from artiplan.grounding.task import Task
from artiplan.search import alternation, anytime, astar, general, lama, lazy, satisficing
from artiplan.search.common import Progress, SearchLimits, SearchResult
from artiplan.search.costs import CostType
from artiplan.search.heuristics import Heuristic

#: The one signature every engine has.
SearchEngine = Callable[[Task, Heuristic, SearchLimits, Progress], SearchResult]


@dataclass(frozen=True, slots=True)
class SearchSpec:
    """A registered engine: the function, its default heuristic, a one-line description,
    and the costs the heuristic is built on (:mod:`artiplan.search.costs`)."""

    engine: SearchEngine
    heuristic: str
    description: str
    costs: CostType = CostType.NORMAL


def lazy_first(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """Lazy greedy best-first search with the heuristic's preferred operators."""
    return lazy.search(task, heuristic, limits, progress)


#: Search name -> engine. Add one line per engine.
SEARCHES: dict[str, SearchSpec] = {
    "default": SearchSpec(
        satisficing.search,
        "projection",
        "by the task: the articulated pipeline where the projection guides, else general",
    ),
    "articulated": SearchSpec(
        satisficing.articulated,
        "projection",
        "alternation (g + 3h | novelty), then a short cost-bounded weighted-A* improvement",
    ),
    "alternation": SearchSpec(
        alternation.search, "projection", "alternation (g + 3h | novelty) only"
    ),
    "anytime": SearchSpec(
        anytime.search,
        "projection",
        "alternation first plan, then restarting weighted A* and a pmax proof until the limit",
    ),
    "astar": SearchSpec(astar.search, "pmax", "optimal A*, max of atomic projections"),
    "astar-hmax": SearchSpec(astar.search, "hmax", "optimal A* with h_max (conditional effects)"),
    "alternation-ff": SearchSpec(
        alternation.search, "hff", "alternation (g + 3h | novelty) with h_FF"
    ),
    "lazy": SearchSpec(
        lazy_first, "hff", "lazy greedy best-first with preferred operators (first plan)",
        general.GUIDANCE,
    ),
    "lama-first": SearchSpec(
        lama.search, "hff",
        "LAMA's first iteration: lazy greedy alternating h_FF and LM-count, preferred "
        "operators, boost 1000", CostType.ONE,
    ),
    "default-anytime": SearchSpec(
        satisficing.anytime_search,
        "projection",
        "by the default's rule, until the limit: anytime where the projection guides, else "
        "lama",
    ),
    "lama": SearchSpec(
        general.anytime, "hff",
        "LAMA: the first iteration, then restarting lazy weighted A* (w = 5, 3, 2, 1, 1, …) "
        "bounded by the incumbent's cost until the limit", general.GUIDANCE,
    ),
    "general": SearchSpec(
        general.search, "hff",
        "lazy greedy with preferred operators, then cost-bounded lazy weighted A*",
        general.GUIDANCE,
    ),
}
