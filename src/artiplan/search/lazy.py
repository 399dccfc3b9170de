"""Lazy best-first search with preferred operators, after Fast Downward's lazy search.

A state is evaluated only when it is taken off the open list, not when it is generated
(Richter & Helmert, *Preferred Operators and Deferred Evaluation in Satisficing
Planning*): its successors are queued as (state, operator) pairs under the parent's value,
so a state with a thousand successors costs one evaluation instead of a thousand. With a
heuristic that names preferred operators (h_FF's helpful actions) there are two queues,
all successors and the preferred ones, popped in turn; whenever the search reaches a new
best value the preferred queue is boosted (popped the next ``boost`` times), as in LAMA.
Preferred successors are queued first, so that among equal keys they come out first.

The key is h (greedy) or g + w·h (weighted, g in the task's operator costs); ``bound``
keeps only plans cheaper than it (the improvement phase of the default search), and
exhausting a bounded search is ``NO_PLAN_BELOW_BOUND``.
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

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

#: h of a state the heuristic recognised as a dead end.
_DEAD = -1
#: A queued successor: (key, insertion order, parent state, operator index).
_Entry = tuple[float, int, int, int]


@dataclass(frozen=True, slots=True)
class LazySettings:
    """Greedy (``weight`` None) or weighted keys, a cost bound, boosting, reopening."""

    weight: float | None = None
    bound: int | None = None
    boost: int = 1000
    reopen: bool = False


class _Queues:
    """The regular and the preferred queue, alternated by priority (Fast Downward's
    ``alt``): the non-empty queue popped least often goes next; a boost lowers the
    preferred queue's count."""

    def __init__(self) -> None:
        self.heaps: tuple[list[_Entry], list[_Entry]] = ([], [])
        self.priority = [0, 0]

    def pop(self) -> _Entry | None:
        """The next entry, or None when both queues are empty."""
        regular, preferred = self.heaps
        if preferred and (not regular or self.priority[1] < self.priority[0]):
            self.priority[1] += 1
            return heapq.heappop(preferred)
        if regular:
            self.priority[0] += 1
            return heapq.heappop(regular)
        return None

    def boost(self, amount: int) -> None:
        """Favour the preferred queue for the next ``amount`` pops."""
        self.priority[1] -= amount

    def __len__(self) -> int:
        return len(self.heaps[0]) + len(self.heaps[1])


class _Lazy:
    """One run: what has been reached (g, parent, h of every state) and the counters."""

    def __init__(self, task: Task, heuristic: Heuristic, settings: LazySettings,
                 generator: SuccessorGenerator) -> None:
        self.task, self.heuristic, self.settings = task, heuristic, settings
        self.generator = generator
        self.index = {id(op): i for i, op in enumerate(task.operators)}
        self.g_of: dict[int, int] = {}
        self.h_of: dict[int, int] = {}
        self.parents: dict[int, tuple[int, Operator | None]] = {}
        self.queues = _Queues()
        self.order = itertools.count()
        self.expansions = self.evaluations = self.generated = 0
        self.prune = heuristic.admissible and settings.bound is not None

    def evaluate(self, state: int) -> int:
        """h of ``state`` (cached; ``_DEAD`` for a dead end)."""
        h = self.h_of.get(state)
        if h is None:
            value = self.heuristic(state)
            self.evaluations += 1
            h = _DEAD if value is None else value
            self.h_of[state] = h
        return h

    def expand(self, state: int, g: int, h: int) -> None:
        """Queue every applicable operator of ``state``, the preferred ones first."""
        ops = self.generator.applicable(state)
        heaps, order, index = self.queues.heaps, self.order, self.index
        weight = self.settings.weight
        preferred: set[int] = set()
        if self.heuristic.helpful:
            preferred = set(self.heuristic.preferred(state))
            ops.sort(key=lambda op: index[id(op)] not in preferred)
        for op in ops:
            i = index[id(op)]
            key = h if weight is None else g + op.cost + weight * h
            entry = (key, next(order), state, i)
            heapq.heappush(heaps[0], entry)
            if i in preferred:
                heapq.heappush(heaps[1], entry)

    def next_state(self, best_h: int) -> tuple[int, int, int] | None:
        """The next new (or, reopening, cheaper) state off the queues, evaluated."""
        ops, bound, reopen = self.task.operators, self.settings.bound, self.settings.reopen
        g_of, parents = self.g_of, self.parents
        while True:
            entry = self.queues.pop()
            if entry is None:
                return None
            _, _, parent, i = entry
            op = ops[i]
            g = g_of[parent] + op.cost
            if bound is not None and g >= bound:
                continue
            child = op.apply(parent)
            self.generated += 1
            old = g_of.get(child)
            if old is not None and (not reopen or old <= g):
                continue
            h = self.evaluate(child)
            if h == _DEAD or (self.prune and bound is not None and g + h >= bound):
                continue
            g_of[child] = g
            parents[child] = (parent, op)
            if h < best_h:
                self.queues.boost(self.settings.boost)
            return child, g, h

    def result(self, status: SearchStatus, goal: int | None = None) -> SearchResult:
        """The outcome with the counters; the plan to ``goal`` when there is one."""
        plan = None if goal is None else extract_plan(self.parents, goal)
        return SearchResult(status, plan, self.expansions, self.evaluations, self.generated)


def search(
    task: Task,
    heuristic: Heuristic,
    limits: SearchLimits,
    progress: Progress,
    *,
    settings: LazySettings = LazySettings(),
    generator: SuccessorGenerator | None = None,
) -> SearchResult:
    """Lazy best-first search; SOLVED with a plan, or why not (pass ``generator`` to reuse)."""
    budget = Budget(limits, progress, "lazy" if settings.weight is None else "lazy-wastar")
    run = _Lazy(task, heuristic, settings, generator or SuccessorGenerator(task))
    init = task.init
    h = run.evaluate(init)
    if h == _DEAD:
        return run.result(SearchStatus.UNSOLVABLE)
    run.g_of[init] = 0
    run.parents[init] = (init, None)
    state, g, best_h = init, 0, h
    while True:
        if task.goal_reached(state):
            return run.result(SearchStatus.SOLVED, state)
        run.expansions += 1
        status = budget.exceeded(
            {"expansions": run.expansions, "h": best_h, "g": g, "open": len(run.queues)})
        if status is not None:
            return run.result(status)
        run.expand(state, g, h)
        found = run.next_state(best_h)
        if found is None:
            exhausted = SearchStatus.UNSOLVABLE if settings.bound is None else (
                SearchStatus.NO_PLAN_BELOW_BOUND)
            return run.result(exhausted)
        state, g, h = found
        best_h = min(best_h, h)
