"""LAMA's first iteration (Richter and Westphal, JAIR 2010), as Fast Downward's lama-first.

Lazy greedy best-first search with two heuristics, h_FF and the landmark count, both on
unit costs (``adapt_costs(one)``): four queues, each heuristic's queue of every successor
and its queue of the preferred successors (h_FF's helpful actions; the landmark count's
applicable achievers of future landmarks too when ``landmark_preferred``), popped by
alternation — the non-empty queue popped least often goes next — and, whenever either
heuristic reaches a new best value, the preferred queues are boosted by ``boost`` pops.
Evaluation is deferred: a successor is queued as (parent, operator) under the parent's
values and evaluated when it comes off a queue (Richter and Helmert). States are never
reopened.

The landmark count is path-dependent: each state is progressed from the parent it was
first reached from (:meth:`~artiplan.search.heuristics.lmcount.LMCount.progress`).
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass
from typing import Any

from artiplan.grounding.task import Operator, SuccessorGenerator, Task
from artiplan.search.common import (
    Budget,
    Progress,
    SearchLimits,
    SearchResult,
    SearchStatus,
    extract_plan,
)
from artiplan.search.costs import CostType, adapt_costs
from artiplan.search.heuristics import Heuristic
from artiplan.search.heuristics.ff import HFF
from artiplan.search.heuristics.lmcount import LMCount

#: The share of the time limit landmark generation may take before it stops back-chaining.
LANDMARK_SHARE = 0.25
#: A queued batch: [key, insertion order, parent state, operators, position of the next].
#: All successors of one expansion share the parent's key and come out first in, first
#: out, so one entry stands for them all: a pop takes the next operator in place and
#: leaves the heap alone until the batch is used up (one heap operation per expansion and
#: queue, not per successor). The insertion order is unique, so lists compare on it at most.
_Batch = list[Any]


@dataclass(frozen=True, slots=True)
class LamaSettings:
    """LAMA's switches: the boost on progress, preferred operators from the landmarks."""

    boost: int = 1000
    landmark_preferred: bool = False


class _Alternation:
    """The four queues (h_FF, LM, h_FF preferred, LM preferred) and their pop counts."""

    def __init__(self) -> None:
        self.heaps: list[list[_Batch]] = [[], [], [], []]
        self.priority = [0, 0, 0, 0]
        self.size = 0  # queued (parent, operator) pairs, over all queues

    def push(self, k: int, batch: _Batch) -> None:
        """Queue a batch on queue ``k``."""
        heapq.heappush(self.heaps[k], batch)
        self.size += len(batch[3])

    def pop(self) -> tuple[int, Operator] | None:
        """The next (parent, operator) of the non-empty queue popped least often (the first
        on ties)."""
        heaps, priority = self.heaps, self.priority
        best = -1
        for k in range(4):
            if heaps[k] and (best < 0 or priority[k] < priority[best]):
                best = k
        if best < 0:
            return None
        priority[best] += 1
        self.size -= 1
        heap = heaps[best]
        batch = heap[0]
        ops, position = batch[3], batch[4]
        if position + 1 < len(ops):
            batch[4] = position + 1
        else:
            heapq.heappop(heap)
        return batch[2], ops[position]

    def boost(self, amount: int) -> None:
        """Favour the preferred queues for ``amount`` pops."""
        self.priority[2] -= amount
        self.priority[3] -= amount

    def __len__(self) -> int:
        return self.size


def landmark_heuristic(task: Task, limits: SearchLimits) -> LMCount:
    """LM-count on unit costs, its landmark generation given a share of the time left."""
    left = limits.remaining()
    deadline = None if left is None else limits.clock.now() + LANDMARK_SHARE * max(left, 0.0)
    return LMCount(adapt_costs(task, CostType.ONE), deadline=deadline, clock=limits.clock.now)


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress,
    *, settings: LamaSettings = LamaSettings(), landmarks: LMCount | None = None,
) -> SearchResult:
    """LAMA's first iteration with ``heuristic`` (h_FF by default) and the landmark count."""
    lm = landmarks if landmarks is not None else landmark_heuristic(task, limits)
    return _Run(task, heuristic, lm, settings).search(limits, progress)


