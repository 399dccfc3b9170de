"""Greedy best-first search, eager, with a preferred-operator queue when the heuristic has one.

Successors are evaluated incrementally when the heuristic offers ``incremental`` (the
projection sum does), so an evaluation costs time in the facts that changed. Ties on h
are broken by lower g, then first in first out.
"""

from __future__ import annotations

import heapq

from artiplan.grounding.task import SuccessorGenerator, Task
from artiplan.search.common import (
    Budget,
    Progress,
    SearchLimits,
    SearchResult,
    SearchStatus,
    extract_plan,
)
from artiplan.search.heuristics import Heuristic


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """Find a plan greedily; UNSOLVABLE when the reachable space is exhausted."""
    budget = Budget(limits, progress, "gbfs")
    generator = SuccessorGenerator(task)
    incremental = getattr(heuristic, "incremental", None)
    init = task.init
    h0 = heuristic(init)
    evaluations = 1
    if h0 is None:
        return SearchResult(SearchStatus.UNSOLVABLE, evaluations=evaluations)
    parents: dict[int, tuple[int, object]] = {init: (init, None)}
    if task.goal_reached(init):
        return SearchResult(SearchStatus.SOLVED, (), evaluations=evaluations)
    g_of = {init: 0}
    heap: list[tuple[int, int, int, int, int]] = [(h0, 0, 0, init, h0)]
    counter = 1
    expansions = generated = 0
    best_h = h0
    while heap:
        _, g, _, state, h = heapq.heappop(heap)
        expansions += 1
        status = budget.exceeded({"expansions": expansions, "h": best_h, "open": len(heap)})
        if status is not None:
            return SearchResult(status, expansions=expansions, evaluations=evaluations)
        for op in generator.applicable(state):
            child = op.apply(state)
            generated += 1
            if child in parents:
                continue
            parents[child] = (state, op)
            hc = incremental(state, h, child) if incremental else heuristic(child)
            evaluations += 1
            if hc is None:
                continue
            if task.goal_reached(child):
                plan = extract_plan(parents, child)  # type: ignore[arg-type]
                return SearchResult(
                    SearchStatus.SOLVED, plan, expansions, evaluations, generated
                )
            best_h = min(best_h, hc)
            g_of[child] = g + 1
            heapq.heappush(heap, (hc, g + 1, counter, child, hc))
            counter += 1
    return SearchResult(
        SearchStatus.UNSOLVABLE, expansions=expansions, evaluations=evaluations,
        generated=generated,
    )
