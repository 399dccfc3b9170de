"""Landmark heuristics on LAMA's landmark graph: LM-count (inadmissible) and LM-sum with an
admissible uniform cost partitioning.

The status of the landmarks is path-dependent, kept per state as two bitsets over landmark
indices (Python ints): *past* (true at some state of the path so far) and *future* (still to
be achieved: not past, or past but needed again). Progressing from a parent along an
operator, as Fast Downward's landmark status manager does: past grows by the landmarks true
in the child; a future landmark true in the child is no longer future; a goal landmark that
is false, and a past landmark that is false while something it is greedy-necessary for is
not past yet, are future again; a landmark with a reasonable predecessor that is not past
is future (it will have to be achieved again after that predecessor).

The search tells the heuristic a state's parent with :meth:`LMCount.progress` before
evaluating it; a state evaluated without one (an engine that does not know the heuristic is
path-dependent) counts as if a path started there for LM-count, which forgets what the
path achieved, and only the false goal landmarks for LM-sum, which stays admissible.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from artiplan.grounding.task import Task, bits

if TYPE_CHECKING:
    from artiplan.search.landmarks.graph import LandmarkGraph


class LMCount:
    """LAMA's landmark count: the summed cost of the future landmarks (the count of them on
    a unit-cost task); preferred operators are the applicable achievers of future landmarks
    that are false."""

    name = "lmcount"
    admissible = False
    preferred_mask = 0
    helpful = True

    def __init__(
        self, task: Task, graph: LandmarkGraph | None = None, *, reasonable: bool = True,
        deadline: float | None = None, clock: Callable[[], float] = time.process_time,
    ) -> None:
        # Imported here: the landmark generation uses the relaxed graph of this package,
        # and a solve that never counts landmarks does not load it.
        from artiplan.search.landmarks.graph import OrderingKind
        from artiplan.search.landmarks.reasonable import lama_landmarks

        self.task = task
        self.graph = graph if graph is not None else lama_landmarks(
            task, deadline, clock, reasonable=reasonable)
        landmarks = self.graph.landmarks
        self.count = len(landmarks)
        self.all = (1 << self.count) - 1
        self.costs = [lm.cost for lm in landmarks]
        #: Landmark bits of each fact (a fact can be in a simple and a disjunctive landmark).
        self.of_fact: dict[int, int] = {}
        for i, lm in enumerate(landmarks):
            for f in lm.facts:
                self.of_fact[f] = self.of_fact.get(f, 0) | 1 << i
        self.fact_mask = sum(1 << f for f in self.of_fact)
        self.goal = sum(1 << i for i, lm in enumerate(landmarks) if lm.goal)
        self.unachievable = sum(1 << i for i, lm in enumerate(landmarks) if not lm.achievable)
        greedy: dict[int, int] = {}
        reasonable_children: dict[int, int] = {}
        for o in self.graph.orderings:
            if o.kind is OrderingKind.GREEDY_NECESSARY:
                greedy[o.before] = greedy.get(o.before, 0) | 1 << o.after
            elif o.kind is OrderingKind.REASONABLE and reasonable:
                reasonable_children[o.before] = reasonable_children.get(o.before, 0) | 1 << o.after
        self.greedy_children = greedy
        self.greedy_mask = sum(1 << i for i in greedy)
        self.reasonable_children = reasonable_children
        self.reasonable_mask = sum(1 << i for i in reasonable_children)
        self.achievers = [lm.achievers for lm in landmarks]
        self._pre = [op.pre for op in task.operators]
        self._neg = [op.neg for op in task.operators]
        #: State -> (past, future) of the path it was reached on.
        self.status: dict[int, tuple[int, int]] = {}
        self._last = (-1, 0)

    # -- the landmark status ------------------------------------------------------------
    def true_landmarks(self, state: int) -> int:
        """The bits of the landmarks that hold in ``state``."""
        found = 0
        of_fact = self.of_fact
        hits = state & self.fact_mask
        while hits:
            low = hits & -hits
            hits ^= low
            found |= of_fact[low.bit_length() - 1]
        return found

    def _settle(self, past: int, future: int, true: int) -> int:
        """The future bitset after the goal, greedy-necessary and reasonable rules."""
        future |= self.goal & ~true
        again = past & ~true & self.greedy_mask & ~future
        while again:
            low = again & -again
            again ^= low
            if self.greedy_children[low.bit_length() - 1] & ~past:
                future |= low
        waiting = ~past & self.reasonable_mask
        while waiting:
            low = waiting & -waiting
            waiting ^= low
            future |= self.reasonable_children[low.bit_length() - 1]
        return future & self.all

    def initial(self, state: int) -> tuple[int, int]:
        """(past, future) of a path that starts in ``state``."""
        true = self.true_landmarks(state)
        return true, self._settle(true, self.all & ~true, true)

    def progress(self, parent: int, child: int) -> None:
        """Record that ``child`` is reached from ``parent`` (whose status is known, or taken
        as a path start); the first path recorded for ``child`` is kept."""
        if child in self.status:
            return
        before = self.status.get(parent)
        if before is None:
            before = self.status[parent] = self.unknown(parent)
        past, future = before
        true = self.true_landmarks(child)
        past |= true
        self.status[child] = (past, self._settle(past, future & ~true, true))

    def future(self, state: int) -> int:
        """The future landmarks of ``state`` (recorded, or of a path starting there)."""
        found = self.status.get(state)
        if found is None:
            found = self.status[state] = self.unknown(state)
        return found[1]

    def unknown(self, state: int) -> tuple[int, int]:
        """The status of a state reached on a path not reported: the initial state's, or
        for another state that of a path starting there."""
        return self.initial(state)

    # -- the heuristic ------------------------------------------------------------------
    def __call__(self, state: int) -> int | None:
        future = self.future(state)
        self._last = (state, future)
        if future & self.unachievable:
            return None
        costs = self.costs
        total = 0
        while future:
            low = future & -future
            future ^= low
            total += costs[low.bit_length() - 1]
        return total

    def preferred(self, state: int) -> Sequence[int]:
        """Applicable achievers of the future landmarks false in ``state``."""
        future = self._last[1] if self._last[0] == state else self.future(state)
        wanted = future & ~self.true_landmarks(state)
        pre, neg = self._pre, self._neg
        chosen: set[int] = set()
        for i in bits(wanted):
            for o in self.achievers[i]:
                if o not in chosen and state & pre[o] == pre[o] and not state & neg[o]:
                    chosen.add(o)
        return sorted(chosen)


class LMSum(LMCount):
    """Admissible landmark sum: each operator's cost split evenly between the future
    landmarks it can achieve (uniform cost partitioning; first achievers for a landmark not
    yet past, every achiever for one needed again), a landmark costing its cheapest share.

    Only the sound orderings move landmarks back to future (greedy-necessary, goals); the
    reasonable ones are left out, as they do not hold in every plan.
    """

    name = "lmsum"
    admissible = True
    helpful = False

    def __init__(self, task: Task, graph: LandmarkGraph | None = None, **options: object) -> None:
        super().__init__(task, graph, reasonable=False)
        del options
        self.first = [lm.first_achievers for lm in self.graph.landmarks]
        self.derived = sum(1 << i for i, lm in enumerate(self.graph.landmarks) if lm.derived)
        self._op_cost = [op.cost for op in task.operators]

    def unknown(self, state: int) -> tuple[int, int]:
        """Off a reported path only the false goal landmarks are surely still to come (every
        landmark counts as past, so needed-again ones take all their achievers)."""
        if state == self.task.init:
            return self.initial(state)
        return self.all, self.goal & ~self.true_landmarks(state)

    def __call__(self, state: int) -> int | None:
        found = self.status.get(state)
        if found is None:
            found = self.status[state] = self.unknown(state)
        past, future = found
        self._last = (state, future)
        if future & self.unachievable:
            return None
        # An axiom derives a landmark for free: it takes no share and costs nothing.
        derived = self.derived
        chosen = [(i, self.achievers[i] if past >> i & 1 else self.first[i])
                  for i in bits(future & ~derived)]
        shares: dict[int, int] = {}
        for _, ops in chosen:
            for o in ops:
                shares[o] = shares.get(o, 0) + 1
        cost = self._op_cost
        total = 0.0
        for _, ops in chosen:
            if not ops:
                return None
            total += min(cost[o] / shares[o] for o in ops)
        # Integer costs: the ceiling of a lower bound is one (less a rounding margin).
        return max(0, math.ceil(total - 1e-9))

    def preferred(self, state: int) -> Sequence[int]:
        """None: this heuristic names no preferred operators."""
        del state
        return ()
