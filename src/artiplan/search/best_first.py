"""One eager best-first loop for every eager engine; the open list says what comes next.

The shape of pyperplan's ``search/a_star.py``: pop a node, expand it once, evaluate each
new successor once and push it. A*, weighted A* and the alternation search differ only in
their open list — how an entry's sort key is made from g, h and the insertion order, and,
for the alternation, which of two lists is popped — and in two switches: where the goal is
tested (at generation is faster; at expansion is what optimality needs) and whether a state
reached again more cheaply is reopened.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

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

#: An open-list entry: (key, tie-break, insertion order, state, g, h). The order is unique,
#: so comparisons never reach the state.
Entry = tuple[float, int, int, int, int, int]
#: Makes an entry from (state, g, h, insertion order).
MakeEntry = Callable[[int, int, int, int], Entry]


class OpenList(Protocol):
    """The frontier of a best-first search: nodes (state, g, h) in the order to expand."""

    def push(self, state: int, g: int, h: int) -> None:
        """Add a node."""
        ...

    def extend(self, nodes: list[tuple[int, int, int]]) -> None:
        """Add nodes (state, g, h), in order: the same as pushing each in turn."""
        ...

    def pop(self) -> tuple[int, int, int]:
        """Remove and return the next node as (state, g, h)."""
        ...

    def __len__(self) -> int: ...


class HeapOpenList:
    """A priority queue ordered by the entries ``make_entry`` builds."""

    def __init__(self, make_entry: MakeEntry) -> None:
        self._heap: list[Entry] = []
        self._make = make_entry
        self._order = itertools.count()

    def push(self, state: int, g: int, h: int) -> None:
        """Add a node; ties on the key and tie-break go first in, first out."""
        heapq.heappush(self._heap, self._make(state, g, h, next(self._order)))

    def extend(self, nodes: list[tuple[int, int, int]]) -> None:
        """Add nodes in order (one call per expansion rather than per successor)."""
        heap, make, order = self._heap, self._make, self._order
        for state, g, h in nodes:
            heapq.heappush(heap, make(state, g, h, next(order)))

    def pop(self) -> tuple[int, int, int]:
        """The node with the smallest entry."""
        _, _, _, state, g, h = heapq.heappop(self._heap)
        return state, g, h

    def __len__(self) -> int:
        return len(self._heap)


class AlternationOpenList:
    """Several priority queues popped in turn (Fast Downward's ``alt``); a push goes to all.

    Each queue orders by the entries its own ``make_entry`` builds; an empty queue is
    skipped. The same state comes out once per queue; the loop's closed set drops the
    later copies.
    """

    def __init__(self, *make_entries: MakeEntry) -> None:
        self._queues = [([], make) for make in make_entries]  # type: ignore[var-annotated]
        self._order = itertools.count()
        self._turn = 0

    def push(self, state: int, g: int, h: int) -> None:
        """Add a node to every queue."""
        self.extend([(state, g, h)])

    def extend(self, nodes: list[tuple[int, int, int]]) -> None:
        """Add nodes to every queue, in order."""
        queues, counter = self._queues, self._order
        for state, g, h in nodes:
            order = next(counter)
            for heap, make in queues:
                heapq.heappush(heap, make(state, g, h, order))

    def pop(self) -> tuple[int, int, int]:
        """The next node of the next non-empty queue."""
        count = len(self._queues)
        self._turn = (self._turn + 1) % count
        for offset in range(count):
            heap = self._queues[(self._turn + offset) % count][0]
            if heap:
                _, _, _, state, g, h = heapq.heappop(heap)
                return state, g, h
        raise IndexError("pop from an empty open list")

    def __len__(self) -> int:
        return sum(len(heap) for heap, _ in self._queues)


@dataclass(frozen=True, slots=True)
class Expansion:
    """How the loop treats nodes: where the goal is tested, reopening, and a cost bound.

    g is the sum of the operators' costs (the plan length on a unit-cost task). ``bound``
    keeps only plans cheaper than it; with an admissible heuristic a successor is also
    pruned when g + h reaches it. Exhausting a bounded search is
    :attr:`SearchStatus.NO_PLAN_BELOW_BOUND`, not a proof that the task has no plan.
    """

    goal_on_generation: bool = False
    reopen: bool = False
    bound: int | None = None


class _Run:
    """What one best-first run has reached: g and parent of every state, and counters."""

    def __init__(self, task: Task, heuristic: Heuristic, expansion: Expansion, h0: int) -> None:
        self.task = task
        self.heuristic = heuristic
        self.expansion = expansion
        init = task.init
        self.g_of = {init: 0}  # -1 marks a dead end, never reopened
        self.h_of = {init: h0} if expansion.reopen else None  # a reopened state keeps its h
        self.parents: dict[int, tuple[int, Operator | None]] = {init: (init, None)}
        self.closed: set[int] = set()
        self.h_bound = expansion.bound if heuristic.admissible else None
        self.expansions = self.generated = 0
        self.evaluations = 1
        self.best_h = h0
        #: The cheapest step: a node with g + this at the bound has no successor below it.
        self.min_cost = min((op.cost for op in task.operators), default=1)

    def expand(
        self, generator: SuccessorGenerator, state: int, g: int, open_list: OpenList
    ) -> int | None:
        """Push the new (or, reopening, cheaper) successors; a goal one if tested here."""
        task, heuristic, g_of, h_of = self.task, self.heuristic, self.g_of, self.h_of
        reopen, on_generation = self.expansion.reopen, self.expansion.goal_on_generation
        h_bound, parents, closed = self.h_bound, self.parents, self.closed
        bound = self.expansion.bound
        successors: list[tuple[int, int, int]] = []
        generated = evaluations = 0
        best_h = self.best_h
        found = None
        for op in generator.applicable(state):
            child = op.apply(state)
            generated += 1
            child_g = g + op.cost
            if bound is not None and child_g >= bound:
                continue
            old = g_of.get(child)
            if old is not None and (not reopen or old <= child_g):
                continue
            hc = None if h_of is None else h_of.get(child)
            if hc is None:
                hc = heuristic(child)
                evaluations += 1
                if hc is None:
                    g_of[child] = -1
                    continue
                if h_of is not None:
                    h_of[child] = hc
            if h_bound is not None and child_g + hc >= h_bound:
                continue
            g_of[child] = child_g
            parents[child] = (state, op)
            if on_generation and task.goal_reached(child):
                found = child
                break
            best_h = min(best_h, hc)
            if reopen:
                closed.discard(child)
            successors.append((child, child_g, hc))
        open_list.extend(successors)
        self.generated += generated
        self.evaluations += evaluations
        self.best_h = best_h
        return found

    def result(self, status: SearchStatus, goal: int | None = None) -> SearchResult:
        """The outcome with the counters; the plan to ``goal`` when there is one."""
        if goal is not None:
            plan = extract_plan(self.parents, goal)
            return SearchResult(
                status, plan, self.expansions, self.evaluations, self.generated
            )
        if status in (SearchStatus.TIMEOUT, SearchStatus.MEMOUT):
            return SearchResult(status, expansions=self.expansions, evaluations=self.evaluations)
        return SearchResult(
            status, expansions=self.expansions, evaluations=self.evaluations,
            generated=self.generated,
        )


def best_first(
    task: Task,
    heuristic: Heuristic,
    limits: SearchLimits,
    progress: Progress,
    open_list: OpenList,
    *,
    engine: str,
    expansion: Expansion = Expansion(),
    generator: SuccessorGenerator | None = None,
) -> SearchResult:
    """Eager best-first search over ``open_list``; SOLVED with a plan, or why not.

    ``engine`` names the search in progress reports; pass ``generator`` to reuse one.
    """
    budget = Budget(limits, progress, engine)
    generator = generator or SuccessorGenerator(task)
    init = task.init
    h0 = heuristic(init)
    if h0 is None:
        return SearchResult(SearchStatus.UNSOLVABLE, evaluations=1)
    if task.goal_reached(init):
        return SearchResult(SearchStatus.SOLVED, (), evaluations=1)
    run = _Run(task, heuristic, expansion, h0)
    closed, bound = run.closed, expansion.bound
    open_list.push(init, 0, h0)
    while open_list:
        state, g, h = open_list.pop()
        if state in closed:
            continue
        if not expansion.goal_on_generation and task.goal_reached(state):
            return run.result(SearchStatus.SOLVED, state)
        closed.add(state)
        run.expansions += 1
        status = budget.exceeded(
            {"expansions": run.expansions, "f": g + h, "h": run.best_h, "open": len(open_list)}
        )
        if status is not None:
            return run.result(status)
        if bound is not None and g + run.min_cost >= bound:
            continue
        goal = run.expand(generator, state, g, open_list)
        if goal is not None:
            return run.result(SearchStatus.SOLVED, goal)
    if bound is None:
        return run.result(SearchStatus.UNSOLVABLE)
    return run.result(SearchStatus.NO_PLAN_BELOW_BOUND)
