"""Greedy best-first search for huge branching factors: commit to the first improvement.

A state is first expanded lazily: the applicable operators enabled by its true facts in the
heuristic's ``preferred_mask`` (values of unsatisfied goal variables) are tried one at a
time, and the first successor with a lower h is queued together with a marker of its
parent; only if the marker is popped (the committed branch did not pay off) is the parent
expanded in full. With one variable per operator (the basic model) every improving step is
optimal.

It keeps its own loop rather than :func:`artiplan.search.best_first.best_first`: an entry
is a (state, fully expanded or not) pair, a partial expansion stops at the first improving
successor and re-queues its parent, and successors that do not improve are not recorded —
none of which an open-list key can express.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable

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


def search(
    task: Task,
    heuristic: Heuristic,
    limits: SearchLimits,
    progress: Progress,
    generator: SuccessorGenerator | None = None,
) -> SearchResult:
    """A plan, or UNSOLVABLE once every state is fully expanded; pass ``generator`` to reuse one."""
    budget = Budget(limits, progress, "lazy-greedy")
    generator = generator or SuccessorGenerator(task)
    preferred = heuristic.preferred_mask
    init = task.init
    h0 = heuristic(init)
    if h0 is None:
        return SearchResult(SearchStatus.UNSOLVABLE, evaluations=1)
    if task.goal_reached(init):
        return SearchResult(SearchStatus.SOLVED, (), evaluations=1)
    parents: dict[int, tuple[int, Operator | None]] = {init: (init, None)}
    heap: list[tuple[int, int, int, int, int, bool]] = [(h0, 0, 0, init, h0, False)]
    tried: set[int] = set()
    full: set[int] = set()
    order = 1
    expansions = evaluations = generated = 0
    while heap:
        _, g, _, state, h, complete = heapq.heappop(heap)
        if state in full or (not complete and state in tried):
            continue
        expansions += 1
        status = budget.exceeded({"expansions": expansions, "h": h, "open": len(heap)})
        if status is not None:
            return SearchResult(status, expansions=expansions, evaluations=evaluations)
        if not complete:
            tried.add(state)
            ops: Iterable[Operator] = generator.applicable_through(state, preferred)
        else:
            full.add(state)
            ops = generator.applicable(state)
        improved = False
        for op in ops:
            child = op.apply(state)
            generated += 1
            if child in parents:
                continue
            hc = heuristic(child)
            evaluations += 1
            if hc is None or (not complete and hc >= h):
                continue
            parents[child] = (state, op)
            if task.goal_reached(child):
                plan = extract_plan(parents, child)
                return SearchResult(SearchStatus.SOLVED, plan, expansions, evaluations, generated)
            heapq.heappush(heap, (hc, g + 1, order, child, hc, False))
            order += 1
            if not complete:
                improved = True
                break
        if not complete:
            # Resume this state in full later, or now if no preferred step improved.
            key = h if improved else -1
            heapq.heappush(heap, (key, g, order, state, h, True))
            order += 1
    return SearchResult(
        SearchStatus.UNSOLVABLE, expansions=expansions, evaluations=evaluations,
        generated=generated,
    )
