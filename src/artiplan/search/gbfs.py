"""Greedy best-first search, eager, alternating two open lists (h, and novelty then h).

The second list orders states by their novelty first: a state is novel if it makes true a
fact no earlier state with the same heuristic value had (width 1 of best-first width
search). Alternating the two lists escapes the wide plateaus of the projection sum on the
conditional model while keeping the plan quality of plain greedy search (measured: see the
README's ``## Solving``). Successors are evaluated incrementally when the heuristic offers
``incremental``. Ties are broken by lower g, then first in first out.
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

_Entry = tuple[int, int, int, int, int]  # (key, g, order, state, h)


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
            heapq.heappush(by_h, (hc, g + 1, order, child, hc))
            heapq.heappush(by_novelty, (width * (1 << 40) + hc, g + 1, order, child, hc))
            order += 1
    return SearchResult(
        SearchStatus.UNSOLVABLE, expansions=expansions, evaluations=evaluations,
        generated=generated,
    )
