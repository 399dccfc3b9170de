"""A* (optionally weighted) with reopening; optimal with an admissible heuristic and w = 1.

``bound`` prunes every node whose g + 1 cannot beat an incumbent plan (used by the anytime
engine). Ties on f are broken by lower h.
"""

from __future__ import annotations

import heapq

from artiplan.grounding.task import Operator, SuccessorGenerator, Task
from artiplan.search.common import (
    Budget,
    Progress,
    SearchLimits,
    SearchResult,
    SearchStatus,
    extract_plan,
)
from artiplan.search.heuristics import Heuristic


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
    budget = Budget(limits, progress, f"wastar(w={weight:g})" if weight != 1 else "astar")
    generator = SuccessorGenerator(task)
    incremental = getattr(heuristic, "incremental", None)
    init = task.init
    h0 = heuristic(init)
    evaluations = 1
    if h0 is None:
        return SearchResult(SearchStatus.UNSOLVABLE, evaluations=evaluations)
    g_of = {init: 0}
    h_of = {init: h0}
    parents: dict[int, tuple[int, Operator | None]] = {init: (init, None)}
    heap: list[tuple[float, int, int, int]] = [(weight * h0, h0, 0, init)]
    counter = 1
    expansions = generated = 0
    closed: set[int] = set()
    while heap:
        _, h, _, state = heapq.heappop(heap)
        g = g_of[state]
        if state in closed:
            continue
        if task.goal_reached(state):
            plan = extract_plan(parents, state)
            return SearchResult(
                SearchStatus.SOLVED, plan, expansions, evaluations, generated,
                optimal=weight == 1.0 and getattr(heuristic, "admissible", False),
            )
        closed.add(state)
        expansions += 1
        status = budget.exceeded({"expansions": expansions, "f": g + h, "open": len(heap)})
        if status is not None:
            return SearchResult(status, expansions=expansions, evaluations=evaluations)
        if bound is not None and g + 1 >= bound:
            continue
        for op in generator.applicable(state):
            child = op.apply(state)
            generated += 1
            old = g_of.get(child)
            if old is not None and old <= g + 1:
                continue
            hc = h_of.get(child)
            if hc is None:
                hc = incremental(state, h, child) if incremental else heuristic(child)
                evaluations += 1
                if hc is None:
                    g_of[child] = -1  # dead end: never reopened
                    continue
                h_of[child] = hc
            if bound is not None and getattr(heuristic, "admissible", False) and (
                g + 1 + hc >= bound
            ):
                continue
            g_of[child] = g + 1
            parents[child] = (state, op)
            closed.discard(child)
            heapq.heappush(heap, (g + 1 + weight * hc, hc, counter, child))
            counter += 1
    return SearchResult(
        SearchStatus.UNSOLVABLE, expansions=expansions, evaluations=evaluations,
        generated=generated, optimal=True,
    )


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """Optimal A* (plans are optimal when the heuristic is admissible)."""
    return weighted_search(task, heuristic, limits, progress)