def first_plan(task: Task, limits: SearchLimits, progress: Progress) -> SearchResult:
    """The first iteration with its own heuristics: h_FF and LM-count on unit costs."""
    return search(task, HFF(adapt_costs(task, CostType.ONE)), limits, progress)


class _Run:
    """One search: what has been reached, the queues and the counters."""

    def __init__(self, task: Task, ff: Heuristic, lm: LMCount, settings: LamaSettings) -> None:
        self.task, self.ff, self.lm, self.settings = task, ff, lm, settings
        self.parents: dict[int, tuple[int, Operator | None]] = {}
        self.seen: set[int] = set()  # reached, dead ends included: never evaluated again
        self.queues = _Alternation()
        self.order = itertools.count()
        self.expansions = self.evaluations = self.generated = 0

    def evaluate(self, state: int) -> tuple[int, int] | None:
        """(h_FF, LM-count) of a state whose landmark status is recorded; None: dead end."""
        self.evaluations += 1
        h_lm = self.lm(state)
        if h_lm is None:
            return None
        h_ff = self.ff(state)
        return None if h_ff is None else (h_ff, h_lm)

    def expand(self, state: int, values: tuple[int, int], generator: SuccessorGenerator) -> None:
        """Queue every applicable operator of ``state`` under its values."""
        ops = generator.applicable(state)
        if not ops:
            return
        push, n = self.queues.push, next(self.order)
        h_ff, h_lm = values
        push(0, [h_ff, n, state, ops, 0])
        push(1, [h_lm, n, state, ops, 0])
        chosen = set(self.ff.preferred(state))
        if self.settings.landmark_preferred:
            chosen.update(self.lm.preferred(state))
        if chosen:
            every = self.task.operators
            wanted = {id(every[i]) for i in chosen}
            preferred = [op for op in ops if id(op) in wanted]  # in generation order
            if preferred:
                push(2, [h_ff, n, state, preferred, 0])
                push(3, [h_lm, n, state, preferred, 0])

    def next_state(
        self, best: list[int], budget: Budget
    ) -> tuple[int, tuple[int, int]] | SearchStatus:
        """The next new state off the queues, evaluated (boosting on a new best value); or
        UNSOLVABLE when the queues run dry, or the limit reached meanwhile (dead ends can
        follow each other, each an evaluation)."""
        seen, lm, pop = self.seen, self.lm, self.queues.pop
        while True:
            entry = pop()
            if entry is None:
                return SearchStatus.UNSOLVABLE
            parent, op = entry
            child = op.apply(parent)
            self.generated += 1
            if child in seen:
                continue
            seen.add(child)
            lm.progress(parent, child)
            values = self.evaluate(child)
            if values is None:
                status = budget.exceeded()
                if status is not None:
                    return status
                continue
            self.parents[child] = (parent, op)
            improved = False
            for k in (0, 1):
                if values[k] < best[k]:
                    best[k] = values[k]
                    improved = True
            if improved:
                self.queues.boost(self.settings.boost)
            return child, values

    def result(self, status: SearchStatus, goal: int | None = None) -> SearchResult:
        """The outcome with the counters; the plan to ``goal`` when there is one."""
        plan = None if goal is None else extract_plan(self.parents, goal)
        return SearchResult(status, plan, self.expansions, self.evaluations, self.generated,
                            stats={"landmarks": self.lm.count})

    def search(self, limits: SearchLimits, progress: Progress) -> SearchResult:
        """Run until a goal is expanded, the queues are empty or a limit is reached."""
        task = self.task
        budget = Budget(limits, progress, "lama")
        generator = SuccessorGenerator(task)
        state = task.init
        self.seen.add(state)
        self.parents[state] = (state, None)
        values = self.evaluate(state)
        if values is None:
            return self.result(SearchStatus.UNSOLVABLE)
        best = list(values)
        while True:
            if task.goal_reached(state):
                return self.result(SearchStatus.SOLVED, state)
            self.expansions += 1
            status = budget.exceeded({"expansions": self.expansions, "h_ff": best[0],
                                      "h_lm": best[1], "open": len(self.queues)})
            if status is not None:
                return self.result(status)
            self.expand(state, values, generator)
            found = self.next_state(best, budget)
            if isinstance(found, SearchStatus):
                return self.result(found)
            state, values = found
