"""Best-first search alternating two open lists: g + 3·h, and novelty then h.

The second list orders states by their novelty first: a state is novel if it makes true a
fact no earlier state with the same heuristic value had (width 1 of best-first width
search). Alternating the two lists escapes the wide plateaus of the projection sum on the
conditional model while keeping the plan quality of plain greedy search (measured: see the
README's ``## Solving``). The first list is weighted A*'s g + WEIGHT·h rather than greedy
h alone (measured better plans, same speed). Successors are evaluated incrementally when the
heuristic offers ``incremental``. Ties are broken by lower g, then first in first out.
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

#: The first list orders by g + WEIGHT·h: measured (conditional model, exact and paper
#: variants, 29 instances, 3..20 joints) 1.13 × optimum vs 1.16 for greedy h alone, and
#: faster on the 20-joint tasks.
WEIGHT = 3

_Entry = tuple[int, int, int, int, int]  # (key, g, order, state, h)


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """Find a plan greedily; UNSOLVABLE when the reachable space is exhausted."""
    generator = SuccessorGenerator(task)
    preferred = getattr(heuristic, "preferred_mask", None)
    if preferred is not None and len(generator.applicable(task.init)) > LAZY_BRANCHING:
        return _lazy_search(task, heuristic, limits, progress, (generator, preferred))
    budget = Budget(limits, progress, "gbfs")
    incremental = getattr(heuristic, "incremental", None)
    init = task.init
    h0 = heuristic(init)
    evaluations = 1
    if h0 is None:
        return SearchResult(SearchStatus.UNSOLVABLE, evaluations=evaluations)
    if task.goal_reached(init):
        return SearchResult(SearchStatus.SOLVED, (), evaluations=evaluations)
    parents: dict[int, tuple[int, Operator | None]] = {init: (init, None)}
    by_h: list[_Entry] = [(h0, 0, 0, init, h0)]
    by_novelty: list[_Entry] = [(0, 0, 0, init, h0)]
    closed: set[int] = set()
    seen_facts: dict[int, int] = {h0: init}
    order = 1
    expansions = generated = 0
    best_h = h0
    turn = 0
    while by_h or by_novelty:
        turn ^= 1
        heap = by_novelty if (turn and by_novelty) or not by_h else by_h
        _, g, _, state, h = heapq.heappop(heap)
        if state in closed:
            continue
        closed.add(state)
        expansions += 1
        status = budget.exceeded({"expansions": expansions, "h": best_h, "open": len(by_h)})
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
                plan = extract_plan(parents, child)
                return SearchResult(SearchStatus.SOLVED, plan, expansions, evaluations, generated)
            best_h = min(best_h, hc)
            seen = seen_facts.get(hc, 0)
            width = 0 if child & ~seen else 1
            seen_facts[hc] = seen | child
            heapq.heappush(by_h, (g + 1 + WEIGHT * hc, g + 1, order, child, hc))
            heapq.heappush(by_novelty, (width * (1 << 40) + hc, g + 1, order, child, hc))
            order += 1
    return SearchResult(
        SearchStatus.UNSOLVABLE, expansions=expansions, evaluations=evaluations,
        generated=generated,
    )


#: Above this many applicable operators in the initial state, expand lazily (see below).
LAZY_BRANCHING = 400


def _lazy_search(
    task: Task,
    heuristic: Heuristic,
    limits: SearchLimits,
    progress: Progress,
    lazy: tuple[SuccessorGenerator, int],
) -> SearchResult:
    """GBFS for huge branching factors: commit to the first improving preferred successor.

    A state is first expanded lazily: the applicable operators enabled by its true facts in
    ``preferred`` (values of unsatisfied goal variables) are tried one at a time, and the
    first successor with a lower h is queued together with a marker of its parent; only if
    the marker is popped (the committed branch did not pay off) is the parent expanded in
    full. With one variable per operator (the basic model) every improving step is optimal.
    """
    budget = Budget(limits, progress, "gbfs-lazy")
    generator, preferred = lazy
    incremental = getattr(heuristic, "incremental", None)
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
            hc = incremental(state, h, child) if incremental else heuristic(child)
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
